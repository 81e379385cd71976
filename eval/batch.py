"""Several groups of episodes of one policy in ONE batched rollout.

An evaluation runs groups of episodes that differ in their reset options (load, disturbance, start),
their plant (``instance_kwargs``) and their perturbation (``specs``): the tracking episodes, the
disturbed and undisturbed episodes of the L2 gain, the worst-case search's first candidates and the
robustness suite. Each instance of a :class:`~robustarms.envs.batched.BatchedArmEnv` is what it would
be in a batch of its own (tests/test_batched.py), so :func:`run_parts` runs them all side by side:
one rollout instead of one per group, the same numbers. Why: a step's fixed cost (the policy call,
the task's bookkeeping, the rollout call) is about 200 µs whatever the batch size, against about
5 µs per instance, so on the SCARA's 16 000-step episodes every rollout saved is 3 s of a pair's
~25 s (measured on this machine).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.task_spec import TaskSpec

from .perturbations import BatchedPerturbations
from .rollout import rollout_batched


@dataclass
class Part:
    """One group of instances: their episode seeds, reset options (each a list with one entry per
    instance; a missing key or a None entry: the instance's own), plant overrides and perturbations."""

    seeds: list
    options: dict = field(default_factory=dict)
    instance_kwargs: list | None = None
    specs: list | None = None

    def __post_init__(self):
        n = len(self.seeds)
        for key, values in [*self.options.items(), ("instance_kwargs", self.instance_kwargs), ("specs", self.specs)]:
            if values is not None and len(values) != n:
                raise ValueError(f"Part: {key} has {len(values)} entries for {n} seeds")


def take(rec: dict, rows: slice) -> dict:
    """The episodes ``rows`` of a :func:`rollout_batched` record (its per-episode arrays sliced)."""
    B = len(rec["steps"])
    return {k: v[rows] if isinstance(v, np.ndarray) and v.ndim and len(v) == B and k != "active" else v
            for k, v in rec.items()}


def run_parts(task: TaskSpec, policy, parts: dict[str, Part], progress=None) -> dict[str, dict]:
    """Every part of ``parts`` on ``task`` in one rollout; returns each part's record under its name."""
    names = list(parts)
    sizes = [len(parts[n].seeds) for n in names]
    fill = lambda values, n, empty: values if values is not None else [empty] * n  # noqa: E731
    kwargs = [kw for name, n in zip(names, sizes, strict=True) for kw in fill(parts[name].instance_kwargs, n, {})]
    specs = [s for name, n in zip(names, sizes, strict=True) for s in fill(parts[name].specs, n, {})]
    venv = BatchedArmEnv(task, sum(sizes), instance_kwargs=kwargs if any(kwargs) else None)
    venv = BatchedPerturbations(venv, specs) if any(specs) else venv
    keys = sorted({k for p in parts.values() for k in p.options})
    options = {k: [x for name, n in zip(names, sizes, strict=True) for x in fill(parts[name].options.get(k), n, None)]
               for k in keys}
    rec = rollout_batched(venv, policy, [s for name in names for s in parts[name].seeds], options, progress)
    venv.close()
    out, at = {}, 0
    for name, n in zip(names, sizes, strict=True):
        out[name] = take(rec, slice(at, at + n))
        at += n
    return out
