"""Evaluate one (environment, policy) pair: the metrics of a leaderboard row."""

from __future__ import annotations

import math

import numpy as np
from tqdm.auto import tqdm

import robustarms.envs as E
from robustarms.envs.task_spec import TaskSpec, as_task

from .batch import Part, run_parts
from .intervals import INTERVAL_METRICS, episode_intervals
from .load_policy import load_policy
from .metrics import aggregate, disturbance_gain, episode_metrics
from .provenance import utc_now, version
from .results import AGENT_KINDS, metric_columns
from .robustness import Suite, suite_size
from .rollout import rollout_batched
from .worst_case import WorstCaseSearch, on_reference_start


def check_env_id(env_id: str) -> None:
    E.check_id(env_id)


def check_episodes(episodes) -> int:
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, found {episodes!r}")
    return int(episodes)


def seeds_used(seed: int, episodes: int, population: int = 8, iterations: int = 3, repetitions: int = 2,
               worst_case: bool = True, robustness: bool = True) -> tuple[int, int]:
    """The first and last episode seed :func:`evaluate` resets with: the tracking episodes ``seed + i``,
    the worst-case search's ``seed + 1000·it + i``, the robustness suite's ``seed + r``."""
    spans = [episodes, repetitions if robustness else 1, 1000 * (iterations - 1) + population if worst_case else 1]
    return seed, seed + max(spans) - 1


def l2_gain_nominal(venv, policy, seeds) -> float:
    """``l2_gain``: the same seeds (so the same disturbance draws) on the nominal load, started on the
    reference (x̃(0) = 0; the SCARA, whose step reference starts away from the arm, starts on its
    targets and holds them), scored by :func:`disturbance_gain` against the same start without w.
    Largest over the episodes."""
    task = venv.unwrapped.task_spec
    options = {**on_reference_start(task), "load": task.nominal_load}
    rec = rollout_batched(venv, policy, seeds, options)
    calm = rollout_batched(venv, policy, seeds, {**options, "disturbance": "none"})
    return _largest(disturbance_gain(rec, calm))


def _largest(gains) -> float:
    gains = gains[~np.isnan(gains)]
    return float(np.max(gains)) if len(gains) else float("nan")


def tracking_and_l2(env, policy, seeds, env_kwargs: dict | None = None, progress=None) -> tuple[dict, float]:
    """:func:`tracking_and_gains` with the largest gain (:func:`l2_gain_nominal`)."""
    tracking, gains = tracking_and_gains(env, policy, seeds, env_kwargs, progress)
    return tracking, _largest(gains)


def tracking_and_gains(env, policy, seeds, env_kwargs: dict | None = None, progress=None) -> tuple[dict, np.ndarray]:
    """The tracking episodes' record and each seed's disturbance gain (:func:`tracking_batch`)."""
    tracking, gains, _ = tracking_batch(env, policy, seeds, env_kwargs, progress)
    return tracking, gains


def tracking_parts(task: TaskSpec, seeds) -> dict[str, Part]:
    """The tracking episodes, the same seeds on the nominal load started on the reference (the L2
    gain's disturbed episodes), and one episode of that start without w (``calm``). One undisturbed
    episode stands for every seed's: on the nominal load without w an episode does not depend on its
    seed (tests/test_batched.py checks it on every id), and it is the very episode the worst-case
    search compares against (its seed is the first)."""
    E = len(seeds)
    start = on_reference_start(task).get("q0")
    q0 = None if start is None else np.asarray(start, float)
    nominal = task.nominal_load
    return {"tracking": Part(list(seeds)),
            "disturbed": Part(list(seeds), {"load": [nominal] * E, "q0": [q0] * E}),
            "calm": Part([seeds[0]], {"load": [nominal], "q0": [q0], "disturbance": ["none"]})}


def tracking_batch(env, policy, seeds, env_kwargs: dict | None = None, progress=None) -> tuple[dict, np.ndarray, dict]:
    """The tracking episodes' record, each seed's disturbance gain (:func:`l2_gain_nominal`'s episodes)
    and the undisturbed episode, from ONE batch of :func:`tracking_parts`."""
    task = as_task(env, env_kwargs)
    recs = run_parts(task, policy, tracking_parts(task, seeds), progress)
    return recs["tracking"], disturbance_gain(recs["disturbed"], recs["calm"]), recs["calm"]


def evaluate(env_id: str, policy: str, episodes: int = 10, seed: int = 0, env_kwargs: dict | None = None,
             worst_case: bool = True, robustness: bool = True, population: int = 8, iterations: int = 3,
             repetitions: int = 2, progress: bool = True, force: bool = False) -> dict:
    """Every metric of docs/design.md §6 of ``policy`` (a name or a model path) on ``env_id``.

    ``episodes`` episodes with seeds ``seed, seed + 1, …`` under the environment's own randomization
    (``env_kwargs`` on top) give the tracking metrics; ``l2_gain`` comes from the same seeds on the
    nominal load started on the reference (:func:`l2_gain_nominal`);
    ``l2_gain_worst`` comes from :func:`worst_case_gain` (``population × iterations`` episodes) and the
    robustness columns from :func:`robustness_suite` (``repetitions`` per level). Skipped parts are NaN.
    Every headline number gets its 95 % interval, ``<metric>_lo`` and ``<metric>_hi``
    (:func:`~robustarms.eval.intervals.episode_intervals` over the tracking episodes; the robustness
    suite's over its episodes, stratified by category; ``l2_gain_worst``'s NaN: a search's best find is
    not an average of random episodes).
    Returns a dict with the leaderboard's columns plus ``gamma`` (the H∞ design's largest γ),
    ``robustness_detail``, ``per_episode`` (the tracking episodes' metrics, ``l2_gain`` the disturbance
    gain of the same seed) and ``robustness_episodes`` (the suite's successes and final errors).
    """
    check_env_id(env_id)
    episodes = check_episodes(episodes)
    env_kwargs = dict(env_kwargs or {})
    task = TaskSpec.make(env_id, **env_kwargs)  # bad kwargs fail here, before any work
    pol = load_policy(policy, task, force)
    total = 2 * episodes + 1 + (population * iterations if worst_case else 0) + (suite_size(repetitions) if robustness else 0)
    with tqdm(total=total, desc=f"{env_id.split('/')[-1]} {pol.name}", unit="ep", disable=not progress,
              leave=False) as bar:
        seeds = [seed + i for i in range(episodes)]
        # one batch: the tracking and L2 episodes, the worst-case search's first candidates, the suite
        parts = tracking_parts(task, seeds)
        search = WorstCaseSearch(task, population=population, iterations=iterations, seed=seed) if worst_case else None
        suite = Suite(task, repetitions, seed) if robustness else None
        if search:
            parts["worst"] = search.part()
        if suite:
            parts["suite"] = suite.part()
        recs = run_parts(task, pol, parts, progress=bar)
        gains = disturbance_gain(recs["disturbed"], recs["calm"])
        per_episode = {**episode_metrics(recs["tracking"]), "l2_gain": gains}  # episode i's gain: seed i, nominal load
        row = aggregate(per_episode)
        spans = episode_intervals(per_episode, seed)
        # the environment's own random draws are bounded disturbances too: the worst case is at least their gain
        if search:
            search.tell(recs["worst"], recs["calm"])
            row["l2_gain_worst"] = max(search.finish(task, pol, recs["calm"], bar)["gain"], row["l2_gain"])
        else:
            row["l2_gain_worst"] = math.nan
        rob = suite.scores(recs["suite"]) if suite else {}
    for c in metric_columns("suite"):
        row[c] = rob.get(c, math.nan)
    spans.update(rob.get("intervals", {}))  # l2_gain_worst: one search's best find, no interval of its own
    for c in INTERVAL_METRICS:
        row[f"{c}_lo"], row[f"{c}_hi"] = spans.get(c, (math.nan, math.nan))
    learned = pol.kind in AGENT_KINDS  # one model is one training seed: a preview until its recipe's seeds are in
    row["n_seeds"], row["preview"] = int(learned), int(learned)
    designs = getattr(pol.policy, "designs", None)
    return {"env_id": env_id, "policy": pol.name, "kind": pol.kind, "seed": int(seed), **row,
            "version": version(), "created_at": utc_now(),
            "gamma": max(d["gamma"] for d in designs) if designs else None,
            "robustness_detail": rob.get("robustness_detail"), "per_episode": per_episode,
            "robustness_episodes": rob.get("episodes")}
