"""Robustness suite (docs/design.md §6): the category sweep over model errors and perturbations.

One table, :data:`CATEGORIES`, says what the suite runs: each category's name (its CSV column is
``robustness_<name>``), the perturbation wrapper it drives (a key of
:data:`~robustarms.eval.perturbations.WRAPPERS`, or none for the plant's own parameters) and its
levels. The suite, the batched perturbations and the leaderboard's columns are all read from it.

Levels of each category are swept with ``repetitions`` seeds on the nominal load with no other
disturbance; a run succeeds when it ends within 1° of the targets without diverging. A category's
score is its fraction of successes, ``robustness_score`` their mean. ``robustness_error_deg`` is the
median final error over every episode of the suite (a diverged episode counts as infinite): a
continuous companion that still ranks policies that never reach the 1° band. The suite runs as one
:class:`~robustarms.envs.batched.BatchedArmEnv` (settings × repetitions instances, each with its own
plant and perturbation level, :mod:`.perturbations`), all categories together, so the policy sees
one batch per step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from robustarms.envs.batched import BatchedArmEnv

from .intervals import suite_intervals
from .metrics import episode_metrics
from .perturbations import WRAPPERS, BatchedPerturbations
from .rollout import rollout_batched


@dataclass(frozen=True)
class Category:
    """A robustness category: ``settings(robot)`` lists its levels as ``(env kwargs, perturbation
    spec, label)``; ``wrapper`` is the perturbation key it drives (None: environment keywords only)."""

    name: str
    wrapper: str | None
    settings: Callable

    @property
    def column(self) -> str:
        return f"robustness_{self.name}"


def _model(robot):
    out = [({f"{k}_scale": s}, {}, f"{k}_scale={s}") for k in ("mass", "inertia", "friction") for s in (0.75, 1.25)]
    return out + [({"load": e}, {}, f"load={e}") for e in (0.0, 0.5, 1.0)]


def _levels(key: str, levels, label: str):
    return lambda robot: [({}, {key: v}, label.format(v)) for v in levels]


# Levels in physical units; torque noise as a fraction of the torque limit; pulse amplitudes in
# multiples of the robot's ``random`` disturbance bound.
CATEGORIES = (
    Category("model", None, _model),
    Category("velocity_noise", "velocity_std", _levels("velocity_std", (0.01, 0.03, 0.1), "std={} rad/s")),
    Category("torque_noise", "torque_std", _levels("torque_std", (0.01, 0.03, 0.1), "std={} of limit")),
    Category("actuator_lag", "lag_tau", _levels("lag_tau", (0.005, 0.01, 0.02), "tau={} s")),
    Category("delay", "delay", _levels("delay", (0.005, 0.01, 0.02), "delay={} s")),
    Category("torque_pulses", "pulses",
             lambda robot: [({}, {"pulses": a}, f"pulses {a:g} N·m") for a in np.array([1, 2, 4]) * robot.random_amplitude]),
)
CATEGORY_NAMES = tuple(c.name for c in CATEGORIES)
CATEGORY_COLUMNS = tuple(c.column for c in CATEGORIES)
assert all(c.wrapper is None or c.wrapper in WRAPPERS for c in CATEGORIES)


def suite(robot) -> dict[str, list[tuple[dict, dict, str]]]:
    """Category name → its settings for ``robot``."""
    return {c.name: c.settings(robot) for c in CATEGORIES}


def category_batch(env_id: str, settings, repetitions: int, env_kwargs: dict, threads: int | None = None):
    """One batched env running every setting of a category ``repetitions`` times side by side."""
    instance_kwargs = [kw for kw, _, _ in settings for _ in range(repetitions)]
    specs = [spec for _, spec, _ in settings for _ in range(repetitions)]
    venv = BatchedArmEnv(env_id, len(specs), threads, instance_kwargs=instance_kwargs, **env_kwargs)
    return BatchedPerturbations(venv, specs) if any(specs) else venv


def robustness_suite(env_id: str, policy, env_kwargs: dict | None = None, repetitions: int = 2, seed: int = 0,
                     progress=None) -> dict:
    """Scores per category (``robustness_<category>``), ``robustness_score``, ``robustness_error_deg``,
    the per-setting successes (``robustness_detail``), the 95 % intervals of the two summary numbers
    (``intervals``, :func:`~robustarms.eval.intervals.suite_intervals`) and the episodes (``episodes``).

    Every setting runs ``repetitions`` episodes (seeds ``seed``, ``seed + 1``, …) on the nominal load
    with ``disturbance="none"`` unless the category sets them — all settings of all categories side by
    side in one batch (each instance has its own plant and perturbation level, so an episode is what it
    would be in a batch of its own; one loop instead of one per category).
    """
    if isinstance(repetitions, bool) or int(repetitions) != repetitions or int(repetitions) < 1:
        raise ValueError(f"repetitions must be an integer >= 1, found {repetitions!r}")
    repetitions = int(repetitions)
    base = dict(env_kwargs or {})
    probe = BatchedArmEnv(env_id, 1, **base).proto
    base.setdefault("load", probe.nominal_load)
    base["disturbance"] = "none"
    per_cat = [cat.settings(probe.robot) for cat in CATEGORIES]
    venv = category_batch(env_id, [s for settings in per_cat for s in settings], repetitions, base)
    seeds = [seed + i % repetitions for i in range(venv.num_envs)]
    m = episode_metrics(rollout_batched(venv, policy, seeds, progress=progress))
    venv.close()
    finals = np.where(m["diverged"], np.inf, m["final_error_deg"])
    out, detail, at, sizes = {}, {}, 0, []
    for cat, settings in zip(CATEGORIES, per_cat, strict=True):
        sizes.append(len(settings) * repetitions)
        ok = m["success"][at:at + len(settings) * repetitions]
        at += len(settings) * repetitions
        out[cat.column] = float(np.mean(ok))
        detail[cat.name] = {label: float(np.mean(ok[j * repetitions:(j + 1) * repetitions]))
                            for j, (_, _, label) in enumerate(settings)}
    out["robustness_score"] = float(np.mean([out[c] for c in CATEGORY_COLUMNS]))
    out["robustness_error_deg"] = float(np.median(finals))
    out["robustness_detail"] = detail
    out["intervals"] = suite_intervals(m["success"], finals, sizes, seed)
    out["episodes"] = {"success": m["success"], "final_error_deg": finals, "sizes": sizes}
    return out


def suite_size(repetitions: int = 2) -> int:
    """Episodes one suite runs (for progress bars)."""
    from robustarms.envs import UARM2

    return sum(len(c.settings(UARM2)) for c in CATEGORIES) * int(repetitions)
