"""Recipes (docs/seeds.md): a learned kind on one id, trained from ≥ 5 seeds with one configuration.

A learned leaderboard row measures a method, not a draw: the same command (only ``--seed`` differs)
trained from ``RECIPE_SEEDS`` or more training seeds, each seed scored on the leaderboard's test
episodes, the row the interquartile mean over seeds with a stratified bootstrap interval
(:func:`~robustarms.eval.intervals.recipe_estimates`). A recipe lives in its shipped agent's folder
``models/<id>/<name>/``:

| file | what |
|---|---|
| ``seeds/seed<k>/`` | seed k's run folder (model, config, normalisation, learning curve; no checkpoints) |
| ``recipe.json`` | the seeds, the training command, each seed's training wall time, the shipped seed and why |
| ``seeds.csv`` | each seed's own leaderboard row on the test seeds (``<name>-seed<k>``) |
| ``seeds.npz`` | each seed's per-episode numbers, which the row's interval resamples |
| ``model.zip``, … | the shipped seed's files: the seed of median *validation* RMS (its learning curve's last |
|  | point, on validation seeds), so that no test score chooses it |

``robustarms recipe ship`` makes the folder from finished runs; ``robustarms recipe score`` scores every
seed with the leaderboard's settings (the costly part: one full evaluation per seed), after which the
leaderboard's row for the recipe is read from these files in a fraction of a second and refused if
they were scored with other settings.
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
from pathlib import Path

import numpy as np
import yaml

from robustarms.seeds import RECIPE_SEEDS

from . import results
from .intervals import INTERVAL_METRICS, recipe_estimates
from .load_policy import models_folder
from .provenance import utc_now, version
from .robustness import CATEGORY_COLUMNS

RECIPE = "recipe.json"
SEEDS_CSV, SEEDS_NPZ = "seeds.csv", "seeds.npz"
RUN_FILES = ("model.zip", "config.yml", "vecnormalize.pkl", "algo.txt", "kind.txt", "name.txt", "inputs.json",
             "residual.json", "adversary.json", "train.json", "command.txt", "learning_curve.csv", "learning_curve.png")
SCALARS = ("l2_gain_worst", "robustness_score", *CATEGORY_COLUMNS, "robustness_error_deg")  # one value per seed
SETTINGS = ("episodes", "seed", "population", "iterations", "repetitions")


def recipe_folder(env_id: str, name: str) -> Path:
    return Path(models_folder()) / env_id.split("/")[-1] / name


def is_recipe(env_id: str, name: str) -> bool:
    return (recipe_folder(env_id, name) / RECIPE).is_file()


def _config(run: Path) -> dict:
    path = run / "config.yml"
    if not (run / "model.zip").is_file() or not path.is_file():
        raise ValueError(f"{run}: not a finished run folder (no model.zip or config.yml)")
    return yaml.safe_load(path.read_text(encoding="utf-8")) or {}


def validation_rms(run: Path) -> float:
    """The run's last learning-curve RMS (validation seeds, robustarms.train.curves)."""
    path = run / "learning_curve.csv"
    if not path.is_file():
        raise ValueError(f"{run}: no learning_curve.csv, so no validation score to choose the shipped seed by")
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["rms_error_deg"])


def check_trained_to_budget(run: Path, config: dict) -> None:
    """Refuse a run stopped short: Ctrl-C or SIGTERM (a ``timeout``, a machine taken back) saves the model
    and a ``train.json`` at the steps reached, which looks finished, but a recipe trains every seed to the
    end of its budget (no per-seed stopping). A PPO run ends on a whole rollout, so at or past it."""
    path = run / "train.json"
    if not path.is_file():
        raise ValueError(f"{run}: no train.json, so not a finished run")
    steps, budget = int(json.loads(path.read_text(encoding="utf-8"))["steps"]), config.get("timesteps")
    if budget is not None and steps < int(budget):
        raise ValueError(f"{run} stopped at {steps} of its {int(budget)} steps (train.json): a recipe trains every "
                         f"seed to its budget; continue it with its command and --resume")


def check_runs(env_id: str, runs: list[Path]) -> list[dict]:
    """The runs' configurations, refused unless there are ≥ RECIPE_SEEDS runs of ``env_id``, each trained to
    its budget, that differ in their seed alone (every other key of ``config.yml`` but the device equal)."""
    if len(runs) < RECIPE_SEEDS:
        raise ValueError(f"a recipe needs >= {RECIPE_SEEDS} runs (training seeds), found {len(runs)}")
    configs = [_config(r) for r in runs]
    seeds = [c.get("seed") for c in configs]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"the runs repeat a training seed ({seeds}); a recipe's seeds are distinct")
    for run, c in zip(runs, configs, strict=True):
        if c.get("env_id") != env_id:
            raise ValueError(f"{run} was trained on {c.get('env_id')!r}, not {env_id}")
        diff = sorted(k for k in set(c) | set(configs[0]) if k not in ("seed", "device") and c.get(k) != configs[0].get(k))
        if diff:
            raise ValueError(f"{run} differs from {runs[0]} in {', '.join(diff)}: a recipe is one configuration "
                             f"and budget, only the seed may differ")
    for run, c in zip(runs, configs, strict=True):  # one configuration first: a budget that differs says so
        check_trained_to_budget(run, c)
    return configs


def ship(env_id: str, name: str, runs: list[str]) -> dict:
    """Copy the finished ``runs`` into ``models/<id>/<name>/seeds/`` and make the median-validation seed the
    shipped model; returns the recipe record. Everything is checked before anything is written."""
    runs = [Path(r) for r in runs]
    configs = check_runs(env_id, runs)
    val = [validation_rms(r) for r in runs]
    order = np.argsort(val, kind="stable")
    shipped = int(order[(len(order) - 1) // 2])
    folder = recipe_folder(env_id, name)
    staging = folder.with_name(folder.name + ".tmp-recipe")
    shutil.rmtree(staging, ignore_errors=True)
    (staging / "seeds").mkdir(parents=True)
    for run, c in zip(runs, configs, strict=True):
        dest = staging / "seeds" / f"seed{c['seed']}"
        dest.mkdir()
        for f in RUN_FILES:
            if (run / f).is_file():
                shutil.copy2(run / f, dest / f)
        (dest / "name.txt").write_text(name + "\n", encoding="utf-8")
    for f in RUN_FILES:
        src = staging / "seeds" / f"seed{configs[shipped]['seed']}" / f
        if src.is_file():
            shutil.copy2(src, staging / f)
    command = runs[0] / "command.txt"
    record = {"env_id": env_id, "name": name, "seeds": [int(c["seed"]) for c in configs],
              "command": command.read_text(encoding="utf-8").strip() if command.is_file() else None,
              "train_wall_s": {str(c["seed"]): _wall(r) for r, c in zip(runs, configs, strict=True)},
              # a seed resumed from a checkpoint that had no wall record: its wall counts from that step only
              "train_wall_counts_from": {str(c["seed"]): f for r, c in zip(runs, configs, strict=True)
                                         if (f := _wall(r, "wall_counts_from"))},
              "validation_rms_deg": {str(c["seed"]): v for c, v in zip(configs, val, strict=True)},
              "shipped_seed": int(configs[shipped]["seed"]),
              "shipped_because": "median validation RMS over the seeds (the last learning-curve point; validation seeds)",
              "shipped_at": utc_now()}
    (staging / RECIPE).write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    if folder.exists():
        shutil.rmtree(folder)
    staging.rename(folder)
    return record


def _wall(run: Path, key: str = "wall_s") -> float | None:
    path = run / "train.json"
    return json.loads(path.read_text(encoding="utf-8")).get(key) if path.is_file() else None


def read_recipe(env_id: str, name: str) -> dict:
    path = recipe_folder(env_id, name) / RECIPE
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a recipe record ({e})") from None
    if len(record.get("seeds", [])) < RECIPE_SEEDS:
        raise ValueError(f"{path}: {len(record.get('seeds', []))} seeds; a recipe needs >= {RECIPE_SEEDS}")
    return record


def score(env_id: str, name: str, settings: dict, progress=None) -> list[dict]:
    """Evaluate every seed of the recipe with the leaderboard's ``settings``; writes ``seeds.csv`` and
    ``seeds.npz`` (with the settings) and returns the seeds' rows."""
    from .evaluate import evaluate

    record = read_recipe(env_id, name)
    folder = recipe_folder(env_id, name)
    rows, arrays = [], {}
    for s in record["seeds"]:
        r = evaluate(env_id, str(folder / "seeds" / f"seed{s}" / "model.zip"), progress=False, **settings)
        r["policy"] = f"{name}-seed{s}"
        rows.append(r)
        arrays.update({f"seed{s}/{k}": np.asarray(v) for k, v in r["per_episode"].items()})
        if progress is not None:
            progress.update(1)
    arrays["settings"] = np.array(json.dumps({k: settings[k] for k in SETTINGS}, sort_keys=True))
    np.savez_compressed(folder / SEEDS_NPZ, **arrays)
    results.atomic_write(str(folder / SEEDS_CSV), results.to_csv([{k: v for k, v in r.items() if k in results.WRITTEN}
                                                                  for r in rows]))
    return rows


def recipe_row(env_id: str, name: str, settings: dict) -> dict:
    """The recipe's leaderboard row from its scored seeds: each number the IQM over seeds, its interval
    the stratified bootstrap; refused if the seeds were scored with other settings (or not at all)."""
    record = read_recipe(env_id, name)
    folder = recipe_folder(env_id, name)
    stale = f"run `robustarms recipe score --envs {env_id} --names {name}` with the leaderboard's settings"
    if not (folder / SEEDS_NPZ).is_file() or not (folder / SEEDS_CSV).is_file():
        raise ValueError(f"{folder}: the recipe's seeds are not scored; {stale}")
    with np.load(folder / SEEDS_NPZ) as z:
        stored = json.loads(str(z["settings"]))
        wanted = {k: settings[k] for k in SETTINGS}
        if stored != wanted:
            raise ValueError(f"{folder}: its seeds were scored with {stored}, the leaderboard asks for {wanted}; {stale}")
        per_seed = [{k.split("/", 1)[1]: z[k] for k in z.files if k.startswith(f"seed{s}/")} for s in record["seeds"]]
    seed_rows = {r["policy"]: r for r in results.read(str(folder / SEEDS_CSV))}
    rows = [seed_rows[f"{name}-seed{s}"] for s in record["seeds"]]
    est = recipe_estimates(per_seed, [{k: float(r[k]) for k in SCALARS} for r in rows], seed=settings["seed"])
    row = {"env_id": env_id, "policy": name, "kind": rows[0]["kind"], "episodes": settings["episodes"],
           "seed": settings["seed"], "version": version(), "created_at": utc_now(), "n_seeds": len(rows), "preview": 0}
    for metric, (value, lo, hi) in est.items():
        row[metric] = value
        if metric in INTERVAL_METRICS:
            row[f"{metric}_lo"], row[f"{metric}_hi"] = lo, hi
            row[f"{metric}_seed_min"], row[f"{metric}_seed_max"] = seed_range([float(r[metric]) for r in rows])
    return row


def seed_range(own: list[float]) -> tuple[float, float]:
    """The smallest and largest of the seeds' own numbers, NaN where no seed has one (a settle time where
    no episode of any seed settled); a seed without the number (NaN) is left out, not ranked."""
    have = [x for x in own if not math.isnan(x)]
    return (min(have), max(have)) if have else (math.nan, math.nan)


def recipes(env_ids: list[str]) -> list[tuple[str, str]]:
    """Every (env_id, name) with a recipe record."""
    return [(e, n) for e in env_ids for n in _names(e) if is_recipe(e, n)]


BUDGET: dict = {}  # "steps": the train layer's fn(config) -> the package command's total (the front door registers it)


def add_budget(fn) -> None:
    """Register ``fn(config) -> steps``: the total the package's command trains a run of ``config`` (a run's
    ``config.yml``) for, which is what every seed of its recipe trains; eval/ may not import train/."""
    BUDGET["steps"] = fn


def _preview_wall(folder: Path, budget) -> dict:
    """``scaled_wall`` of the preview run in ``folder`` (its ``train.json`` and ``config.yml``)."""
    path = folder / "train.json"
    info = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}
    if info.get("wall_s") is None:
        return {"wall_s": None, "scale": 1.0}
    return scaled_wall(info, _config(folder), budget)


def scaled_wall(info: dict, config: dict, budget) -> dict:
    """A preview's one run's wall (``info``, its train.json) scaled to its recipe's steps: the package
    command's (``budget(config)``), else the run's own plan (``config``'s ``timesteps``). They differ where the
    run was stopped short (AAP and APP sac: 1M and 1.1M of 1.5M) or the package budget was set since; a
    round-up to whole rollouts is no change."""
    one, steps = info["wall_s"], info.get("steps")
    target = budget(config) if budget is not None else config.get("timesteps")
    scale = float(target) / float(steps) if target and steps else 1.0
    scale = 1.0 if abs(scale - 1.0) < 0.01 else scale
    return {"wall_s": float(one) * scale, "scale": scale, "steps": steps, "target": target}


def walls(env_ids: list[str], budget=None) -> list[dict]:
    """What training every shipped learned agent of ``env_ids`` cost, in seconds of one process: a recipe's
    seeds' summed ``train.json`` walls (``recipe.json``), and for a single-seed preview its one run's wall,
    scaled to its recipe's steps (``scaled_wall``; ``budget`` or the registered one), times
    ``RECIPE_SEEDS``, an estimate of its recipe (``measured`` False). The walls were measured with other runs
    sharing the two cores, so they overstate a run alone."""
    budget = budget if budget is not None else BUDGET.get("steps")
    rows = []
    for e in env_ids:
        for n in _names(e):
            folder = recipe_folder(e, n)
            if is_recipe(e, n):
                recipe = read_recipe(e, n)
                w = recipe["train_wall_s"]
                rows.append({"env_id": e, "name": n, "seeds": len(w), "wall_s": sum(float(v) for v in w.values()),
                             "measured": True, "partial": len(recipe.get("train_wall_counts_from") or {})})
            elif (folder / "model.zip").is_file():
                one = _preview_wall(folder, budget)
                rows.append({**one, "env_id": e, "name": n, "seeds": 1, "measured": False,
                             "wall_s": None if one["wall_s"] is None else RECIPE_SEEDS * one["wall_s"]})
    return rows


def walls_markdown(rows: list[dict]) -> str:
    """``walls`` as the Markdown table docs/seeds.md shows, with the totals."""
    lines = ["| id | agent | recipe | training (h of one process) |", "|---|---|---|---|"]
    for r in rows:
        hours = "–" if r["wall_s"] is None else f"{r['wall_s'] / 3600:.2f}"
        scaled = (f", × {r['scale']:.2f}: the recipe's {_steps(r['target'])} steps, the run's {_steps(r['steps'])}"
                  if r.get("scale", 1.0) != 1.0 else "")
        what = f"{r['seeds']} seeds, measured" if r["measured"] else f"a preview: {RECIPE_SEEDS} × its one run (estimate{scaled})"
        if r.get("partial"):
            what += f" ({r['partial']} seed{'s' if r['partial'] > 1 else ''} counted from a resume on: an undercount)"
        lines.append(f"| {r['env_id'].split('/')[-1]} | {r['name']} | {what} | {hours} |")
    done = sum(r["wall_s"] for r in rows if r["measured"])
    left = sum(r["wall_s"] or 0.0 for r in rows if not r["measured"])
    n_done = sum(r["measured"] for r in rows)
    n_left = len(rows) - n_done
    rest = ("" if n_left == 0 else f"the {n_left} " + ("preview's recipe" if n_left == 1 else "previews' recipes")
            + f" ≈ {left / 3600:.1f} h more (estimated); ")
    lines += ["", f"Recipes trained: {n_done} of {len(rows)}, {done / 3600:.1f} h measured; {rest}the whole set ≈ "
                  f"{(done + left) / 3600:.1f} h of one process, ≈ {(done + left) / 7200:.1f} h with two runs side by side."]
    return "\n".join(lines) + "\n"


def _steps(n) -> str:
    return f"{n / 1e6:g}M" if n >= 100_000 else str(int(n))


WALLS_BLOCK = ("<!-- recipe walls: generated by `robustarms recipe walls --update docs/seeds.md`; tests/test_recipes.py "
               "checks it is current -->\n", "<!-- end recipe walls -->")


def update_walls_block(path: str, table: str) -> None:
    """Replace the recipe-walls block of the Markdown file ``path`` (between ``WALLS_BLOCK``'s markers) by ``table``."""
    if not Path(path).is_file():
        raise ValueError(f"--update {path}: no such file")
    text = Path(path).read_text(encoding="utf-8")
    start, end = text.find(WALLS_BLOCK[0]), text.find(WALLS_BLOCK[1])
    if start < 0 or end < start:
        raise ValueError(f"{path}: no recipe walls block (the lines between '<!-- recipe walls: ...' and "
                         f"{WALLS_BLOCK[1]!r}, as in docs/seeds.md)")
    results.atomic_write(path, text[:start + len(WALLS_BLOCK[0])] + table + text[end:])


def _names(env_id: str) -> list[str]:
    d = Path(models_folder()) / env_id.split("/")[-1]
    return sorted(p.name for p in d.iterdir() if p.is_dir()) if d.is_dir() else []


def seeds_path(env_id: str, name: str) -> str:
    return os.path.join(recipe_folder(env_id, name), SEEDS_CSV)
