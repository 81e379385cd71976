"""Score every A/B run under OUT on 10 seeded episodes (seeds 100–109), nominal and randomized.

    python experiments/precision_ab/summarize.py OUT > OUT/results.csv
"""
import csv
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

import robustarms  # noqa: F401  (registers the ids)
from robustarms.envs.batched import BatchedArmEnv
from robustarms.eval.load_policy import load_policy
from robustarms.eval.metrics import episode_metrics
from robustarms.eval.rollout import rollout_batched

SEEDS = list(range(100, 110))
CONDITIONS = {"nominal": {"load": 0.0, "disturbance": "none"}, "randomized": {}}


def main(out: Path) -> None:
    w = csv.writer(sys.stdout)
    w.writerow(["candidate", "env_id", "steps", "condition", "rms_error_deg", "final_error_deg", "success_rate", "diverged"])
    for model in sorted(out.glob("*/*/*/model.zip")):
        run = model.parent
        config = yaml.safe_load((run / "config.yml").read_text())
        steps = yaml.safe_load((run / "train.json").read_text())["steps"]
        for cond, kwargs in CONDITIONS.items():
            env_id = config["env_id"]
            policy = load_policy(str(run), gym.make(env_id, **kwargs))
            m = episode_metrics(rollout_batched(BatchedArmEnv(env_id, len(SEEDS), **kwargs), policy, SEEDS))
            w.writerow([run.parent.parent.name, env_id, steps, cond, f"{np.mean(m['rms_error_deg']):.4g}",
                        f"{np.mean(m['final_error_deg']):.4g}", f"{np.mean(m['success']):.2f}",
                        int(np.sum(m["diverged"]))])
            sys.stdout.flush()


if __name__ == "__main__":
    main(Path(sys.argv[1]))
