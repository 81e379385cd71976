"""``robustarms sweep SWEEP.yml --backend {local,ray}``: a grid of train-then-evaluate jobs.

The grid is algorithms × environments × seeds (× residual or not). Each job trains one agent into
``<out>/<name>/<env>_<seed>/`` and evaluates it; the rows, one per (env, ``<name>-seed<seed>``),
are merged into the sweep's leaderboard CSV. ``local`` runs the jobs on a process pool; ``ray`` runs
the same function as Ray tasks (``--address`` for an existing cluster, else a local instance). Jobs
pin torch to one thread, so a job's result does not depend on the backend.

A job whose run folder already holds a finished model trained with the same configuration (the whole
``config.yml`` but the device) is *reused*: evaluated, not retrained. One whose stored configuration
differs is refused before any work, naming the keys that differ, unless ``--refresh`` (``refresh:
true``), which retrains it from scratch. Everything — keys, types, algorithms, ids, hyperparameter
files, ``eval`` keywords, the leaderboard file — is checked before the first job starts.

A sweep file (YAML, read with ``yaml.safe_load``; ``examples/sweep.yml`` is one)::

    algos: [sac, ppo]                  # required, from ppo, sac, td3
    envs: [robustarms/UArmII-AAA-v1]   # required, registered ids
    seeds: [0, 1]                      # required, integers >= 0
    residual: null                     # or a registered base policy: hinf, lin-brandt, pd
    robust: false                      # the robust kind (randomized plants and the adversary)
    timesteps: 20000                   # optional: else each hyperparameter file's n_timesteps
    hyperparams: null                  # optional: a YAML file instead of train/hyperparams/<algo>.yml
    params: {}                         # optional: hyperparameters over the file's entry (train's --params)
    out: runs/sweep                    # run folders
    leaderboard: runs/sweep/leaderboard.csv
    eval: {episodes: 5, worst_case: true, robustness: true}   # keywords of robustarms.eval.evaluate; its seed
                                       # defaults to the first validation seed (a sweep is where choices are made)
    refresh: false                     # retrain runs whose stored configuration differs
"""

from __future__ import annotations

import inspect
import itertools
import os
import shutil

from robustarms.seeds import VALIDATION

KEYS = {"algos", "envs", "seeds", "residual", "robust", "timesteps", "out", "leaderboard", "eval", "hyperparams",
        "params", "refresh"}
EVAL_KEYS = {"episodes": int, "seed": int, "worst_case": bool, "robustness": bool, "population": int,
             "iterations": int, "repetitions": int, "env_kwargs": dict}


def _read_yaml(path: str):
    import yaml  # here, not above: the front door's parser reads this module's docstring with the standard library alone

    if not os.path.isfile(path):
        raise ValueError(f"sweep file {path!r} does not exist")
    try:
        with open(path, encoding="utf-8") as f:
            return yaml.safe_load(f) or {}
    except (yaml.YAMLError, UnicodeDecodeError) as e:
        raise ValueError(f"sweep file {path!r} is not valid YAML: {' '.join(str(e).split())}") from None


def _int(path, key, v, low):
    if isinstance(v, bool) or not isinstance(v, int) or v < low:
        raise ValueError(f"{path}: {key} must be integers >= {low}, found {v!r}")
    return v


def _check_eval(path: str, spec: dict) -> dict:
    from robustarms.eval.evaluate import evaluate

    ev = spec.get("eval") or {}
    if not isinstance(ev, dict):
        raise ValueError(f"{path}: 'eval' must be a mapping of {', '.join(EVAL_KEYS)}, found {ev!r}")
    assert set(EVAL_KEYS) <= set(inspect.signature(evaluate).parameters)
    for k, v in ev.items():
        if k not in EVAL_KEYS:
            raise ValueError(f"{path}: unknown eval key {k!r}; valid: {', '.join(EVAL_KEYS)}")
        kind = EVAL_KEYS[k]
        if kind is int:
            _int(path, f"eval {k}", v, 0 if k == "seed" else 2 if k == "population" else 1)
        elif not isinstance(v, kind):
            raise ValueError(f"{path}: eval {k} must be a {kind.__name__}, found {v!r}")
    return dict(ev)


def load_sweep(path: str) -> dict:
    """The sweep file, every key and value checked (errors name the file, the key and the value)."""
    spec = _read_yaml(path)
    if not isinstance(spec, dict):
        raise ValueError(f"{path}: a sweep file is a mapping with the keys {sorted(KEYS)}")
    unknown = set(spec) - KEYS
    if unknown:
        raise ValueError(f"{path}: unknown keys {sorted(unknown)}; allowed: {sorted(KEYS)}")
    for key in ("algos", "envs", "seeds"):
        if not isinstance(spec.get(key), list) or not spec[key]:
            raise ValueError(f"{path}: '{key}' must be a non-empty list, found {spec.get(key)!r}")
    from robustarms.baselines import policy_names
    from robustarms.envs import check_id

    from . import ALGOS

    for a in spec["algos"]:
        if a not in ALGOS:
            raise ValueError(f"{path}: unknown algorithm {a!r}; valid: {', '.join(ALGOS)}")
    for e in spec["envs"]:
        try:
            check_id(e)
        except ValueError as err:
            raise ValueError(f"{path}: {err}") from None
    for s in spec["seeds"]:
        _int(path, "seeds", s, 0)
    for key in ("algos", "envs", "seeds"):  # a repeat would train two jobs into one run folder
        repeated = sorted({str(v) for v in spec[key] if spec[key].count(v) > 1})
        if repeated:
            raise ValueError(f"{path}: '{key}' repeats {', '.join(repeated)}; each (algo, env, seed) trains one run "
                             f"folder, so list each once")
    if spec.get("timesteps") is not None:
        _int(path, "timesteps", spec["timesteps"], 1)
    bases = policy_names(residual_base=True)
    if spec.get("residual") is not None and spec["residual"] not in bases:
        raise ValueError(f"{path}: residual must be null or one of {', '.join(bases)}, found {spec['residual']!r}")
    for key in ("refresh", "robust"):
        if not isinstance(spec.get(key, False), bool):
            raise ValueError(f"{path}: {key} must be true or false, found {spec[key]!r}")
    for key in ("out", "leaderboard", "hyperparams"):
        if spec.get(key) is not None and not isinstance(spec[key], str):
            raise ValueError(f"{path}: {key} must be a path, found {spec[key]!r}")
    from .train import check_params

    try:
        spec["params"] = check_params(spec.get("params"))
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None
    spec.setdefault("out", "runs/sweep")
    spec.setdefault("leaderboard", os.path.join(spec["out"], "leaderboard.csv"))
    spec["eval"] = {"seed": VALIDATION.start, **_check_eval(path, spec)}
    from robustarms.arguments import check_distinct

    check_distinct({"the sweep's leaderboard": spec["leaderboard"]},
                   {"the sweep file": path, "its hyperparams file": spec.get("hyperparams")})
    return spec


def jobs(spec: dict) -> list[dict]:
    return [{"algo": a, "env_id": e, "seed": int(s), "residual": spec.get("residual"), "robust": bool(spec.get("robust")),
             "timesteps": spec.get("timesteps"),
             "out": spec["out"], "hyperparams": spec.get("hyperparams"), "params": dict(spec.get("params") or {}),
             "eval": dict(spec["eval"])}
            for a, e, s in itertools.product(spec["algos"], spec["envs"], spec["seeds"])]


# keys a later version added to config.yml, with the value every run before it had (a mapping: keys added
# inside that entry)
ADDED_KEYS = {"stagger": False, "progress_input": True, "action_repeat": 1, "nominal_fraction": 0.0,
              "reward": {"locked_weight": 0.0}}


def _differences(stored: dict, planned: dict) -> list[str]:
    stored = dict(stored)  # a run from before a key existed ran with its old behaviour
    for key, old in ADDED_KEYS.items():
        if not isinstance(old, dict):
            stored.setdefault(key, old)
        elif isinstance(stored.get(key), dict):
            stored[key] = {**old, **stored[key]}
    keys = (set(stored) | set(planned)) - {"device"}
    return sorted(k for k in keys if stored.get(k) != planned.get(k))


def prepare(spec: dict, refresh: bool = False) -> list[dict]:
    """The jobs, each planned (hyperparameters resolved and checked) and marked ``reuse`` when its run
    folder holds a finished model of the same configuration. A finished run of another configuration
    is refused unless ``refresh`` (then its folder is removed, only after every job has been checked)."""
    import yaml

    from .train import plan, run_folder

    todo, stale = jobs(spec), []
    for job in todo:
        planned = plan(job["algo"], job["env_id"], job["timesteps"], job["seed"], job["residual"],
                       hyperparams=job["hyperparams"], robust=job["robust"], params=job.get("params"))
        run = run_folder(job["out"], job["algo"], job["env_id"], job["seed"], job["residual"], job["robust"])
        job["reuse"] = False
        if (run / "model.zip").exists():
            try:
                stored = yaml.safe_load((run / "config.yml").read_text(encoding="utf-8")) or {}
            except (OSError, yaml.YAMLError):
                stored = {}
            diff = _differences(stored, planned.to_dict())
            job["reuse"] = not diff
            if diff:
                stale.append((run, diff))
    if stale and not refresh:
        listed = "; ".join(f"{run} ({', '.join(diff)})" for run, diff in stale)
        raise ValueError(f"finished runs were trained with another configuration: {listed}; pass --refresh "
                         f"(refresh: true) to retrain them, or change 'out'")
    for run, _ in stale:
        shutil.rmtree(run)
    return todo


def run_job(job: dict) -> dict:
    """Train one agent (or reuse its finished run) and evaluate it; returns its leaderboard row."""
    import torch

    torch.set_num_threads(1)
    from robustarms.eval.evaluate import evaluate

    from .train import policy_name, run_folder, train

    run = run_folder(job["out"], job["algo"], job["env_id"], job["seed"], job["residual"], job["robust"])
    if not job.get("reuse"):
        train(job["algo"], job["env_id"], job["timesteps"], job["seed"], job["residual"], out=job["out"],
              hyperparams=job["hyperparams"], progress=False, robust=job["robust"], params=job.get("params"))
    row = evaluate(job["env_id"], str(run / "model.zip"), progress=False, **job["eval"])
    row["policy"] = f"{policy_name(job['algo'], job['residual'], job['robust'])}-seed{job['seed']}"
    row["reused"] = bool(job.get("reuse"))
    return row


def sweep(path: str, backend: str = "local", workers: int | None = None, address: str | None = None,
          progress: bool = True, refresh: bool = False) -> list[dict]:
    """Run every job of the sweep file on ``backend``; returns the rows written to its leaderboard (each
    with ``reused``: evaluated from an existing run of the same configuration)."""
    from tqdm.auto import tqdm

    from robustarms.arguments import check_writable
    from robustarms.eval import results as lb
    from robustarms.eval.parallel import BACKENDS, check_ray, run_jobs

    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    if backend == "ray":
        check_ray()
    spec = load_sweep(path)
    lb.read(spec["leaderboard"])  # a malformed file is refused before any work
    check_writable(spec["leaderboard"], "sweep leaderboard")
    check_writable(spec["out"], "sweep out", folder=True)
    todo = prepare(spec, refresh or spec.get("refresh", False))
    rows = []
    bar = tqdm(total=len(todo), desc=f"sweep ({backend})", unit="job", disable=not progress)
    for row in run_jobs(run_job, todo, backend, workers, address):
        rows.append(row)
        lb.update(spec["leaderboard"], [{k: v for k, v in row.items() if k in lb.WRITTEN}])
        bar.update(1)
    bar.close()
    return rows
