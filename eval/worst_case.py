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
from robustarms.envs.task_spec import TaskSpec, as_task, task_of

from .batch import Part, run_parts
from .metrics import disturbance_gain
from .rollout import rollout_batched


def on_reference_start(task) -> dict:
    """Reset options that start an episode of ``task`` (a spec, or an env) on its reference (x̃(0) = 0),
    as the L2 gain requires.

    Empty for tracking tasks (their reference starts where the arm rests); for a regulation task with
    a step reference (the SCARA) the arm starts at rest on its targets and holds them.
    """
    task = task_of(task)
    q_ref, qd_ref, _ = task.initial_reference()
    if np.allclose(q_ref, task.q0) and not np.any(qd_ref):
        return {}
    return {"q0": task.final_targets}


class WorstCaseSearch:
    """The cross-entropy search, one iteration at a time: :meth:`part` draws an iteration's candidates
    (episodes ``seed + 1000·it + i``) and :meth:`tell` scores their record, so that a caller may run the
    first iteration inside a larger batch (:func:`~robustarms.eval.evaluate.evaluate`)."""

    def __init__(self, task: TaskSpec, amplitude: float | None = None, segments: int = 10, population: int = 8,
                 iterations: int = 3, elite: int = 2, seed: int = 0):
        if min(segments, population, iterations, elite) < 1 or elite > population:
            raise ValueError(f"need segments, population, iterations >= 1 and 1 <= elite <= population; found "
                             f"{segments}, {population}, {iterations}, {elite}")
        A = float(task.robot.random_amplitude if amplitude is None else amplitude)
        if not (np.isfinite(A) and A > 0):
            raise ValueError(f"amplitude must be > 0 N·m, found {amplitude!r}")
        self.A, self.population, self.iterations, self.elite, self.seed = A, population, iterations, elite, seed
        self.start = {**on_reference_start(task), "load": task.nominal_load}
        self.horizon = task.episode_steps * task.dt
        self.rng = np.random.default_rng(seed)
        self.mean, self.std = np.zeros((task.n, segments)), np.full((task.n, segments), A)
        self.best, self.history, self.it, self.cand = {"gain": -np.inf, "values": None}, [], 0, None

    @property
    def done(self) -> bool:
        return self.it >= self.iterations

    def calm_options(self) -> dict:
        return {**self.start, "disturbance": "none"}

    def part(self) -> Part:
        """The next iteration's candidates as a batch part (drawn once per iteration)."""
        P = self.population
        self.cand = np.clip(self.mean + self.std * self.rng.standard_normal((P,) + self.mean.shape), -self.A, self.A)
        q0 = self.start.get("q0")
        options = {"load": [self.start["load"]] * P, "disturbance": [PiecewiseConstant(v, self.horizon) for v in self.cand]}
        if q0 is not None:
            options["q0"] = [np.asarray(q0, float)] * P
        return Part([self.seed + 1000 * self.it + i for i in range(P)], options)

    def tell(self, rec: dict, calm: dict) -> None:
        """Score the candidates of :meth:`part` from their record against the undisturbed episode."""
        gains = disturbance_gain(rec, calm)
        gains = np.where(np.isnan(gains), -np.inf, gains)
        order = np.argsort(gains)[::-1]
        if gains[order[0]] > self.best["gain"]:
            self.best = {"gain": float(gains[order[0]]), "values": self.cand[order[0]]}
        top = order[: self.elite]
        self.mean = 0.3 * self.mean + 0.7 * self.cand[top].mean(axis=0)
        self.std = 0.3 * self.std + 0.7 * (self.cand[top].std(axis=0) + 0.05 * self.A)
        self.history.append(self.best["gain"])
        self.it += 1

    def finish(self, task: TaskSpec, policy, calm: dict, progress=None) -> dict:
        """Run the remaining iterations (one batch of ``population`` each); the search's result."""
        while not self.done:
            p = self.part()
            self.tell(run_parts(task, policy, {"candidates": p}, progress)["candidates"], calm)
        return {**self.best, "amplitude": self.A, "episodes": self.population * self.iterations, "history": self.history}


def worst_case_gain(env, policy, env_kwargs: dict | None = None, amplitude: float | None = None,
                    segments: int = 10, population: int = 8, iterations: int = 3, elite: int = 2, seed: int = 0,
                    progress=None, calm: dict | None = None) -> dict:
    """Largest L2 gain found; returns ``gain`` and ``values`` (n, segments) of the worst disturbance,
    ``amplitude``, ``episodes`` and the best gain after each iteration (``history``). ``calm``: the
    undisturbed episode (seed ``seed``, this start, nominal load) where the caller has it already,
    else it is run here."""
    task = as_task(env, env_kwargs)
    search = WorstCaseSearch(task, amplitude, segments, population, iterations, elite, seed)
    if calm is None:
        calm = rollout_batched(BatchedArmEnv(task, 1), policy, [seed], search.calm_options())
    return search.finish(task, policy, calm, progress)
