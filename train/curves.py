"""Learning curves: the agent's tracking on fixed seeds against training steps, written as it trains.

Every ``every`` env steps (and at the end) the model in training is run — as it will be evaluated,
through the same residual composition — on ``episodes`` episodes of the training
environment's own randomization with fixed seeds of the validation range
(:data:`robustarms.seeds.VALIDATION`: 1 000 000, 1 000 001, …; a curve is what checkpoints and A/B
are chosen on, so never the test seeds), on the batched env; the run folder gets
``learning_curve.csv`` (steps and the metrics marked ``curve`` in :data:`robustarms.eval.metrics.METRICS`) and
``learning_curve.png``. A resumed run appends to its curve.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

from robustarms.eval.metrics import aggregate, columns
from robustarms.plotting import pyplot

FIELDS = ("steps",) + columns(curve=True)


def score(venv, policy, steps: float) -> dict:
    """One curve point: ``policy`` on every instance of ``venv`` with the first validation seeds."""
    from robustarms.eval.metrics import episode_metrics
    from robustarms.eval.rollout import rollout_batched
    from robustarms.seeds import VALIDATION

    row = aggregate(episode_metrics(rollout_batched(venv, policy, VALIDATION.seeds(venv.num_envs))))
    return {"steps": float(steps), **{c: row[c] for c in FIELDS[1:]}}


def read_curve(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def write_curve(folder: Path, rows: list[dict], title: str) -> None:
    """``learning_curve.csv`` and ``learning_curve.png`` of ``rows`` in ``folder``."""
    tmp = folder / ".learning_curve.csv.tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, folder / "learning_curve.csv")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    steps = [r["steps"] for r in rows]
    ax.plot(steps, [r["rms_error_deg"] for r in rows], marker="o", ms=3, label="RMS tracking error")
    ax.plot(steps, [r["final_error_deg"] for r in rows], marker="s", ms=3, label="final error")
    ax.axhline(1.0, color="0.5", ls=":", lw=0.8, label="1° success band")
    if rows and max(max(r["rms_error_deg"], r["final_error_deg"]) for r in rows) > 20:
        ax.set_yscale("log")
    ax.set_xlabel("training steps")
    ax.set_ylabel("degrees (mean over fixed seeds)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(folder / "learning_curve.png", dpi=110)
    plt.close(fig)


def learning_curve_callback(env_id: str, env_kwargs: dict, residual: str | None, scale: float, every: int,
                            episodes: int, folder: Path, title: str, inputs=None):
    """An SB3 callback that evaluates and records the curve (see the module docstring); ``inputs``
    (None: the raw observation) returns the agent's current
    :class:`~robustarms.baselines.agent_inputs.AgentInputs`."""
    from stable_baselines3.common.callbacks import BaseCallback

    from robustarms.baselines import make_policy
    from robustarms.baselines.agent_inputs import AgentPolicy
    from robustarms.baselines.residual import ResidualPolicy
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.envs.task_spec import TaskSpec

    class Curve(BaseCallback):
        def _on_training_start(self) -> None:
            self.rows = read_curve(folder / "learning_curve.csv")
            self.next = (self.num_timesteps // every + 1) * every
            task = TaskSpec.make(env_id, **env_kwargs)
            self.venv = BatchedArmEnv(task, episodes)
            self.base = make_policy(residual, task) if residual else None

        def policy(self):
            """The model in training as it is evaluated: its inputs, then the residual composition."""
            model = AgentPolicy(self.model, inputs()) if inputs is not None else self.model
            return ResidualPolicy(model, self.base, scale) if (self.base is not None or scale != 1.0) else model

        def _record(self) -> None:
            row = score(self.venv, self.policy(), self.num_timesteps)
            self.rows = [r for r in self.rows if r["steps"] < row["steps"]] + [row]
            write_curve(folder, self.rows, title)

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next:
                self._record()
                self.next += every
            return True

        def _on_training_end(self) -> None:
            # always: a point taken during the last rollout predates PPO's last update (it is replaced)
            self._record()

    return Curve()
