"""``robustarms sweep SWEEP.yml --backend {local,ray}``: a grid of train-then-evaluate jobs.

The grid is algorithms × environments × seeds (× residual or not). Each job trains one agent into
``<out>/<name>/<env>_<seed>/`` and evaluates it; the rows, one per (env, ``<name>-seed<seed>``),
are merged into the sweep's leaderboard CSV. ``local`` runs the jobs on a process pool; ``ray`` runs
the same function as Ray tasks (``--address`` for an existing cluster, else a local instance). Jobs
pin torch to one thread, so a job's result does not depend on the backend.

A sweep file (YAML, read with ``yaml.safe_load``)::

    algos: [sac, ppo]
    envs: [robustarms/UArmII-AAA-v1]
    seeds: [0, 1]
    residual: null           # or hinf
    timesteps: 20000         # optional: else each hyperparameter file's n_timesteps
    out: runs/sweep
    leaderboard: runs/sweep/leaderboard.csv
    eval: {episodes: 5, worst_case: true, robustness: true}
"""

from __future__ import annotations

import itertools
import os

import yaml

KEYS = {"algos", "envs", "seeds", "residual", "timesteps", "out", "leaderboard", "eval", "hyperparams"}


def load_sweep(path: str) -> dict:
    with open(path, encoding="utf-8") as f:
        spec = yaml.safe_load(f) or {}
    if not isinstance(spec, dict):
        raise ValueError(f"{path}: a sweep file is a mapping with the keys {sorted(KEYS)}")
    unknown = set(spec) - KEYS
    if unknown:
        raise ValueError(f"{path}: unknown keys {sorted(unknown)}; allowed: {sorted(KEYS)}")
    for key in ("algos", "envs", "seeds"):
        if not isinstance(spec.get(key), list) or not spec[key]:
            raise ValueError(f"{path}: '{key}' must be a non-empty list")
    from robustarms.envs import check_id

    from .train import ALGOS

    for a in spec["algos"]:
        if a not in ALGOS:
            raise ValueError(f"{path}: unknown algorithm {a!r}; valid: {', '.join(ALGOS)}")
    for e in spec["envs"]:
        try:
            check_id(e)
        except ValueError as err:
            raise ValueError(f"{path}: {err}") from None
    spec.setdefault("out", "runs/sweep")
    spec.setdefault("leaderboard", os.path.join(spec["out"], "leaderboard.csv"))
    spec.setdefault("eval", {})
    return spec


def jobs(spec: dict) -> list[dict]:
    return [{"algo": a, "env_id": e, "seed": int(s), "residual": spec.get("residual"), "timesteps": spec.get("timesteps"),
             "out": spec["out"], "hyperparams": spec.get("hyperparams"), "eval": dict(spec["eval"])}
            for a, e, s in itertools.product(spec["algos"], spec["envs"], spec["seeds"])]


def run_job(job: dict) -> dict:
    """Train one agent (or reuse its finished run) and evaluate it; returns its leaderboard row."""
    import torch

    torch.set_num_threads(1)
    from robustarms.eval.evaluate import evaluate

    from .train import policy_name, run_folder, train

    run = run_folder(job["out"], job["algo"], job["env_id"], job["seed"], job["residual"])
    if not (run / "model.zip").exists():
        train(job["algo"], job["env_id"], job["timesteps"], job["seed"], job["residual"], out=job["out"],
              hyperparams=job["hyperparams"], progress=False)
    row = evaluate(job["env_id"], str(run / "model.zip"), progress=False, **job["eval"])
    row["policy"] = f"{policy_name(job['algo'], job['residual'])}-seed{job['seed']}"
    return row


def sweep(path: str, backend: str = "local", workers: int | None = None, address: str | None = None,
          progress: bool = True) -> list[dict]:
    """Run every job of the sweep file on ``backend``; returns the rows written to its leaderboard."""
    from tqdm.auto import tqdm

    from robustarms.eval import results as lb
    from robustarms.eval.parallel import BACKENDS, check_ray, run_jobs

    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    if backend == "ray":
        check_ray()
    spec = load_sweep(path)
    lb.read(spec["leaderboard"])  # a malformed file is refused before any work
    todo = jobs(spec)
    rows = []
    bar = tqdm(total=len(todo), desc=f"sweep ({backend})", unit="job", disable=not progress)
    for row in run_jobs(run_job, todo, backend, workers, address):
        rows.append(row)
        lb.update(spec["leaderboard"], [{k: v for k, v in row.items() if k in lb.COLUMNS}])
        bar.update(1)
    bar.close()
    return rows
