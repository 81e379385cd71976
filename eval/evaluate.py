"""Evaluate one (environment, policy) pair: the metrics of a leaderboard row."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from tqdm.auto import tqdm

import robustarms.envs as E
from robustarms.envs.batched import BatchedArmEnv

from .load_policy import load_policy
from .metrics import aggregate, disturbance_gain, episode_metrics
from .provenance import utc_now, version
from .robustness import CATEGORY_COLUMNS, robustness_suite, suite_size
from .rollout import rollout_batched
from .worst_case import on_reference_start, worst_case_gain


def check_env_id(env_id: str) -> None:
    E.check_id(env_id)


def check_episodes(episodes) -> int:
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, found {episodes!r}")
    return int(episodes)


def l2_gain_nominal(venv, policy, seeds) -> float:
    """``l2_gain``: the same seeds (so the same disturbance draws) on the nominal load, started on the
    reference (x̃(0) = 0; the SCARA, whose step reference starts away from the arm, starts on its
    targets and holds them), scored by :func:`disturbance_gain` against the same start without w.
    Largest over the episodes."""
    options = {**on_reference_start(venv.proto), "load": venv.proto.nominal_load}
    rec = rollout_batched(venv, policy, seeds, options)
    calm = rollout_batched(venv, policy, seeds, {**options, "disturbance": "none"})
    return _largest(disturbance_gain(rec, calm))


def _largest(gains) -> float:
    gains = gains[~np.isnan(gains)]
    return float(np.max(gains)) if len(gains) else float("nan")


def take(rec: dict, rows: slice) -> dict:
    """The episodes ``rows`` of a :func:`rollout_batched` record (its per-episode arrays sliced)."""
    B = len(rec["steps"])
    return {k: v[rows] if isinstance(v, np.ndarray) and v.ndim and len(v) == B and k != "active" else v
            for k, v in rec.items()}


def tracking_and_l2(env_id: str, policy, seeds, env_kwargs: dict, progress=None) -> tuple[dict, float]:
    """The tracking episodes' record and :func:`l2_gain_nominal` from ONE batch: the tracking episodes,
    the same seeds on the nominal load started on the reference, and those without w, side by side
    (each instance is what it would be in a batch of its own: the same numbers as three batches, in
    one loop)."""
    E = len(seeds)
    venv = BatchedArmEnv(env_id, 3 * E, **env_kwargs)
    start = on_reference_start(venv.proto).get("q0")
    nominal = venv.proto.nominal_load
    options = {"load": [None] * E + [nominal] * (2 * E), "disturbance": [None] * (2 * E) + ["none"] * E}
    if start is not None:
        options["q0"] = [None] * E + [np.asarray(start, float)] * (2 * E)
    rec = rollout_batched(venv, policy, list(seeds) * 3, options, progress)
    venv.close()
    tracking, disturbed, calm = (take(rec, slice(k * E, (k + 1) * E)) for k in range(3))
    return tracking, _largest(disturbance_gain(disturbed, calm))


def evaluate(env_id: str, policy: str, episodes: int = 10, seed: int = 0, env_kwargs: dict | None = None,
             worst_case: bool = True, robustness: bool = True, population: int = 8, iterations: int = 3,
             repetitions: int = 2, progress: bool = True, force: bool = False) -> dict:
    """Every metric of docs/design.md §6 of ``policy`` (a name or a model path) on ``env_id``.

    ``episodes`` episodes with seeds ``seed, seed + 1, …`` under the environment's own randomization
    (``env_kwargs`` on top) give the tracking metrics; ``l2_gain`` comes from the same seeds on the
    nominal load started on the reference (:func:`l2_gain_nominal`);
    ``l2_gain_worst`` comes from :func:`worst_case_gain` (``population × iterations`` episodes) and the
    robustness columns from :func:`robustness_suite` (``repetitions`` per level). Skipped parts are NaN.
    Returns a dict with the leaderboard's columns plus ``gamma`` (the H∞ design's largest γ) and
    ``robustness_detail``.
    """
    check_env_id(env_id)
    episodes = check_episodes(episodes)
    env_kwargs = dict(env_kwargs or {})
    probe = gym.make(env_id, **env_kwargs)  # bad kwargs fail here, before any work
    pol = load_policy(policy, probe, force)
    total = 3 * episodes + (population * iterations if worst_case else 0) + (suite_size(repetitions) if robustness else 0)
    with tqdm(total=total, desc=f"{env_id.split('/')[-1]} {pol.name}", unit="ep", disable=not progress,
              leave=False) as bar:
        seeds = [seed + i for i in range(episodes)]
        tracking, gain = tracking_and_l2(env_id, pol, seeds, env_kwargs, progress=bar)
        row = aggregate(episode_metrics(tracking))
        row["l2_gain"] = gain
        # the environment's own random draws are bounded disturbances too: the worst case is at least their gain
        row["l2_gain_worst"] = (max(worst_case_gain(env_id, pol, env_kwargs, population=population, iterations=iterations,
                                                    seed=seed, progress=bar)["gain"], row["l2_gain"])
                                if worst_case else math.nan)
        rob = robustness_suite(env_id, pol, env_kwargs, repetitions, seed, progress=bar) if robustness else {}
    for c in ("robustness_score",) + CATEGORY_COLUMNS + ("robustness_error_deg",):
        row[c] = rob.get(c, math.nan)
    designs = getattr(pol.policy, "designs", None)
    return {"env_id": env_id, "policy": pol.name, "kind": pol.kind, "seed": int(seed), **row,
            "version": version(), "created_at": utc_now(),
            "gamma": max(d["gamma"] for d in designs) if designs else None,
            "robustness_detail": rob.get("robustness_detail")}
