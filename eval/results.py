"""The results CSV of the leaderboard, sweeps and ``compare`` (docs/design.md §6): exact columns, rows
keyed by (env_id, policy), atomic writes.

Re-running replaces a pair's row instead of adding one; every write goes to a temporary file in the
same folder and is renamed over the old one, so an interrupted run leaves the previous file whole;
an existing file that is not a leaderboard (wrong header, ragged rows, duplicate keys) is refused and
left untouched. Files written before the pulse category was named ``torque_pulses`` are read with
their ``robustness_perturbation`` column under the new name.
"""

from __future__ import annotations

import contextlib
import csv
import datetime
import fcntl
import io
import math
import os
import tempfile

import robustarms.envs as E
from robustarms.baselines import KINDS as POLICY_KINDS
from robustarms.seeds import RECIPE_SEEDS

from .intervals import INTERVAL_METRICS
from .metrics import METRICS, columns
from .robustness import CATEGORY_COLUMNS


def metric_columns(part: str | None = None) -> tuple[str, ...]:
    """The columns of the metrics of ``part`` (every part if None) in the table's order, the robustness
    categories after the score they make up."""
    return tuple(c for m in METRICS if part in (None, m.part) for c in (m.column, *(CATEGORY_COLUMNS if m.categories else ())))


KEY_COLUMNS = ("env_id", "policy", "kind", "episodes", "seed")
COLUMNS = KEY_COLUMNS + metric_columns() + ("version", "created_at")
AGENT_KINDS = ("rl", "residual", "robust")
KINDS = POLICY_KINDS + AGENT_KINDS
# After the documented columns: each headline number's 95 % interval (docs/seeds.md), then the seeds
# behind the row: ``n_seeds`` (training seeds: 0 for a law nothing was trained for) and ``preview``
# (1: a learned row from fewer than RECIPE_SEEDS seeds, shown as a single-seed preview, not a recipe),
# then a recipe's per-seed spread: the smallest and largest of its seeds' own numbers (NaN on other rows).
# Why both: the interval is the IQM's, and a new seed lands outside it more often than 1 in 20 (docs/seeds.md:
# AAA-v1 ppo's seeds 5-9 had test RMS 0.39-0.69 deg against the row's 0.359 [0.266, 0.429]); the range says how far
# apart the draws themselves were.
SPAN_COLUMNS = tuple(f"{m}_{end}" for m in INTERVAL_METRICS for end in ("lo", "hi"))
SEED_COLUMNS = ("n_seeds", "preview")
SPREAD_COLUMNS = tuple(f"{m}_seed_{end}" for m in INTERVAL_METRICS for end in ("min", "max"))
WRITTEN = COLUMNS + SPAN_COLUMNS + SEED_COLUMNS + SPREAD_COLUMNS  # what a leaderboard run writes; a user's own follow


def _learned(kind: str) -> bool:
    return kind in AGENT_KINDS


# columns files written before them lack, with the value they read as (a function of the row's kind):
# a learned row of an older file was one training seed, so it reads as a preview
ADDED = {**{m.column: (lambda kind, v=m.older_files: v) for m in METRICS if m.older_files is not None},
         **{c: (lambda kind: "nan") for c in SPAN_COLUMNS},
         "n_seeds": lambda kind: "1" if _learned(kind) else "0", "preview": lambda kind: "1" if _learned(kind) else "0",
         **{c: (lambda kind: "nan") for c in SPREAD_COLUMNS}}
RENAMED = {"robustness_perturbation": "robustness_torque_pulses"}  # old column name → new


class LeaderboardError(ValueError):
    """An existing leaderboard file cannot be read as one."""


def read(path: str) -> list[dict]:
    """Rows of an existing leaderboard ([] if the file does not exist)."""
    if not os.path.exists(path):
        return []
    if os.path.isdir(path):
        raise LeaderboardError(f"{path}: a folder, not a leaderboard CSV")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
        rows = list(csv.reader(io.StringIO(text)))
    except (UnicodeDecodeError, csv.Error) as e:
        raise LeaderboardError(f"{path}: not a text CSV ({type(e).__name__}: {e}); not a leaderboard, not "
                               f"overwriting it") from None
    if text and not text.endswith("\n"):  # every write ends its last row; a file cut mid-field does not
        raise LeaderboardError(f"{path}: line {len(rows)} ends without a newline (the file was cut short?); "
                               f"not overwriting it")
    if not rows:
        raise LeaderboardError(f"{path}: empty file, not a leaderboard (expected the header {','.join(COLUMNS)})")
    header = tuple(RENAMED.get(c, c) for c in rows[0])
    missing = [c for c in ADDED if c not in header]
    legacy = tuple(c for c in WRITTEN if c not in missing)
    if missing and header[: len(legacy)] == legacy:  # an older layout: the added columns read as their default
        header, rows = _with_added(header, rows, missing)
    if header[: len(COLUMNS)] != COLUMNS:
        raise LeaderboardError(f"{path}: malformed leaderboard header; expected the columns {', '.join(COLUMNS)} first, "
                               f"found {', '.join(header)}; not overwriting it")
    out, seen = [], set()
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise LeaderboardError(f"{path}: line {i} has {len(r)} fields but the header has {len(header)}; not overwriting it")
        row = dict(zip(header, r, strict=True))
        _check_row(path, i, row, header)
        key = (row["env_id"], row["policy"])
        if key in seen:
            raise LeaderboardError(f"{path}: line {i} repeats the row for {key}; not overwriting it")
        seen.add(key)
        out.append(row)
    return out


NUMBERS = ("episodes", "seed") + metric_columns() + SPAN_COLUMNS + SEED_COLUMNS + SPREAD_COLUMNS
INTEGERS = ("episodes", "seed", "n_seeds", "preview")  # the others may be nan or inf


def _check_row(path: str, line: int, row: dict, header: tuple) -> None:
    """Refuse a row that no leaderboard run writes, naming its line: the header again, an unknown id or
    kind, a non-number in a numeric column, a time that is not ISO 8601."""
    where = f"{path}: line {line}"
    if tuple(row.values())[: len(COLUMNS)] == header[: len(COLUMNS)]:  # (an older file's: its added cells differ)
        raise LeaderboardError(f"{where} repeats the header; not overwriting it")
    if row["env_id"] not in E.ALL_IDS:
        raise LeaderboardError(f"{where}: unknown env_id {row['env_id']!r}; not overwriting it")
    if row["kind"] not in KINDS:
        raise LeaderboardError(f"{where}: kind {row['kind']!r} is not one of {', '.join(KINDS)}; not overwriting it")
    for c in NUMBERS:
        try:
            x = float(row[c])
        except ValueError:
            raise LeaderboardError(f"{where}: {c} {row[c]!r} is not a number; not overwriting it") from None
        if c in INTEGERS and not (math.isfinite(x) and x == int(x) and x >= 0):
            raise LeaderboardError(f"{where}: {c} {row[c]!r} is not an integer >= 0; not overwriting it")
    if row["preview"] not in ("0", "1"):
        raise LeaderboardError(f"{where}: preview {row['preview']!r} is not 0 or 1; not overwriting it")
    problem = recipe_problem(row)
    if problem:
        raise LeaderboardError(f"{where}: {problem}; not overwriting it")
    try:
        datetime.datetime.fromisoformat(row["created_at"])
    except ValueError:
        raise LeaderboardError(f"{where}: created_at {row['created_at']!r} is not an ISO 8601 time; "
                               f"not overwriting it") from None


def complete(row: dict) -> dict:
    """``row`` with every written column it lacks at the value an older file reads it as (:data:`ADDED`)."""
    return {**{c: ADDED[c](row["kind"]) for c in WRITTEN if c not in row and c in ADDED}, **row}


def recipe_problem(row: dict) -> str | None:
    """Why ``row`` cannot stand in a leaderboard as it is (None if it can): a learned row is a recipe
    over at least RECIPE_SEEDS training seeds, or a row marked ``preview``."""
    if _learned(row["kind"]) and int(float(row["n_seeds"])) < RECIPE_SEEDS and str(row["preview"]) not in ("1", "True"):
        return (f"the learned row {row['policy']!r} ({row['kind']}) has n_seeds {row['n_seeds']}: a learned row is a "
                f"recipe over >= {RECIPE_SEEDS} training seeds (docs/seeds.md), or is marked preview = 1 (a "
                f"single-seed preview)")
    return None


def _with_added(header: tuple, rows: list, missing: list) -> tuple[tuple, list]:
    at = {c: WRITTEN.index(c) for c in missing}
    kind = header.index("kind")
    new_header, new_rows = list(header), [list(r) for r in rows[1:]]
    whole = [len(r) == len(header) for r in new_rows]  # ragged rows are reported below, as they are
    for c in missing:
        new_header.insert(at[c], c)
        for r, ok in zip(new_rows, whole, strict=True):
            if ok:
                r.insert(at[c], ADDED[c](r[kind]))
    return tuple(new_header), [new_header] + new_rows


def merge(old: list[dict], new: list[dict]) -> list[dict]:
    """Rows of ``old`` with those of ``new`` replacing the same (env_id, policy), sorted by env then policy."""
    rows = {(r["env_id"], r["policy"]): r for r in old}
    for r in new:
        missing = [c for c in COLUMNS if c not in r]
        if missing:
            raise ValueError(f"leaderboard row for {(r.get('env_id'), r.get('policy'))} lacks the columns {missing}")
        if r["kind"] not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, found {r['kind']!r}")
        r = complete(r)
        problem = recipe_problem(r)
        if problem:
            raise ValueError(f"leaderboard row for {(r['env_id'], r['policy'])}: {problem}; nothing written")
        rows[(r["env_id"], r["policy"])] = r
    order = {e: i for i, e in enumerate(E.ALL_IDS)}
    return sorted(rows.values(), key=lambda r: (order.get(r["env_id"], len(order)), r["env_id"], r["policy"]))


def as_float(v) -> float:
    """A cell as a number (NaN for an empty or non-numeric one): what the findings and figures read."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _fmt(v) -> str:
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if math.isinf(v) else f"{v:.6g}")
    return "" if v is None else str(v)


def atomic_write(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file renamed over it; a symlink is followed, so its
    target is replaced and the link kept."""
    path = os.path.realpath(path)
    folder = os.path.dirname(path)
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.basename(path), dir=folder)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a result file should be readable like any other
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def to_csv(rows: list[dict]) -> str:
    extra = [c for r in rows for c in r if c not in WRITTEN]
    header = list(WRITTEN) + list(dict.fromkeys(extra))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        r = complete(r) if "kind" in r else r
        cells = [_fmt(r.get(c)) for c in header]
        bad = [(c, v) for c, v in zip(header, cells, strict=True) if isinstance(v, str) and not v.isprintable()]
        if bad:  # a \r or \n in a cell writes a CSV that reading refuses
            raise ValueError(f"CSV cell {bad[0][0]}={bad[0][1]!r} holds a control character; nothing written")
        w.writerow(cells)
    return buf.getvalue()


SEED_RANGE = "rms_error_deg_seeds"  # the Markdown column of a recipe's per-seed RMS range
MD_COLUMNS = ("env_id", "policy", "kind", "seeds", SEED_RANGE) + columns(markdown=True)


def _number(v) -> str:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v).replace("robustarms/", "")
    return "–" if math.isnan(x) else f"{x:.3g}"


def md_cell(row: dict, column: str) -> str:
    """A Markdown cell: a number with its 95 % interval where the row has one (``0.145 [0.12, 0.17]``);
    ``seeds``: the training seeds behind the row (``1 (preview)``, ``–`` for a law nothing was trained for);
    ``rms_error_deg_seeds``: a recipe's per-seed RMS range."""
    if column == "seeds":
        n = int(float(row.get("n_seeds", 0) or 0))
        return "–" if n == 0 else f"{n}" + (" (preview)" if str(row.get("preview")) in ("1", "True") else "")
    if column in INTEGERS:  # in full: the test range's first seed is 2000000, not "2e+06"
        x = as_float(row.get(column))
        return "–" if math.isnan(x) else str(int(x))
    if column == SEED_RANGE:  # ``0.389–8.87``: the lowest and highest RMS of the recipe's seeds
        ends = [_number(row.get(f"rms_error_deg_seed_{end}", "nan")) for end in ("min", "max")]
        return "–" if "–" in ends else "–".join(ends)
    value = _number(row.get(column, ""))
    lo, hi = (_number(row.get(f"{column}_{end}", "nan")) for end in ("lo", "hi"))
    return value if "–" in (value, lo, hi) else f"{value} [{lo}, {hi}]"


def to_markdown(rows: list[dict]) -> str:
    lines = ["| " + " | ".join(MD_COLUMNS) + " |", "|" + "---|" * len(MD_COLUMNS)]
    lines += ["| " + " | ".join(md_cell(r, c) for c in MD_COLUMNS) + " |" for r in rows]
    return "\n".join(lines) + "\n"


@contextlib.contextmanager
def locked(path: str):
    """Hold an exclusive lock on the folder of ``path`` (``flock``), so that concurrent writers of a
    results file (two leaderboard processes, a sweep beside a leaderboard) merge in turn instead of
    overwriting each other's rows."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def update(path: str, new_rows: list[dict], markdown: str | None = None) -> list[dict]:
    """Merge ``new_rows`` into the leaderboard at ``path`` (read, merge and atomic replace under
    :func:`locked`); also write the Markdown table."""
    with locked(path):
        rows = merge(read(path), new_rows)
        atomic_write(path, to_csv(rows))
        if markdown:
            atomic_write(markdown, to_markdown(rows))
    return rows
