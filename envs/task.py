"""The task of a phase-planned arm, written once for N instances: what ArmEnv and BatchedArmEnv share.

A single environment is the N = 1 case. Everything here is arrays with a leading instance axis:

* :class:`PlanTable`: a validated plan as arrays indexed by phase (controlled and locked masks,
  targets, start and end times, profile);
* :func:`draw_episode`: one instance's draws at a reset, in a fixed order (load, start noise,
  disturbance) from the generator it is given;
* :class:`Task`: the episode state of N instances (step count, phase, hold values, phase start
  positions, disturbance tables) and what a step computes from the measured state: the reference,
  the observation, the reward terms, divergence and the info arrays.

The MuJoCo side (stepping, brakes) stays with the environments: :mod:`.physics` for one instance,
``mujoco.rollout`` in :mod:`.batched`.
"""

from __future__ import annotations

import numpy as np
from gymnasium.error import ResetNeeded

from . import reward
from . import task_kernel as kernel
from .observation import ObsLayout
from .plans import Phase, departure_profile, quintic_profile

REFERENCES = ("measured", "rest")  # where a phase's quintic starts: the measured state, or at rest
_PHASE_EPS = 1e-9  # s: a phase ends when the step time reaches its end within this (exact multiples of dt)


def joint_vector(name: str, value, n: int) -> np.ndarray:
    """``value`` as ``n`` finite floats (a scalar is broadcast); errors name ``name``."""
    try:
        arr = np.asarray(value, dtype=float) if not isinstance(value, bool) else None
    except (TypeError, ValueError):
        arr = None
    if arr is not None and arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr is None or arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected a finite scalar or {n} values but found {value!r}")
    return arr


def load_range(load) -> tuple[float, float]:
    """``(low, high)`` of a load given as a number or a pair, with ``0 <= low <= high <= 1``: ε is the
    payload as a fraction of the robot's rated one (``LoadModel``: m_L = ε·mass_max), and above 1 it
    would extrapolate the payload model past what the papers' robots carry."""
    if isinstance(load, np.ndarray) and load.ndim == 0:
        load = load[()]
    lo, hi = (load, load) if np.ndim(load) == 0 else tuple(load) if len(load) == 2 else (None, None)
    if lo is None or not all(isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, (bool, np.bool_))
                             for v in (lo, hi)):
        raise ValueError(f"load must be a number or a (low, high) pair, found {load!r}")
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0 or hi < lo or hi > 1:
        raise ValueError(f"load must satisfy 0 <= low <= high <= 1 (ε, a fraction of the rated payload), found {load!r}")
    return float(lo), float(hi)


class PlanTable:
    """A validated plan as arrays indexed by phase ``k``.

    ``controlled``, ``locked`` (P, n) bool; ``target`` (P, n) rad (zero off the controlled joints);
    ``duration``, ``start``, ``end`` (P,) s; ``step`` (P,) True where the profile is a step.
    """

    def __init__(self, plan: tuple[Phase, ...], setpoint: np.ndarray, n: int):
        P = len(plan)
        self.plan, self.n = plan, n
        self.controlled, self.locked = np.zeros((P, n), bool), np.zeros((P, n), bool)
        self.target = np.zeros((P, n))
        for k, ph in enumerate(plan):
            c = list(ph.controlled)
            self.controlled[k, c] = True
            self.locked[k, list(ph.locked)] = True
            self.target[k, c] = self.phase_target(ph, setpoint)
        self.step = np.array([ph.profile == "step" for ph in plan])
        self.duration = np.array([ph.duration for ph in plan], float)
        self.end = np.cumsum(self.duration)
        self.start = np.r_[0.0, self.end[:-1]]

    @staticmethod
    def phase_target(ph: Phase, setpoint: np.ndarray) -> np.ndarray:
        """Targets of a phase's controlled joints: its own, else the set-point's."""
        return setpoint[list(ph.controlled)] if ph.target is None else np.asarray(ph.target, float)

    def __len__(self) -> int:
        return len(self.plan)

    def final_targets(self, q0: np.ndarray) -> np.ndarray:
        """Where each joint should be at the end of the plan: its last phase target, else ``q0``."""
        out = np.array(q0, float)
        for k in range(len(self)):
            out[self.controlled[k]] = self.target[k, self.controlled[k]]
        return out


def draw_episode(rng: np.random.Generator, loads: tuple[float, float], q0: np.ndarray, noise_scale: float,
                 disturbance, load: float | None, horizon: float, times: np.ndarray):
    """One instance's draws at a reset, always in this order: the load (unless given), the start-position
    noise, the disturbance's realisation. Returns ``(load, q0, w)`` with ``w`` the disturbance's values
    at ``times`` (the whole episode's zero-order-held table)."""
    if load is None:
        lo, hi = loads
        load = float(rng.uniform(lo, hi)) if hi > lo else lo
    if noise_scale > 0:
        q0 = q0 + rng.uniform(-noise_scale, noise_scale, len(q0))
    disturbance.reset(rng, horizon)
    return load, q0, np.asarray(disturbance(times), float)


class Task:
    """Episode state and per-step task logic of ``num`` instances of one plan.

    Parameters
    ----------
    table : PlanTable
        The plan.
    num : int
        Number of instances.
    dt : float
        Control period (s).
    episode_steps : int
        Steps until truncation.
    active : ndarray of bool, shape (n,)
        Joints with a motor.
    torque_limits : ndarray, shape (n,)
        N·m at action ±1.
    weights : dict
        The weight of every reward term (:data:`~.reward.REWARD_TERMS`, by name).
    max_speed : float
        The joint speed (rad/s) above which an episode has diverged.
    reference : {"measured", "rest"}
        Each phase's quintic starts from the controlled joints' measured position and velocity at
        phase entry (C¹-continuous), or from their position at rest (the paper's literal reading).

    Notes
    -----
    What a step reads of the current phase (its masks, the reference's start, span and timing) is
    gathered per instance when the instance enters the phase, so that a step is a few array
    operations whatever the number of instances (a single env is ``num = 1``).
    """

    def __init__(self, table: PlanTable, num: int, dt: float, episode_steps: int, active, torque_limits, weights: dict,
                 max_speed: float, reference: str = "measured"):
        self.table, self.num, self.n, self.dt = table, int(num), table.n, float(dt)
        self.layout = ObsLayout(self.n)
        self._ref_span = self.layout.span("q_ref", "qdd_ref")  # read every step: once here
        self.episode_steps = int(episode_steps)
        self.active, self.torque_limits = np.asarray(active, bool), np.asarray(torque_limits, float)
        self._active_idx = np.flatnonzero(self.active)
        self._active_limits = self.torque_limits[self._active_idx]
        self.weights, self.max_speed = dict(weights), float(max_speed)
        self._reward_table, self._term_keys = reward.kernel_table(self.weights), reward.info_keys()
        self._ed = np.empty(self.n)  # the compiled step's scratch
        if reference not in REFERENCES:
            raise ValueError(f"reference must be one of {', '.join(REFERENCES)}, found {reference!r}")
        self.measured = reference == "measured"
        N, n = self.num, self.n
        self._rows = np.arange(N)
        self.step_count, self.phase = np.zeros(N, int), np.zeros(N, int)
        self.time = np.zeros(N)
        self.hold, self.phase_q0 = np.zeros((N, n)), np.zeros((N, n))
        self.load = np.zeros(N)
        self.w = np.zeros((N, self.episode_steps + 1, n))
        self.times = np.arange(self.episode_steps + 1) * self.dt  # when each row of a disturbance table applies
        # the current phase of each instance, gathered at phase entry (see Notes)
        self._ctrl, self._masks = np.zeros((N, n), bool), np.zeros((N, 2 * n))
        # reference = base + span · s(τ) + velocity · T g(τ) (velocity only with measured starts), packed
        # as (N, 3, n) and the phase's (start, duration, step) as (N, 3) for the compiled step
        self._ref, self._timing = np.zeros((N, 3, n)), np.zeros((N, 3))
        self._timing[:, kernel.DURATION] = 1.0
        self._ends = np.full(N, np.inf)  # when the phase hands over to the next (inf in the last phase)
        self._has_step = bool(table.step.any())
        self._params = np.zeros(3)
        self._params[[kernel.MAX_SPEED, kernel.MEASURED, kernel.EPISODE_STEPS]] = [
            self.max_speed, float(self.measured), self.episode_steps]
        self._ref_now = None  # the reference part of the last observation (see current_reference)
        self.compiled = kernel.AVAILABLE  # False: the numpy path (the reference the kernels are tested against)

    # views of the packed reference (properties, so that a deep copy keeps them views of its own arrays)
    _base = property(lambda self: self._ref[:, 0])
    _span = property(lambda self: self._ref[:, 1])
    _velocity = property(lambda self: self._ref[:, 2])
    _start = property(lambda self: self._timing[:, kernel.START:kernel.START + 1])
    _duration = property(lambda self: self._timing[:, kernel.DURATION:kernel.DURATION + 1])
    _step = property(lambda self: self._timing[:, kernel.STEP:kernel.STEP + 1] > 0.5)

    # --- episodes and phases ---------------------------------------------------------------------
    def start(self, i: int, q0: np.ndarray, load: float, w: np.ndarray) -> None:
        """Instance ``i`` begins an episode at rest at ``q0`` (phase 0 is entered by :meth:`enter_phase`)."""
        self.step_count[i], self.time[i], self.load[i] = 0, 0.0, load
        self.hold[i] = q0  # the reference of each joint outside its controlled phases
        self.w[i] = w
        self.phase[i] = -1
        self._ref_now = None

    def enter_phase(self, i: int, k: int, q: np.ndarray, qd: np.ndarray) -> None:
        """Instance ``i`` enters phase ``k`` at position ``q`` and velocity ``qd`` (after the brakes'
        impulse): joints leaving control keep their final reference as hold value; the new phase's
        reference starts at ``q`` (and ``qd`` with measured starts)."""
        t = self.table
        prev = self.phase[i]
        self._ref_now = None
        if prev >= 0:
            c = t.controlled[prev]
            self.hold[i, c] = t.target[prev, c]
        self.phase[i] = k
        self.phase_q0[i] = q
        ctrl = t.controlled[k]
        self._ctrl[i] = ctrl
        self._masks[i] = np.concatenate([ctrl, t.locked[k]])
        self._base[i] = np.where(ctrl, q, self.hold[i])
        self._span[i] = np.where(ctrl, t.target[k] - q, 0.0)
        self._velocity[i] = np.where(ctrl, qd, 0.0) if self.measured and not t.step[k] else 0.0
        self._timing[i] = t.start[k], t.duration[k], float(t.step[k])
        self._ends[i] = t.end[k] - _PHASE_EPS if k + 1 < len(t) else np.inf

    def advance(self, run: np.ndarray) -> np.ndarray:
        """Count a step for the instances ``run``; returns the instances whose phase ends now."""
        self._ref_now = None
        if self.compiled:
            return kernel.advance(run, self.step_count, self.time, self.dt, self._ends)
        self.step_count += run
        np.multiply(self.step_count, self.dt, out=self.time)  # exact multiples, free of floating accumulation
        return np.flatnonzero(run & self.phase_due())

    def phase_due(self) -> np.ndarray:
        """(N,) True where the current phase has ended and another follows."""
        return self.time >= self._ends

    # --- what a step computes --------------------------------------------------------------------
    def controls(self, a: np.ndarray):
        """``(torque, w)`` of float actions (N, n_active), which are clipped to [-1, 1] in place: the
        joint torques (N, n) and each instance's disturbance over the coming control period (N, n).
        None, with nothing changed, if an action is not finite. An instance whose episode has run past
        its horizon (stepped on without a reset) raises :class:`gymnasium.error.ResetNeeded`."""
        if not self.compiled:
            self._check_within_episode(np.any(self.step_count >= self.w.shape[1]))
            if not np.all(np.isfinite(a)):
                return None
            np.clip(a, -1.0, 1.0, out=a)
            return self.torques(a), self.disturbance_now()
        torque, w = np.empty((self.num, self.n)), np.empty((self.num, self.n))
        status = kernel.controls(a, self._active_idx, self._active_limits, self.w, self.step_count, torque, w)
        self._check_within_episode(status == kernel.PAST_END)
        return (torque, w) if status == kernel.OK else None

    def _check_within_episode(self, past_end: bool) -> None:
        if past_end:
            raise ResetNeeded(f"an instance's step count {int(self.step_count.max())} is past the episode's "
                              f"{self.episode_steps} steps: call reset() before stepping an episode that has ended")

    def torques(self, a: np.ndarray) -> np.ndarray:
        """Joint torques (N, n) of normalized actions (N, n_active) already clipped to [-1, 1]."""
        torque = np.zeros((len(a), self.n))
        torque[:, self._active_idx] = a * self._active_limits
        return torque

    def disturbance_now(self) -> np.ndarray:
        """(N, n): each instance's disturbance over the coming control period (zero-order hold)."""
        return self.w[self._rows, self.step_count]

    def progress(self) -> np.ndarray:
        """(N, 1): the fraction of the current phase elapsed, in [0, 1]."""
        return np.minimum(np.maximum((self.time[:, None] - self._start) / self._duration, 0.0), 1.0)

    def reference(self, tau: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_ref, q̇_ref, q̈_ref), each (N, n): the quintic from the phase start to the target on the
        controlled joints (a step where the profile says so), the hold values elsewhere."""
        tau = self.progress() if tau is None else tau
        # one instance (the single env): the same formulas on Python floats, no per-op array overhead
        x, T = (float(tau[0, 0]), float(self._duration[0, 0])) if self.num == 1 else (tau, self._duration)
        s, ds, dds = quintic_profile(x, T)
        if self._has_step:
            s, ds, dds = np.where(self._step, 1.0, s), np.where(self._step, 0.0, ds), np.where(self._step, 0.0, dds)
        q_ref, qd_ref, qdd_ref = self._base + self._span * s, self._span * ds, self._span * dds
        if self.measured:
            g, dg, ddg = departure_profile(x, T)
            v = self._velocity
            q_ref, qd_ref, qdd_ref = q_ref + v * g, qd_ref + v * dg, qdd_ref + v * ddg
        return q_ref, qd_ref, qdd_ref

    def current_reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`reference` now: read from the last observation where one was made since the state last
        changed (the same numbers an observation carries, without computing them again: a leaderboard
        rollout asked for it every step), else computed."""
        if self._ref_now is None:
            return self.reference()
        n, r = self.n, self._ref_now
        return r[:, :n], r[:, n:2 * n], r[:, 2 * n:]

    def _keep_reference(self, obs: np.ndarray) -> None:
        self._ref_now = obs[:, self._ref_span].copy()  # a copy: the caller may change its observation

    def observation(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """(N, 7n + 2): q, q̇, the reference, the controlled and locked masks, phase index, progress."""
        tau = self.progress()
        obs = np.concatenate([q, qd, *self.reference(tau), self._masks, self.phase[:, None], tau], axis=1)
        self._keep_reference(obs)
        return obs

    def errors(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q − q_ref, q̇ − q̇_ref) on the controlled joints, zero elsewhere, from observations (N, obs)."""
        s, ctrl = self.layout.slices, self._ctrl
        return (np.where(ctrl, obs[:, s["q"]] - obs[:, s["q_ref"]], 0.0),
                np.where(ctrl, obs[:, s["qd"]] - obs[:, s["qd_ref"]], 0.0))

    def diverged(self, q: np.ndarray, qd: np.ndarray, stable: np.ndarray) -> np.ndarray:
        """(N,) an unstable MuJoCo state, a non-finite state or a joint speed above ``max_speed``."""
        finite = np.logical_and.reduce(np.isfinite(q), axis=1) & np.logical_and.reduce(np.isfinite(qd), axis=1)
        return ~(np.asarray(stable, bool) & finite & (np.maximum.reduce(np.abs(qd), axis=1) <= self.max_speed))

    def outcome(self, q: np.ndarray, qd: np.ndarray, a: np.ndarray, stable: np.ndarray, run: np.ndarray):
        """After a physics step of the instances ``run``: ``(obs, reward, reward terms, diverged, truncated,
        e)``, the reward being the sum of the terms.

        A diverged instance's observation has its non-finite entries replaced (0, ±1e6), as the reward
        terms are computed from it; ``diverged`` and ``truncated`` are False outside ``run``. Compiled
        (:func:`~robustarms.envs.task_kernel.outcome`) unless ``compiled`` is False.
        """
        if not self.compiled:
            return self.outcome_numpy(q, qd, a, stable, run)
        N, K = len(q), len(self._term_keys)
        obs, terms, e = np.empty((N, self.layout.size)), np.empty((K + 1, N)), np.empty((N, self.n))
        flags = np.empty((2, N), bool)
        kernel.outcome(q, qd, a, np.asarray(stable, bool), run, self.time, self.step_count, self.phase, self._masks,
                       self._ref, self._timing, self._params, self._reward_table, obs, terms, flags, e, self._ed)
        self._keep_reference(obs)
        return obs, terms[K], dict(zip(self._term_keys, terms[:K], strict=True)), flags[0], flags[1], e

    def outcome_numpy(self, q: np.ndarray, qd: np.ndarray, a: np.ndarray, stable: np.ndarray, run: np.ndarray):
        """:meth:`outcome` in numpy."""
        diverged = run & self.diverged(q, qd, stable)
        obs = self.observation(q, qd)
        if diverged.any():
            obs = np.nan_to_num(obs, nan=0.0, posinf=1e6, neginf=-1e6)
        e, ed = self.errors(obs)
        terms = reward.terms_numpy(self.weights, e, ed, a, diverged)
        truncated = run & ~diverged & (self.step_count >= self.episode_steps)
        return obs, sum(terms.values()), terms, diverged, truncated, e

    def infos(self, torque, w, diverged, terms: dict | None, e: np.ndarray) -> dict:
        """The info arrays (each with a leading instance axis) of Gymnasium's ``step``/``reset``."""
        n = self.n
        # torque, w, diverged and e are the step's own arrays: only the task's state is copied
        info = {"time": self.time.copy(), "phase": self.phase.copy(), "load": self.load.copy(),
                "disturbance": w, "torque": torque, "tracking_error": e,
                "controlled": self._ctrl.copy(), "locked": self._masks[:, n:] > 0.5, "diverged": np.asarray(diverged, bool)}
        if terms:
            info.update(terms)
        return info

    def info(self, torque, w, diverged, terms: dict | None, e: np.ndarray) -> dict:
        """Instance 0's entries of :meth:`infos`, scalars as Python numbers: the single env's ``info``
        (built directly: through ``infos`` it took 4 µs of a 30 µs step)."""
        k = int(self.phase[0])  # new arrays every call, as Gymnasium asks (its checker warns of shared ones)
        info = {"time": float(self.time[0]), "phase": k, "load": float(self.load[0]),
                "disturbance": w[0], "torque": torque[0], "tracking_error": e[0],
                "controlled": self.table.controlled[k].copy(), "locked": self.table.locked[k].copy(),
                "diverged": bool(diverged[0])}
        if terms:
            for key, v in terms.items():
                info[key] = float(v[0])
        return info
