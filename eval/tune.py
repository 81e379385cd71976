"""``robustarms tune``: a classical law's gain searched on a declared budget of validation episodes.

The same rules as the agents (docs/seeds.md): a gain is a choice, so the search sees only validation
seeds (the first of :data:`robustarms.seeds.VALIDATION`, disjoint from the test seeds of the
leaderboard), its
objective is the agents' training objective (the environment's own return, summed reward per episode,
averaged over the episodes), and its cost is counted in episodes, as an agent's is in training episodes.
The scored row (``pid-tuned``, …) is then evaluated on the leaderboard's seeds, which no choice has seen.

Method: a seeded cross-entropy search over log ω (each law has one bandwidth, :data:`SEARCH`):
``population`` candidates per iteration, each scored on the same ``episodes`` validation seeds (common
random numbers: candidates differ only in their gain), the two best setting the next mean and spread.
The law's default ω is the first candidate, so the result is never worse than it on those seeds.
Budget = population × episodes × iterations episodes.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from datetime import datetime, timezone

import numpy as np
from tqdm.auto import tqdm

from robustarms.baselines import policy_entry
from robustarms.baselines.tuning import TUNED, TUNED_PATH, read_tuned, tuned_name
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.task_spec import TaskSpec
from robustarms.seeds import VALIDATION

from .results import atomic_write
from .rollout import rollout_batched

ELITE = 2


@dataclass(frozen=True)
class Search:
    """What is searched: the law's keyword ``key`` in [low, high] (log scale)."""

    key: str
    low: float
    high: float


SEARCH = {"pid": Search("omega", 2.0, 80.0), "hinf-i": Search("omega", 2.0, 60.0),
          "adaptive": Search("omega", 2.0, 60.0)}


def check_budget(law: str, budget: int, population: int, episodes: int) -> int:
    """The iterations that ``budget`` episodes buy, or a ValueError naming what is wrong."""
    if law not in SEARCH:
        raise ValueError(f"tune: no search for the policy {law!r}; tunable: {', '.join(SEARCH)}")
    for name, v in (("budget", budget), ("population", population), ("episodes", episodes)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValueError(f"tune: {name} must be an integer >= 1, found {v!r}")
    if population < ELITE + 1:
        raise ValueError(f"tune: population must be at least {ELITE + 1} (the {ELITE} best set the next mean), "
                         f"found {population}")
    if budget < population * episodes:
        raise ValueError(f"tune: a budget of {budget} episodes buys no iteration of {population} candidates × "
                         f"{episodes} episodes ({population * episodes}); raise --budget or lower --population/--episodes")
    return budget // (population * episodes)


def episode_return(task: TaskSpec, law: str, value: float, seeds: list[int]) -> float:
    """Mean over ``seeds`` of the summed reward of ``law`` at ``SEARCH[law].key = value`` (one batched rollout)."""
    venv = BatchedArmEnv(task, len(seeds))
    policy = policy_entry(law).factory.from_env(task, **{SEARCH[law].key: value})
    rec = rollout_batched(venv, policy, seeds)
    return float(np.mean((rec["reward"] * rec["valid"]).sum(axis=1)))


def tune(env_id: str, law: str, budget: int = 160, population: int = 8, episodes: int = 5, seed: int = 0,
         env_kwargs: dict | None = None, progress: bool = True) -> dict:
    """The best value of ``SEARCH[law]`` found within ``budget`` validation episodes, and the search's record."""
    from .evaluate import check_env_id

    check_env_id(env_id)
    iterations = check_budget(law, budget, population, episodes)
    env_kwargs = dict(env_kwargs or {})
    space = SEARCH[law]
    task = TaskSpec.make(env_id, **env_kwargs)
    probe = policy_entry(law).factory.from_env(task)
    default = float(getattr(probe, space.key))
    seeds = VALIDATION.seeds(episodes)
    rng = np.random.default_rng(seed)
    lo, hi = math.log(space.low), math.log(space.high)
    mean, std = math.log(min(max(default, space.low), space.high)), 0.5
    history, best = [], {"value": default, "return": -math.inf}
    with tqdm(total=iterations * population * episodes, desc=f"tune {law} {env_id.split('/')[-1]}", unit="ep",
              disable=not progress, leave=False) as bar:
        for it in range(iterations):
            logs = np.clip(mean + std * rng.standard_normal(population), lo, hi)
            values = np.exp(logs)
            if it == 0:
                values[0], logs[0] = default, math.log(default)
            scores = []
            for v in values:
                scores.append(episode_return(task, law, float(v), seeds))
                bar.update(episodes)
            scores = np.where(np.isfinite(scores), scores, -np.inf)
            order = np.argsort(scores)[::-1]
            if scores[order[0]] > best["return"]:
                best = {"value": float(values[order[0]]), "return": float(scores[order[0]])}
            history.append({"values": values.round(4).tolist(), "returns": np.round(scores, 4).tolist()})
            top = logs[order[:ELITE]]
            mean, std = float(top.mean()), float(top.std() + 0.05)
    return {"env_id": env_id, "policy": law, "key": space.key, "value": best["value"], "validation_return": best["return"],
            "default": default, "budget_episodes": iterations * population * episodes, "population": population,
            "episodes": episodes, "iterations": iterations, "validation_seeds": [seeds[0], seeds[-1]], "search_seed": seed,
            "objective": "mean summed reward per episode (the environment's own return)", "history": history,
            "created_at": datetime.now(timezone.utc).isoformat(timespec="seconds")}


def store(result: dict, path: str = TUNED_PATH) -> None:
    """Write one search's result into the tuning data at ``path`` (replacing that (policy, env_id)'s entry,
    keeping the others); the package's own file is reloaded for this process."""
    data = read_tuned(path) if os.path.exists(path) else {}
    data.setdefault(tuned_name(result["policy"]), {})[result["env_id"]] = {
        k: v for k, v in result.items() if k not in ("env_id", "history")}
    data = {k: dict(sorted(v.items())) for k, v in sorted(data.items())}
    atomic_write(path, json.dumps(data, indent=1) + "\n")
    if os.path.realpath(path) == os.path.realpath(TUNED_PATH):
        TUNED.clear()
        TUNED.update(data)
