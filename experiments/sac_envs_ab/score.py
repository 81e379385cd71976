"""Score the SAC envs A/B's runs on the validation seeds (issue 34, item 4; docs/seeds.md: choices are made there).

    python experiments/sac_envs_ab/score.py OUT/1env/sac/UArmII-AAA-v1_{0,1} OUT/8env/sac/UArmII-AAA-v1_0 --out results.csv

Each run: 30 episodes from the first validation seed under the env's own randomization (tracking numbers
and the nominal-load L2 gain; no worst-case search or robustness suite), with its training wall time and
the arm (its n_envs and gradient steps per env step). Prints one line per run and the arms' means.
"""

import argparse
import csv
import json
from pathlib import Path

import numpy as np
import yaml

from robustarms.eval.evaluate import evaluate
from robustarms.seeds import VALIDATION

NUMBERS = ("rms_error_deg", "final_error_deg", "success_rate", "l2_gain")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+")
    p.add_argument("--episodes", type=int, default=30)
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    rows = []
    for run in map(Path, a.runs):
        config = yaml.safe_load((run / "config.yml").read_text())
        r = evaluate(config["env_id"], str(run / "model.zip"), episodes=a.episodes, seed=VALIDATION.start,
                     worst_case=False, robustness=False, progress=False)
        hp = config["hyperparameters"]
        updates = hp.get("gradient_steps", 1) / (hp.get("train_freq", 1) * config["n_envs"])
        row = {"run": str(run), "env_id": config["env_id"], "n_envs": config["n_envs"],
               "updates_per_env_step": updates, "seed": config["seed"],
               "train_wall_s": json.loads((run / "train.json").read_text())["wall_s"],
               **{k: float(r[k]) for k in NUMBERS}}
        rows.append(row)
        print({k: row[k] for k in ("n_envs", "updates_per_env_step", "seed", "train_wall_s", *NUMBERS)}, flush=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for n, u in sorted({(r["n_envs"], r["updates_per_env_step"]) for r in rows}):
        arm = [r for r in rows if (r["n_envs"], r["updates_per_env_step"]) == (n, u)]
        means = ", ".join(f"{k} {np.mean([r[k] for r in arm]):.4g}" for k in ("train_wall_s", *NUMBERS))
        print(f"n_envs {n}, {u:g} updates per env step: {len(arm)} seeds, mean {means}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
