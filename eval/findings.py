"""The README's findings, written from the leaderboard rows: each side's best on each headline number,
and whether their 95 % intervals separate (docs/seeds.md).

For every v1 id and every number of :data:`NUMBERS`, the best classical row (kind ``analytic`` or
``baseline``) and the best learned *recipe* (``n_seeds`` ≥ 5; a single-seed preview is one draw, not
a method, and is left out of the ranking) are put side by side with their intervals. The verdict
names the better side only when the intervals do not overlap; a number without an interval (a single
search's worst-case gain) counts as its point.
"""

from __future__ import annotations

import math
from collections import Counter

import robustarms.envs as E

from .metrics import METRICS
from .results import AGENT_KINDS, as_float

# (column, what it is, True if larger is better) of the metrics the findings compare
NUMBERS = tuple((m.column, m.label, m.larger_is_better) for m in METRICS if m.findings)


def _f(row: dict, key: str) -> float:
    return as_float(row.get(key))


def span(row: dict, column: str) -> tuple[float, float, float]:
    """(value, lo, hi); lo and hi are the value where the row has no interval."""
    v, lo, hi = (_f(row, column), _f(row, f"{column}_lo"), _f(row, f"{column}_hi"))
    return (v, v, v) if math.isnan(lo) or math.isnan(hi) else (v, lo, hi)


def best(rows: list[dict], column: str, larger: bool) -> dict | None:
    ok = [r for r in rows if not math.isnan(_f(r, column))]
    if not ok:
        return None
    return (max if larger else min)(ok, key=lambda r: _f(r, column))


def verdict(classical: dict, learned: dict, column: str, larger: bool) -> str:
    """``classical`` / ``learned``: that side is better and the intervals separate; ``overlap`` otherwise."""
    c, l_ = span(classical, column), span(learned, column)
    if c[2] < l_[1]:
        return "learned" if larger else "classical"
    if l_[2] < c[1]:
        return "classical" if larger else "learned"
    return "overlap"


def _cell(row: dict, column: str) -> str:
    v, lo, hi = span(row, column)
    n = int(_f(row, "n_seeds")) if not math.isnan(_f(row, "n_seeds")) else 1
    seeds = f", {_count(n, 'seed')}" if row["kind"] in AGENT_KINDS else ""
    interval = "" if lo == hi == v else f" [{lo:.3g}, {hi:.3g}]"
    return f"`{row['policy']}`{seeds}: {v:.3g}{interval}"


def findings(rows: list[dict]) -> list[dict]:
    """Per id and number: the best classical row, the best learned recipe, the verdict (dicts)."""
    out = []
    for env_id in E.ENV_IDS:
        here = [r for r in rows if r["env_id"] == env_id]
        classical = [r for r in here if r["kind"] not in AGENT_KINDS]
        learned = [r for r in here if r["kind"] in AGENT_KINDS and str(r.get("preview")) not in ("1", "True")]
        previews = [r for r in here if r["kind"] in AGENT_KINDS and str(r.get("preview")) in ("1", "True")]
        for column, what, larger in NUMBERS:
            c, l_ = best(classical, column, larger), best(learned, column, larger)
            out.append({"env_id": env_id, "number": what, "classical": c, "learned": l_, "previews": len(previews),
                        "preview": best(previews, column, larger),
                        "verdict": verdict(c, l_, column, larger) if c and l_ else "no recipe yet" if c else "–",
                        "column": column})
    return out


def _count(n: int, noun: str) -> str:
    """``1 recipe``, ``2 recipes``: a count with its noun in the number it takes (one preview is left once the
    rest are recipes)."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def summary(rows: list[dict], found: list[dict] | None = None) -> str:
    """The findings in a few sentences, counted from the rows (so that no number in the prose goes stale);
    ``found``: :func:`findings` of ``rows`` where the caller has it."""
    found = findings(rows) if found is None else found
    v1 = [r for r in rows if r["env_id"] in E.ENV_IDS]
    learned = [r for r in v1 if r["kind"] in AGENT_KINDS]
    recipes = [r for r in learned if str(r.get("preview")) not in ("1", "True")]
    with_recipe = [e.split("/")[-1] for e in E.ENV_IDS if any(r["env_id"] == e for r in recipes)]
    ranked = [f for f in found if f["verdict"] in ("classical", "learned", "overlap")]
    count = {v: sum(f["verdict"] == v for f in ranked) for v in ("classical", "learned", "overlap")}
    by = {what: Counter(f["verdict"] for f in ranked if f["number"] == what) for _, what, _ in NUMBERS}
    per = "; ".join(f"{what}: {c['classical']} classical, {c['learned']} learned, {c['overlap']} overlap"
                    for what, c in by.items())
    previews = len(learned) - len(recipes)  # none once every shipped agent is a recipe: then no "0 previews" clause
    kinds = (f"{_count(len(recipes), 'recipe')} of >= 5 training seeds, {_count(previews, 'single-seed preview')}"
             if previews else "every one a recipe of >= 5 training seeds")
    return (f"The v1 rows: {len(v1)}, of which {len(learned)} learned ({kinds}). Ids with a learned recipe: "
            f"{', '.join(with_recipe) or 'none yet'}. Of their {len(ranked)} (id, number) comparisons the best classical "
            f"row is better with the intervals apart in {count['classical']}, the best learned recipe in "
            f"{count['learned']}, and the intervals overlap in {count['overlap']} ({per}).\n")


def to_markdown(rows: list[dict]) -> str:
    """The summary and the table; the preview column only while some id has a single-seed preview (once every
    learned row is a recipe it would be a column of dashes)."""
    found = findings(rows)
    previews = any(f["preview"] for f in found)
    head = ["id", "number", "best classical row", "best learned recipe", "better (95 % intervals apart)"]
    head += ["best single-seed preview (not ranked)"] if previews else []
    lines = [summary(rows, found), "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for f in found:
        side = [_cell(f[k], f["column"]) if f[k] else "–" for k in ("classical", "learned", "preview")]
        cells = [f["env_id"].split("/")[-1], f["number"], side[0], side[1], f["verdict"]] + (side[2:] if previews else [])
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def tally(rows: list[dict]) -> dict[str, dict[str, int]]:
    """Per number: how many ids each verdict has."""
    out: dict[str, dict[str, int]] = {}
    for f in findings(rows):
        out.setdefault(f["number"], {}).setdefault(f["verdict"], 0)
        out[f["number"]][f["verdict"]] += 1
    return out
