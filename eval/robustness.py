"""Robustness suite (DESIGN.md §6): the category sweep over model errors and perturbations.

Levels of each category (:func:`suite`) are swept with ``repetitions`` seeds on the nominal load with
no other disturbance; a run succeeds when it ends within 1° of the targets without diverging. A
category's score is its fraction of successes, ``robustness_score`` their mean. Each category runs
as one :class:`~robustarms.envs.batched.BatchedArmEnv` (settings × repetitions instances, each with
its own plant and perturbation level, :mod:`.perturbations`), so the policy sees one batch per step.
"""

from __future__ import annotations

import numpy as np

from robustarms.envs.batched import BatchedArmEnv

from .metrics import episode_metrics
from .perturbations import BatchedPerturbations
from .rollout import rollout_batched


# Category → list of settings: (env kwargs, perturbation spec of perturb(), label). Levels in physical
# units; torque noise as a fraction of the torque limit; pulse amplitudes in multiples of the robot's
# ``random`` disturbance bound.
def suite(robot) -> dict[str, list[tuple[dict, dict, str]]]:
    A = robot.random_amplitude
    model = [({f"{k}_scale": s}, {}, f"{k}_scale={s}") for k in ("mass", "inertia", "friction") for s in (0.75, 1.25)]
    model += [({"load": e}, {}, f"load={e}") for e in (0.0, 0.5, 1.0)]
    return {
        "model": model,
        "velocity_noise": [({}, {"velocity_std": s}, f"std={s} rad/s") for s in (0.01, 0.03, 0.1)],
        "torque_noise": [({}, {"torque_std": s}, f"std={s} of limit") for s in (0.01, 0.03, 0.1)],
        "actuator_lag": [({}, {"lag_tau": t}, f"tau={t} s") for t in (0.005, 0.01, 0.02)],
        "delay": [({}, {"delay": d}, f"delay={d} s") for d in (0.005, 0.01, 0.02)],
        "perturbation": [({}, {"pulses": a}, f"pulses {a:g} N·m") for a in (A, 2 * A, 4 * A)],
    }


CATEGORIES = ("model", "velocity_noise", "torque_noise", "actuator_lag", "delay", "perturbation")


def category_batch(env_id: str, settings, repetitions: int, env_kwargs: dict, threads: int | None = None):
    """One batched env running every setting of a category ``repetitions`` times side by side."""
    instance_kwargs = [kw for kw, _, _ in settings for _ in range(repetitions)]
    specs = [spec for _, spec, _ in settings for _ in range(repetitions)]
    venv = BatchedArmEnv(env_id, len(specs), threads, instance_kwargs=instance_kwargs, **env_kwargs)
    return BatchedPerturbations(venv, specs) if any(specs) else venv


def robustness_suite(env_id: str, policy, env_kwargs: dict | None = None, repetitions: int = 2, seed: int = 0,
                     progress=None) -> dict:
    """Scores per category (``robustness_<category>``), ``robustness_score`` and the per-setting successes.

    Every setting runs ``repetitions`` episodes (seeds ``seed``, ``seed + 1``, …), all settings of a
    category in one batch, on the nominal load with ``disturbance="none"`` unless the category sets them.
    """
    if isinstance(repetitions, bool) or int(repetitions) != repetitions or int(repetitions) < 1:
        raise ValueError(f"repetitions must be an integer >= 1, found {repetitions!r}")
    repetitions = int(repetitions)
    base = dict(env_kwargs or {})
    probe = BatchedArmEnv(env_id, 1, **base).proto
    base.setdefault("load", probe.nominal_load)
    base["disturbance"] = "none"
    out, detail = {}, {}
    for cat in CATEGORIES:
        settings = suite(probe.robot)[cat]
        venv = category_batch(env_id, settings, repetitions, base)
        seeds = [seed + i % repetitions for i in range(venv.num_envs)]
        ok = episode_metrics(rollout_batched(venv, policy, seeds, progress=progress))["success"]
        venv.close()
        out[f"robustness_{cat}"] = float(np.mean(ok))
        detail[cat] = {label: float(np.mean(ok[j * repetitions:(j + 1) * repetitions]))
                       for j, (_, _, label) in enumerate(settings)}
    out["robustness_score"] = float(np.mean([out[f"robustness_{c}"] for c in CATEGORIES]))
    out["robustness_detail"] = detail
    return out


def suite_size(repetitions: int = 2) -> int:
    """Episodes one suite runs (for progress bars)."""
    from robustarms.envs import UARM2

    return sum(len(v) for v in suite(UARM2).values()) * int(repetitions)
