"""``robustarms site``: a static leaderboard site from ``leaderboard.csv`` and the artefacts beside it.

Plain HTML, one CSS and one small JS file (no build step, no CDN; works from ``file://`` and a static
host). Pages:

- ``index.html``: every leaderboard row in a table that sorts by any column (click its header, or
  open ``index.html#sort=<column>`` / ``#sort=-<column>`` for descending) and filters by id and kind;
  each row links to its id's page and, for a shipped agent, to its agent page.
- ``ids/<id>.html``: the id's rows, the robustness breakdown per category, and the ``compare`` figures
  and videos of that id where a ``--compare`` folder holds them (copied into the site).
- ``agents/<id>/<name>.html``: a shipped agent's learning curve, training command and run record.

The data is embedded in each page (a JSON block), so no page fetches anything. After loading, the
script writes what it checked into ``<body data-rows=… data-broken-images=…>``: the browser test reads it.
"""

from __future__ import annotations

import html
import json
import math
import os
import shutil

from . import results
from .load_policy import models_folder, shipped_agents
from .robustness import CATEGORY_COLUMNS

# every documented column of the CSV but its bookkeeping (version and created_at stay in the CSV), each number
# shown with its 95 % interval where the row has one, the training seeds behind the row and a recipe's RMS range
HEADLINE = tuple(c for c in results.COLUMNS if c not in ("version", "created_at")) + ("seeds", results.SEED_RANGE)
SORT_BY = {"seeds": "n_seeds", results.SEED_RANGE: "rms_error_deg_seed_max"}  # a shown cell's sort value
ASSETS = {"site.css": """
body { font: 14px/1.45 system-ui, sans-serif; margin: 1.5em auto; max-width: 1500px; color: #222; }
table { border-collapse: collapse; width: 100%; }
th, td { padding: 3px 8px; border-bottom: 1px solid #ddd; text-align: right; white-space: nowrap; }
th { cursor: pointer; background: #f3f3f3; position: sticky; top: 0; }
td:nth-child(-n+3), th:nth-child(-n+3) { text-align: left; }
th.sorted-asc::after { content: " \\25B2"; } th.sorted-desc::after { content: " \\25BC"; }
tr.classical td:nth-child(2) { font-weight: 600; }
img, video { max-width: 100%; } .figures img { max-width: 48%; margin: 1%; }
.scroll { overflow-x: auto; } nav a { margin-right: 1em; } .filters { margin: 1em 0; }
code { background: #f3f3f3; padding: 0 3px; }
""", "site.js": r"""
// Sort and filter the leaderboard table; report what loaded into <body data-*> for the browser test.
(function () {
  function num(v) { var x = parseFloat(v); return isNaN(x) ? null : x; }
  function sortBy(table, col, desc) {
    var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
    var idx = Array.prototype.findIndex.call(table.tHead.rows[0].cells, function (c) { return c.dataset.col === col; });
    if (idx < 0) return;
    rows.sort(function (a, b) {
      var x = a.cells[idx].dataset.v, y = b.cells[idx].dataset.v, nx = num(x), ny = num(y), r;
      if (nx !== null && ny !== null) r = nx - ny; else if (nx !== null) r = -1; else if (ny !== null) r = 1;
      else r = x < y ? -1 : (x > y ? 1 : 0);
      return desc ? -r : r;
    });
    rows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (c, i) {
      c.className = i === idx ? (desc ? "sorted-desc" : "sorted-asc") : "";
    });
  }
  function filter(table) {
    var id = document.getElementById("f-id"), kind = document.getElementById("f-kind");
    Array.prototype.forEach.call(table.tBodies[0].rows, function (r) {
      var ok = (!id || !id.value || r.dataset.id === id.value) && (!kind || !kind.value || r.dataset.kind === kind.value);
      r.style.display = ok ? "" : "none";
    });
  }
  window.addEventListener("load", function () {
    var table = document.getElementById("board");
    if (table) {
      Array.prototype.forEach.call(table.tHead.rows[0].cells, function (c) {
        c.addEventListener("click", function () { sortBy(table, c.dataset.col, c.className === "sorted-asc"); });
      });
      ["f-id", "f-kind"].forEach(function (k) {
        var e = document.getElementById(k); if (e) e.addEventListener("change", function () { filter(table); });
      });
      var m = /sort=(-?)([\w-]+)/.exec(location.hash);
      if (m) sortBy(table, m[2], m[1] === "-");
      document.body.dataset.rows = table.tBodies[0].rows.length;
      document.body.dataset.order = Array.prototype.map.call(table.tBodies[0].rows,
        function (r) { return r.dataset.key; }).join("|");
    }
    var broken = Array.prototype.filter.call(document.images, function (i) { return !(i.complete && i.naturalWidth > 0); });
    document.body.dataset.brokenImages = broken.length;
    document.body.dataset.videos = document.getElementsByTagName("video").length;
    document.body.dataset.videosPlayable = 0;
    Array.prototype.forEach.call(document.getElementsByTagName("video"), function (v) {
      function ok() { if (v.videoWidth > 0) document.body.dataset.videosPlayable = +document.body.dataset.videosPlayable + 1; }
      if (v.readyState >= 1) ok(); else v.addEventListener("loadedmetadata", ok);
    });
    document.body.dataset.checked = "yes";
  });
})();
"""}


def _cell(v) -> str:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return html.escape(str(v).replace("robustarms/", ""))
    return "–" if math.isnan(x) else f"{x:.3g}"


def _page(title: str, body: str, depth: int) -> str:
    up = "../" * depth
    return (f"<!doctype html>\n<html lang=en><head><meta charset=utf-8><title>{html.escape(title)}</title>"
            f"<link rel=stylesheet href='{up}site.css'><script src='{up}site.js'></script></head>\n<body>\n"
            f"<nav><a href='{up}index.html'>leaderboard</a></nav>\n<h1>{html.escape(title)}</h1>\n{body}\n</body></html>\n")


def _short(env_id: str) -> str:
    return env_id.split("/")[-1]


def _table(rows: list[dict], depth: int, agents: dict) -> str:
    up = "../" * depth
    head = "".join(f"<th data-col='{c}'>{html.escape(c)}</th>" for c in HEADLINE)
    lines = []
    for r in rows:
        short, name = _short(r["env_id"]), r["policy"]
        cells = []
        for c in HEADLINE:
            text = html.escape(results.md_cell(r, c))
            if c == "env_id":
                text = f"<a href='{up}ids/{short}.html'>{text}</a>"
            elif c == "policy" and name in agents.get(r["env_id"], ()):
                text = f"<a href='{up}agents/{short}/{html.escape(name)}.html'>{text}</a>"
            value = r.get(SORT_BY.get(c, c), "")
            cells.append(f"<td data-v='{html.escape(str(value))}'>{text}</td>")
        cls = "classical" if r["kind"] in ("analytic", "baseline") else "learned"
        lines.append(f"<tr class={cls} data-id='{short}' data-kind='{r['kind']}' "
                     f"data-key='{short}/{html.escape(name)}'>{''.join(cells)}</tr>")
    return (f"<div class=scroll><table id=board><thead><tr>{head}</tr></thead><tbody>\n" + "\n".join(lines)
            + "\n</tbody></table></div>")


def _index(rows, agents, meta) -> str:
    ids = sorted({_short(r["env_id"]) for r in rows})
    kinds = sorted({r["kind"] for r in rows})
    opts = lambda xs: "<option value=''>all</option>" + "".join(f"<option>{x}</option>" for x in xs)  # noqa: E731
    note = ""
    if meta:
        note = (f"<p>{meta.get('rows', len(rows))} rows, {meta.get('wall_s', 0):.0f} s with {meta.get('workers', '?')} workers; "
                f"<code>{html.escape(str(meta.get('command', '')))}</code></p>")
    body = (f"<p>Every (environment, policy) pair of <code>leaderboard.csv</code>; click a column to sort, "
            f"pick an id or a kind to filter. Classical rows in bold.</p>{note}"
            f"<div class=filters>id <select id=f-id>{opts(ids)}</select> kind <select id=f-kind>{opts(kinds)}</select></div>"
            + _table(rows, 0, agents))
    return _page("robustarms leaderboard", body, 0)


def _id_page(env_id, rows, agents, media: list[str]) -> str:
    cats = "<h2>Robustness by category</h2><table><thead><tr><th>policy</th>" + "".join(
        f"<th>{c.replace('robustness_', '')}</th>" for c in CATEGORY_COLUMNS) + "</tr></thead><tbody>" + "".join(
        f"<tr><td>{html.escape(r['policy'])}</td>" + "".join(f"<td>{_cell(r.get(c, ''))}</td>" for c in CATEGORY_COLUMNS)
        + "</tr>" for r in rows) + "</tbody></table>"
    figs = "".join(f"<img src='{m}' alt='{html.escape(os.path.basename(m))}'>" for m in media if m.endswith(".png"))
    vids = "".join(f"<figure><video src='{m}' controls muted preload=metadata></video>"
                   f"<figcaption>{html.escape(os.path.basename(m))}</figcaption></figure>" for m in media if m.endswith(".mp4"))
    extra = (f"<h2>Figures (robustarms compare)</h2><div class=figures>{figs}</div>" if figs else "") + (
        f"<h2>Videos</h2>{vids}" if vids else "")
    return _page(_short(env_id), _table(rows, 1, agents) + cats + extra, 1)


def _agent_page(env_id, name, folder) -> str:
    def read(f):
        p = os.path.join(folder, f)
        return open(p, encoding="utf-8").read() if os.path.exists(p) else None

    body = ""
    if os.path.exists(os.path.join(folder, "learning_curve.png")):
        body += "<h2>Learning curve</h2><img src='learning_curve.png' alt='learning curve'>"
    for f, title in (("command.txt", "Command"), ("config.yml", "Configuration"), ("train.json", "Run record")):
        text = read(f)
        if text is not None:
            body += f"<h2>{title}</h2><pre>{html.escape(text)}</pre>"
    return _page(f"{_short(env_id)} / {name}", body, 2)


def build(out: str, leaderboard: str = "leaderboard.csv", compare: str | None = None) -> list[str]:
    """Write the site into ``out`` (its earlier pages replaced); returns the pages written."""
    rows = results.read(leaderboard)
    if not rows:
        raise ValueError(f"{leaderboard}: no rows to build a site from")
    if compare is not None and not os.path.isdir(compare):
        raise ValueError(f"--compare {compare!r} is not a folder (robustarms compare --out writes one)")
    meta_path = leaderboard + ".meta.json"
    meta = json.load(open(meta_path, encoding="utf-8")) if os.path.exists(meta_path) else {}
    env_ids = list(dict.fromkeys(r["env_id"] for r in rows))
    agents = {e: [a for a in shipped_agents(e) if any(r["env_id"] == e and r["policy"] == a for r in rows)] for e in env_ids}
    for sub in ("ids", "agents"):
        shutil.rmtree(os.path.join(out, sub), ignore_errors=True)
    os.makedirs(os.path.join(out, "ids"), exist_ok=True)
    pages = []

    def write(rel, text):
        path = os.path.join(out, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        results.atomic_write(path, text)
        pages.append(path)

    for name, text in ASSETS.items():
        write(name, text.lstrip())
    write("index.html", _index(rows, agents, meta))
    for e in env_ids:
        short, media = _short(e), []
        src = os.path.join(compare, short) if compare else None
        if src and os.path.isdir(src):
            os.makedirs(os.path.join(out, "ids", short), exist_ok=True)
            for f in sorted(os.listdir(src)):
                if f.endswith((".png", ".mp4")):
                    shutil.copy2(os.path.join(src, f), os.path.join(out, "ids", short, f))
                    media.append(f"{short}/{f}")
        write(f"ids/{short}.html", _id_page(e, [r for r in rows if r["env_id"] == e], agents, media))
        for a in agents[e]:
            folder = os.path.join(models_folder(), short, a)
            dest = os.path.join(out, "agents", short)
            os.makedirs(dest, exist_ok=True)
            if os.path.exists(os.path.join(folder, "learning_curve.png")):
                os.makedirs(os.path.join(dest, a), exist_ok=True)
            write(f"agents/{short}/{a}.html", _agent_page(e, a, folder).replace(
                "src='learning_curve.png'", f"src='{a}/learning_curve.png'"))
            if os.path.exists(os.path.join(folder, "learning_curve.png")):
                shutil.copy2(os.path.join(folder, "learning_curve.png"), os.path.join(dest, a, "learning_curve.png"))
    return pages
