"""Adversarial search for the largest empirical L2 gain under bounded disturbances (``l2_gain_worst``).

Method (cross-entropy search, seeded): a candidate disturbance is piecewise constant on
``segments`` equal pieces of the episode, per joint, with every value in [−A, A] (A: the robot's
``random`` disturbance bound, 0.1 N·m on the UArm II, 0.002 N·m on the SCARA, unless given). Each
iteration draws ``population`` candidates from a Gaussian over the values, clipped to the bound,
runs them in one :class:`~robustarms.envs.batched.BatchedArmEnv` on the nominal load from
x̃(0) = 0, scores it by :func:`~robustarms.eval.metrics.disturbance_gain` (the error w causes,
against one undisturbed episode), and refits the Gaussian to the ``elite`` best; the result is the
largest gain seen.
The nominal load, because the ratio is meant as the loop's response to w: off-nominal, the tracking
error of the model mismatch does not vanish with w and would make the smallest disturbance the
"worst" (the load has its own robustness category).
Budget: ``population × iterations`` episodes (default 8 × 3 = 24). Slow, bang-bang-like signals
tend to win: a tracking loop's error responds most to slow torques.
"""

from __future__ import annotations

import numpy as np

from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.disturbances import PiecewiseConstant

from .metrics import disturbance_gain
from .rollout import rollout_batched


def on_reference_start(unwrapped) -> dict:
    """Reset options that start an episode on its reference (x̃(0) = 0), as the L2 gain requires.

    Empty for tracking tasks (their reference starts where the arm rests); for a regulation task with
    a step reference (the SCARA) the arm starts at rest on its targets and holds them.
    """
    q_ref, qd_ref, _ = unwrapped.reference()
    if np.allclose(q_ref, unwrapped.q0) and not np.any(qd_ref):
        return {}
    return {"q0": unwrapped.final_targets}


def worst_case_gain(env_id: str, policy, env_kwargs: dict | None = None, amplitude: float | None = None,
                    segments: int = 10, population: int = 8, iterations: int = 3, elite: int = 2, seed: int = 0,
                    progress=None) -> dict:
    """Largest L2 gain found; returns ``gain`` and ``values`` (n, segments) of the worst disturbance,
    ``amplitude``, ``episodes`` and the best gain after each iteration (``history``)."""
    if min(segments, population, iterations, elite) < 1 or elite > population:
        raise ValueError(f"need segments, population, iterations >= 1 and 1 <= elite <= population; found "
                         f"{segments}, {population}, {iterations}, {elite}")
    venv = BatchedArmEnv(env_id, population, **(env_kwargs or {}))
    u = venv.proto
    A = float(u.robot.random_amplitude if amplitude is None else amplitude)
    if not (np.isfinite(A) and A > 0):
        raise ValueError(f"amplitude must be > 0 N·m, found {amplitude!r}")
    start = {**on_reference_start(u), "load": u.nominal_load}
    rng = np.random.default_rng(seed)
    horizon = u.episode_steps * u.dt
    mean, std = np.zeros((u.n, segments)), np.full((u.n, segments), A)
    best = {"gain": -np.inf, "values": None}
    calm = rollout_batched(BatchedArmEnv(env_id, 1, **(env_kwargs or {})), policy, [seed], {**start, "disturbance": "none"})
    history = []
    for it in range(iterations):
        cand = np.clip(mean + std * rng.standard_normal((population, u.n, segments)), -A, A)
        options = {**start, "disturbance": [PiecewiseConstant(v, horizon) for v in cand]}
        rec = rollout_batched(venv, policy, [seed + 1000 * it + i for i in range(population)], options, progress)
        gains = disturbance_gain(rec, calm)
        gains = np.where(np.isnan(gains), -np.inf, gains)
        order = np.argsort(gains)[::-1]
        if gains[order[0]] > best["gain"]:
            best = {"gain": float(gains[order[0]]), "values": cand[order[0]]}
        top = order[:elite]
        mean = 0.3 * mean + 0.7 * cand[top].mean(axis=0)
        std = 0.3 * std + 0.7 * (cand[top].std(axis=0) + 0.05 * A)
        history.append(best["gain"])
    return {**best, "amplitude": A, "episodes": population * iterations, "history": history}
