"""``robustarms leaderboard``: every environment × every policy, one row per pair in a results CSV.

:func:`jobs` lists the pairs (registered policies and shipped agents); :func:`run_leaderboard`
evaluates them on a process pool (``workers`` processes, longest first) and merges each row into the
CSV as it finishes, writes the Markdown table and, for a whole run, ``<out>.meta.json`` (wall time,
machine, command); :func:`write_readme_table` puts the Markdown table between a README's markers.
"""

from __future__ import annotations

import json
import os
import time

from robustarms.baselines import policy_names
from robustarms.envs.task_spec import TaskSpec
from robustarms.extras import require
from robustarms.seeds import TEST

from . import findings, results
from .evaluate import check_env_id, evaluate, seeds_used
from .load_policy import shipped_agents
from .parallel import BACKENDS, check_ray, run_jobs
from .provenance import machine
from .recipes import is_recipe, recipe_row

README_BEGIN, README_END = "<!-- leaderboard:begin -->", "<!-- leaderboard:end -->"
FINDINGS_BEGIN, FINDINGS_END = "<!-- findings:begin -->", "<!-- findings:end -->"  # optional: eval/findings.py
AGENTS = "agents"  # in a policy list: every shipped agent of each environment


def jobs(envs: list[str], policies: list[str] | None, settings: dict) -> list[tuple[str, str, dict]]:
    """``(env_id, policy, settings)`` of every pair, longest episodes first (the SCARA's 80 s), so
    that the pool ends together. ``policies`` None: the registry's default policies and every
    shipped agent. An unknown name raises ``ValueError`` before any work."""
    for e in envs:
        check_env_id(e)
    names = list(policy_names(default=True)) + [AGENTS] if policies is None else list(policies)
    defaults = policies is None  # a default law defined only on some ids (a tuned one) is left out elsewhere
    if not names:
        raise ValueError(f"--policies: expected at least one name ({', '.join(policy_names())}, {AGENTS}, "
                         f"or a shipped agent's name)")
    registered = policy_names()
    out = []
    for p in names:
        if p != AGENTS and p not in registered and not any(p in shipped_agents(e) for e in envs):
            raise ValueError(f"unknown policy {p!r}; valid: {', '.join(registered)}, {AGENTS}, or a shipped agent's name")
    for e in envs:
        for p in names:
            if p == AGENTS:
                out += [(e, a, settings) for a in shipped_agents(e)]
            elif p in registered and defaults and p not in policy_names(env_id=e):
                continue
            elif p in registered or p in shipped_agents(e):
                out.append((e, p, settings))
    agents = sorted({p for _, p, _ in out if p not in registered})
    if agents:
        require("rl", f"scoring the shipped agents ({', '.join(agents)}; --policies {','.join(policy_names(default=True))} "
                      f"scores the analytic laws alone)")
    steps = {e: TaskSpec.make(e).episode_steps for e in envs}
    out.sort(key=lambda j: -steps[j[0]])
    return out


def _evaluate_job(job) -> dict:
    """A row: a recipe's from its scored seeds (eval/recipes.py), any other policy's by :func:`evaluate`."""
    env_id, policy, settings = job
    if is_recipe(env_id, policy):
        return recipe_row(env_id, policy, settings)
    return evaluate(env_id, policy, progress=False, **settings)


def run_leaderboard(out: str = "leaderboard.csv", envs: list[str] | None = None, policies: list[str] | None = None,
                    episodes: int = 30, seed: int = TEST.start, repetitions: int = 2, population: int = 8, iterations: int = 3,
                    workers: int | None = None, markdown: str | None = None, readme: str | None = None,
                    command: str | None = None, progress: bool = True, backend: str = "local",
                    address: str | None = None) -> dict:
    """Evaluate every pair into ``out``; returns ``{"rows", "wall_s", "workers", "pairs"}``.

    ``backend``: ``local`` (a process pool of ``workers``; one worker runs in this process) or ``ray``
    (Ray tasks on the cluster at ``address``, or a local Ray instance); the rows are the same.

    ``envs`` None: every id. The meta file is written only for a whole run (``envs`` and ``policies``
    None): only that says how long the whole leaderboard takes.
    """
    from tqdm.auto import tqdm

    import robustarms.envs as E

    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    if backend == "ray":
        check_ray()
    results.read(out)  # a malformed file is refused before any work
    TEST.check(*seeds_used(seed, episodes, population, iterations, repetitions), "the leaderboard")
    settings = dict(episodes=episodes, seed=seed, repetitions=repetitions, population=population, iterations=iterations)
    todo = jobs(list(E.ENV_IDS) if envs is None else list(envs), policies, settings)
    for e, p, _ in todo:  # a recipe scored with other settings (or not yet) is refused before any work
        if is_recipe(e, p):
            recipe_row(e, p, settings)
    if readme is not None:
        check_readme(readme)
        _check_readme_keeps_rows(readme, out, {(e, p) for e, p, _ in todo})
    workers = max(1, min(workers or os.cpu_count() or 1, len(todo)))
    start = time.perf_counter()
    with tqdm(total=len(todo), desc="leaderboard", unit="pair", disable=not progress) as bar:
        for row in run_jobs(_evaluate_job, todo, backend, workers, address):
            row["episodes"] = episodes
            results.update(out, [{k: v for k, v in row.items() if k in results.WRITTEN}], markdown)
            bar.update(1)
            bar.set_postfix_str(f"{row['env_id'].split('/')[-1]} {row['policy']}")
    rows = results.read(out)
    wall = time.perf_counter() - start
    if envs is None and policies is None:
        first, last = seeds_used(seed, episodes, population, iterations, repetitions)
        meta = {"wall_s": wall, "workers": workers, "pairs": len(todo), "rows": len(rows), "machine": machine(),
                "seeds": {"range": TEST.name, "range_bounds": [TEST.start, TEST.stop - 1], "used": [first, last],
                          "tracking_episodes": [seed, seed + episodes - 1], "protocol": "docs/seeds.md"},
                "episodes": episodes, "seeds_per_row": seeds_per_row(rows),
                "command": command or f"robustarms leaderboard --out {out}",
                "finished_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        results.atomic_write(out + ".meta.json", json.dumps(meta, indent=2) + "\n")
    elif os.path.isfile(out + ".meta.json"):  # a partial run: the meta still says what the file holds
        now = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        _update_meta(out + ".meta.json", rows, {"command": command or f"robustarms leaderboard --out {out}",
                                                "pairs": len(todo), "wall_s": wall, "finished_at": now})
    if readme:
        write_readme_table(readme, results.to_markdown(rows))
        write_readme_findings(readme, findings.to_markdown(rows))
    return {"rows": rows, "wall_s": wall, "workers": workers, "pairs": len(todo)}


def _update_meta(path: str, rows: list[dict], run: dict) -> None:
    """A partial run's record in the whole run's meta file (its wall time stays the whole run's)."""
    try:
        with open(path, encoding="utf-8") as f:
            meta = json.load(f)
    except (OSError, json.JSONDecodeError):
        return  # not ours to repair: the next whole run rewrites it
    meta.update(rows=len(rows), seeds_per_row=seeds_per_row(rows))
    meta["partial_runs_since"] = meta.get("partial_runs_since", []) + [run]
    results.atomic_write(path, json.dumps(meta, indent=2) + "\n")


def seeds_per_row(rows: list[dict]) -> dict[str, dict[str, int]]:
    """Per learned policy name, per id: the training seeds behind its row (1 and ``preview``: one shipped
    model; a recipe: its ``n_seeds``)."""
    out: dict[str, dict[str, int]] = {}
    for r in rows:
        if r["kind"] in results.AGENT_KINDS:
            out.setdefault(r["policy"], {})[r["env_id"]] = int(float(r["n_seeds"]))
    return out


def _text(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def _has(text: str, begin: str, end: str) -> bool:
    return begin in text and end in text


def check_readme(path: str) -> None:
    """A README takes the findings (its findings markers), the whole table (its leaderboard markers), or
    both; one with neither is refused before any work."""
    text = _text(path)
    if not (_has(text, README_BEGIN, README_END) or _has(text, FINDINGS_BEGIN, FINDINGS_END)):
        raise ValueError(f"{path}: no {FINDINGS_BEGIN} … {FINDINGS_END} markers (the findings) and no "
                         f"{README_BEGIN} … {README_END} markers (the whole table) to write between")


def readme_rows(path: str) -> set[tuple[str, str]]:
    """The (env_id, policy) keys of the table between the README's leaderboard markers (none without them)."""
    text = _text(path)
    if not _has(text, README_BEGIN, README_END):
        return set()
    table = text.split(README_BEGIN, 1)[1].split(README_END, 1)[0]
    lines = [line for line in table.splitlines() if line.startswith("|")][2:]  # past the header and its rule
    cells = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    return {("robustarms/" + c[0], c[1]) for c in cells if len(c) >= 2}


def _check_readme_keeps_rows(readme: str, out: str, new: set) -> None:
    """Refuse, before any work, a README table that the written one would lose rows of: the table is
    rewritten from ``out`` alone, so ``out`` (with this run's rows) must hold every row it shows."""
    kept = {(r["env_id"], r["policy"]) for r in results.read(out)} | new
    lost = sorted(readme_rows(readme) - kept)
    if lost:
        shown = ", ".join(f"{e.split('/')[-1]} {p}" for e, p in lost[:4]) + (" …" if len(lost) > 4 else "")
        raise ValueError(f"--readme {readme}: its table has {len(lost)} row{'s' if len(lost) != 1 else ''} that {out} "
                         f"will not hold ({shown}); the table is rewritten from --out alone, so pass the full "
                         f"leaderboard as --out (its other rows are kept) or leave out --readme")


def _write_between(path: str, begin: str, end: str, table: str) -> None:
    """``table`` between the markers of ``path``, where it has them (the rest of the file unchanged)."""
    text = _text(path)
    if _has(text, begin, end):
        head, rest = text.split(begin, 1)
        results.atomic_write(path, f"{head}{begin}\n{table}{end}{rest.split(end, 1)[1]}")


def write_readme_table(path: str, table: str) -> None:
    """The whole Markdown table between the README's leaderboard markers, where it has them."""
    _write_between(path, README_BEGIN, README_END, table)


def write_readme_findings(path: str, table: str) -> None:
    """The findings table between the README's findings markers, where it has them."""
    _write_between(path, FINDINGS_BEGIN, FINDINGS_END, table)
