"""Adversarial search for the largest empirical L2 gain under bounded disturbances (``l2_gain_worst``).

Method (cross-entropy search, seeded): a candidate disturbance is piecewise constant on ``segments``
equal pieces of the episode, per joint, with every value in [−A, A] (A: the environment's
``random`` disturbance bound, 0.1 N·m on the UArm II, 0.002 N·m on the SCARA, unless given). Each
iteration draws ``population`` candidates from a Gaussian over the values (clipped to the bound),
runs them in one :class:`~robustarms.envs.batched.BatchedArmEnv` on the nominal load from x̃(0) = 0, and refits the Gaussian to the
``elite`` best; the result is the largest gain seen. Budget: ``population × iterations`` episodes
(default 8 × 3 = 24). Low-frequency, bang-bang-like signals tend to win: the error of a tracking
loop responds most to slow torques.
"""

from __future__ import annotations

import numpy as np

from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.disturbances import PiecewiseConstant

from .metrics import episode_metrics
from .rollout import rollout_batched


def worst_case_gain(env_id: str, policy, env_kwargs: dict | None = None, amplitude: float | None = None,
                    segments: int = 10, population: int = 8, iterations: int = 3, elite: int = 2, seed: int = 0,
                    progress=None) -> dict:
    """Largest L2 gain found; returns ``gain``, ``values`` (n, segments) of the worst disturbance,
    ``amplitude``, ``episodes`` and the best gain after each iteration (``history``)."""
    if min(segments, population, iterations, elite) < 1 or elite > population:
        raise ValueError(f"need segments, population, iterations >= 1 and 1 <= elite <= population; found "
                         f"{segments}, {population}, {iterations}, {elite}")
    venv = BatchedArmEnv(env_id, population, **(env_kwargs or {}))
    u = venv.proto
    A = float(u.robot.random_amplitude if amplitude is None else amplitude)
    if not (np.isfinite(A) and A > 0):
        raise ValueError(f"amplitude must be > 0 N·m, found {amplitude!r}")
    rng = np.random.default_rng(seed)
    horizon = u.episode_steps * u.dt
    mean, std = np.zeros((u.n, segments)), np.full((u.n, segments), A)
    best = {"gain": -np.inf, "values": None}
    history = []
    for it in range(iterations):
        cand = np.clip(mean + std * rng.standard_normal((population, u.n, segments)), -A, A)
        options = {"load": u.nominal_load, "disturbance": [PiecewiseConstant(v, horizon) for v in cand]}
        rec = rollout_batched(venv, policy, [seed + 1000 * it + i for i in range(population)], options, progress)
        gains = episode_metrics(rec)["l2_gain"]
        gains = np.where(np.isnan(gains), -np.inf, gains)
        order = np.argsort(gains)[::-1]
        if gains[order[0]] > best["gain"]:
            best = {"gain": float(gains[order[0]]), "values": cand[order[0]]}
        elites = cand[order[:elite]]
        mean = 0.3 * mean + 0.7 * elites.mean(axis=0)
        std = 0.3 * std + 0.7 * (elites.std(axis=0) + 0.05 * A)
        history.append(best["gain"])
    return {**best, "amplitude": A, "episodes": population * iterations, "history": history}
