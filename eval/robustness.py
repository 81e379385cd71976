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
:class:`~robustarms.envs.batched.BatchedArmEnv` (settings × repetitions instances, an unseeded
category's setting once (its repetitions are the same episode), each with its own
plant and perturbation level, :mod:`.perturbations`), all categories together, so the policy sees
one batch per step.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from robustarms.envs.task_spec import TaskSpec, as_task

from .batch import Part, run_parts
from .intervals import suite_intervals
from .metrics import episode_metrics
from .perturbations import WRAPPERS


@dataclass(frozen=True)
class Category:
    """A robustness category: ``settings(robot)`` lists its levels as ``(env kwargs, perturbation
    spec, label)``; ``wrapper`` is the perturbation key it drives (None: environment keywords only);
    ``seeded``: its episodes depend on their seed (a noise or pulse draw). An unseeded category's
    repetitions are the same episode, so the suite runs it once and counts it ``repetitions`` times."""

    name: str
    wrapper: str | None
    settings: Callable
    seeded: bool
    # the robust kind's training draws (train/robust.py): keyword → (low, high, "plant" | "perturbation"),
    # spanning this category's levels; ``per_robot``: in multiples of the robot's random-disturbance bound
    ranges: dict = field(default_factory=dict)
    per_robot: bool = False

    @property
    def column(self) -> str:
        return f"robustness_{self.name}"


MODEL_SCALES = (0.75, 1.25)  # mass, inertia and friction, times the nominal values


def _model(robot):
    out = [({f"{k}_scale": s}, {}, f"{k}_scale={s}") for k in ("mass", "inertia", "friction") for s in MODEL_SCALES]
    return out + [({"load": e}, {}, f"load={e}") for e in (0.0, 0.5, 1.0)]


def _leveled(name: str, key: str, levels: tuple, label: str, seeded: bool, per_robot: bool = False) -> Category:
    """A category of one perturbation at ``levels`` (its training range: from none to the largest level)."""
    def settings(robot):
        scale = robot.random_amplitude if per_robot else 1.0
        return [({}, {key: v * scale}, label.format(v * scale)) for v in levels]
    return Category(name, key, settings, seeded, {key: (0.0, float(max(levels)), "perturbation")}, per_robot)


# Levels in physical units; torque noise as a fraction of the torque limit; pulse amplitudes in
# multiples of the robot's ``random`` disturbance bound.
CATEGORIES = (
    Category("model", None, _model, seeded=False,
             ranges={f"{k}_scale": (*MODEL_SCALES, "plant") for k in ("mass", "inertia", "friction")}),
    _leveled("velocity_noise", "velocity_std", (0.01, 0.03, 0.1), "std={} rad/s", seeded=True),
    _leveled("torque_noise", "torque_std", (0.01, 0.03, 0.1), "std={} of limit", seeded=True),
    _leveled("actuator_lag", "lag_tau", (0.005, 0.01, 0.02), "tau={} s", seeded=False),
    _leveled("delay", "delay", (0.005, 0.01, 0.02), "delay={} s", seeded=False),
    _leveled("torque_pulses", "pulses", (1, 2, 4), "pulses {:g} N·m", seeded=True, per_robot=True),
)
CATEGORY_COLUMNS = tuple(c.column for c in CATEGORIES)
assert all(c.wrapper is None or c.wrapper in WRAPPERS for c in CATEGORIES)


def robustness_suite(env, policy, env_kwargs: dict | None = None, repetitions: int = 2, seed: int = 0,
                     progress=None, once_unseeded: bool = True) -> dict:
    """Scores per category (``robustness_<category>``), ``robustness_score``, ``robustness_error_deg``,
    the per-setting successes (``robustness_detail``), the 95 % intervals of the two summary numbers
    (``intervals``, :func:`~robustarms.eval.intervals.suite_intervals`) and the episodes (``episodes``).

    Every setting runs ``repetitions`` episodes (seeds ``seed``, ``seed + 1``, …) on the nominal load
    with ``disturbance="none"`` unless the category sets them — all settings of all categories side by
    side in one batch (each instance has its own plant and perturbation level, so an episode is what it
    would be in a batch of its own; one loop instead of one per category). :class:`Suite` is the same
    suite as a part of a larger batch.
    """
    task = as_task(env, env_kwargs)
    suite = Suite(task, repetitions, seed, once_unseeded)
    return suite.scores(run_parts(task, policy, {"suite": suite.part()}, progress)["suite"])


class Suite:
    """The robustness suite of ``task`` as a batch part (:meth:`part`) and its scores from that part's
    record (:meth:`scores`). With ``once_unseeded`` an unseeded category's setting runs one episode (seed
    ``seed``) that stands for its ``repetitions`` (the same numbers: tests/test_robustness.py), 15 of the
    48 episodes fewer."""

    def __init__(self, task: TaskSpec, repetitions: int = 2, seed: int = 0, once_unseeded: bool = True):
        if isinstance(repetitions, bool) or int(repetitions) != repetitions or int(repetitions) < 1:
            raise ValueError(f"repetitions must be an integer >= 1, found {repetitions!r}")
        self.repetitions, self.seed = int(repetitions), seed
        base = {"load": task.chosen.get("load", task.nominal_load), "disturbance": "none"}
        self.per_cat = [cat.settings(task.robot) for cat in CATEGORIES]
        self.runs, self.where = [], []  # (instance kwargs, spec, seed) per run; per full-suite episode, its run
        for cat, settings in zip(CATEGORIES, self.per_cat, strict=True):
            for kw, spec, _ in settings:
                first = len(self.runs)
                reps = self.repetitions if cat.seeded or not once_unseeded else 1
                self.runs += [({**base, **kw}, spec, seed + r) for r in range(reps)]
                self.where += [first + (r if reps > 1 else 0) for r in range(self.repetitions)]

    def part(self) -> Part:
        return Part([s for _, _, s in self.runs], instance_kwargs=[kw for kw, _, _ in self.runs],
                    specs=[spec for _, spec, _ in self.runs])

    def scores(self, rec: dict) -> dict:
        m = {k: v[np.asarray(self.where)] for k, v in episode_metrics(rec).items()}  # every (setting, repetition)
        reps = self.repetitions
        finals = np.where(m["diverged"], np.inf, m["final_error_deg"])
        out, detail, at, sizes = {}, {}, 0, []
        for cat, settings in zip(CATEGORIES, self.per_cat, strict=True):
            sizes.append(len(settings) * reps)
            ok = m["success"][at:at + len(settings) * reps]
            at += len(settings) * reps
            out[cat.column] = float(np.mean(ok))
            detail[cat.name] = {label: float(np.mean(ok[j * reps:(j + 1) * reps])) for j, (_, _, label) in enumerate(settings)}
        out["robustness_score"] = float(np.mean([out[c] for c in CATEGORY_COLUMNS]))
        out["robustness_error_deg"] = float(np.median(finals))
        out["robustness_detail"] = detail
        out["intervals"] = suite_intervals(m["success"], finals, sizes, self.seed)
        out["episodes"] = {"success": m["success"], "final_error_deg": finals, "sizes": sizes}
        return out


def suite_size(repetitions: int = 2) -> int:
    """Episodes one suite runs (for progress bars): an unseeded category's settings once each."""
    from robustarms.envs import UARM2

    return sum(len(c.settings(UARM2)) * (int(repetitions) if c.seeded else 1) for c in CATEGORIES)
