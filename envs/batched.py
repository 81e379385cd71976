"""A batched vector environment: N instances of one robustarms task stepped in one call.

The task logic is the single environment's own (:class:`~robustarms.envs.task.Task`, with N
instances instead of one), and the physics of all instances advances in one ``mujoco.rollout`` call
over a persistent thread pool: one MjModel per instance (each holds its own load and brake
positions), a few MjData shared by the threads. Motor torques, exogenous torques and brake states
enter as rollout controls (``ctrl``, ``qfrc_applied``, ``eq_active``), held over the ``frame_skip``
physics steps of a control period, exactly as :class:`~robustarms.envs.arm_env.ArmEnv` holds them.
Brake engagement (the inelastic impulse) and resets touch only the instances concerned.

Each instance draws from its own generator seeded as Gymnasium seeds a single environment, in the
same order (:func:`~robustarms.envs.task.draw_episode`), so ``BatchedArmEnv(id, N).reset(seed=s)``
gives the trajectories of N ``gym.make(id)`` reset with seeds ``s, s + 1, …`` — the tests check
this for every id, through autoreset and brake switching. Autoreset follows Gymnasium's default
``NEXT_STEP`` mode.
"""

from __future__ import annotations

import os
from typing import Sequence

import mujoco
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from mujoco import rollout

from .arm_env import RESET_OPTIONS
from .task_spec import TaskSpec

_CONTROL = int(mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_QFRC_APPLIED | mujoco.mjtState.mjSTATE_EQ_ACTIVE)
INSTANCE_KWARGS = ("load", "mass_scale", "inertia_scale", "friction_scale", "disturbance")
# MuJoCo resets an instance whose state it finds unstable, which sets its time to 0. Each rollout
# starts every instance at this time (which nothing in the models depends on), so a reset shows as
# an end time below it: the batched form of ArmPhysics.step's warning counter.
_CLOCK = 1.0


# Rollout threads of a batched env built without ``threads``; None: the CPU count. A process that shares
# the cores with others (a leaderboard worker) sets it to its share: two workers each with two threads on
# the 2-core machine ran a pair 15-20 % slower than with one (eval/parallel.py).
DEFAULT_THREADS: int | None = None


MAX_ENVS = 65536  # instances: each holds its episode's disturbance table and a MuJoCo model (~100 kB together)


def _is_seed(s) -> bool:
    return isinstance(s, (int, np.integer)) and not isinstance(s, (bool, np.bool_)) and s >= 0


class BatchedArmEnv(VectorEnv):
    """``num_envs`` instances of ``env_id`` (any robustarms id, with its keyword arguments).

    Parameters
    ----------
    env_id : str
        A registered robustarms id.
    num_envs : int
        Number of instances.
    threads : int, optional
        Threads of the physics rollout (default: :data:`DEFAULT_THREADS`, else the CPU count).
    instance_kwargs : sequence of dict, optional
        One dict per instance overriding the plant and its randomization for that instance only
        (keys among ``INSTANCE_KWARGS``: load range, mass/inertia/friction scales, disturbance); the
        task (plan, timing, reward) stays the same for all. The robustness suite's model category
        runs its settings side by side this way.
    **kwargs
        Keyword arguments of the environment, the same for every instance.

    Notes
    -----
    ``reset(seed, options)``: ``seed`` an int >= 0 (instance i gets ``seed + i``) or a list of N; ``options``
    may hold ``load`` (a number, or a list or tuple of exactly N numbers, one per instance: with N = 2 a
    pair is read so, never as a range; a range is the ``load=`` keyword's), ``q0`` (one start, or one
    per instance: an (N, n) array or a list with None for the env's own), ``disturbance`` (one spec, or
    a list of one per instance) and ``reset_mask`` (N bools: reset only those instances; indices are
    refused). ``infos`` hold arrays of
    ``time, phase, load, disturbance, torque, tracking_error, controlled, locked, diverged`` and the
    reward terms, as the single env's ``info`` with a leading instance axis.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, env_id: str | TaskSpec, num_envs: int, threads: int | None = None,
                 instance_kwargs: Sequence[dict] | None = None, **kwargs):
        if not (isinstance(num_envs, (int, np.integer)) and not isinstance(num_envs, bool) and 1 <= num_envs <= MAX_ENVS):
            raise ValueError(f"num_envs must be an integer in [1, {MAX_ENVS}], found {num_envs!r}")
        task = env_id.derive(**kwargs) if isinstance(env_id, TaskSpec) and kwargs else \
            env_id if isinstance(env_id, TaskSpec) else TaskSpec.make(env_id, **kwargs)
        self.task_spec = task
        self.spec_id, self.kwargs = task.env_id, dict(kwargs)
        self._specs = self._instance_specs(int(num_envs), instance_kwargs)
        self.num_envs, self.n, self.dt = int(num_envs), task.n, task.dt
        self.single_action_space, self.single_observation_space = task.action_space, task.observation_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.layout, self.obs_slices, self.plan = task.layout, task.layout.slices, task.plan
        self.active, self.torque_limits = task.active, task.torque_limits
        self.task = task.make_task(self.num_envs)
        N = self.num_envs
        self.physics = [task.make_physics(u.plant_at(u.load_range[0])) for u in self._specs]
        self._models = [p.model for p in self.physics]
        self._threads = int(threads or DEFAULT_THREADS or os.cpu_count() or 1)
        self._datas = [mujoco.MjData(self._models[0]) for _ in range(self._threads)]
        self._out = None
        self._disturbances = [u.make_disturbance() for u in self._specs]
        self._rngs = [None] * N
        self.q, self.qd = np.zeros((N, self.n)), np.zeros((N, self.n))
        self._autoreset = np.zeros(N, bool)

    def _instance_specs(self, N: int, instance_kwargs) -> list[TaskSpec]:
        """The spec each instance draws its plant from: the batch's own, or one per distinct override
        (made once each: a sweep of 9 settings × 2 repetitions builds 9)."""
        if instance_kwargs is None:
            return [self.task_spec] * N
        instance_kwargs = list(instance_kwargs)
        if len(instance_kwargs) != N:
            raise ValueError(f"instance_kwargs: expected {N} dicts (one per instance), found {len(instance_kwargs)}")
        made = {}
        for ik in instance_kwargs:
            bad = set(ik) - set(INSTANCE_KWARGS)
            if bad:
                raise ValueError(f"instance_kwargs may set only {', '.join(INSTANCE_KWARGS)}; found {sorted(bad)}")
            key = repr(sorted(ik.items()))
            if key not in made:
                made[key] = self.task_spec.derive(**ik) if ik else self.task_spec
        return [made[repr(sorted(ik.items()))] for ik in instance_kwargs]

    # --- the task's state, as the single env exposes it --------------------------------------------
    @property
    def time(self) -> np.ndarray:
        return self.task.time

    @property
    def step_count(self) -> np.ndarray:
        return self.task.step_count

    @property
    def phase(self) -> np.ndarray:
        return self.task.phase

    @property
    def load(self) -> np.ndarray:
        return self.task.load

    @property
    def locked(self) -> np.ndarray:
        return self.task_spec.plan_table.locked[self.task.phase]

    def reference(self):
        """(q_ref, q̇_ref, q̈_ref) of every instance, (N, n) each."""
        return self.task.current_reference()

    def disturbance(self, i: int):
        """Instance ``i``'s own disturbance (what its resets draw from unless options name another)."""
        return self._disturbances[i]

    def set_disturbance(self, i: int, disturbance) -> None:
        """Replace instance ``i``'s own disturbance from its next reset on (any spec ``make_disturbance``
        accepts), e.g. the robustness suite's torque pulses."""
        self._disturbances[i] = self._specs[i].make_disturbance(disturbance)

    def instance_np_random(self, i: int) -> np.random.Generator:
        """Instance ``i``'s generator (made unseeded if it has none yet, as Gymnasium's ``np_random``);
        its episodes draw from it, and so do the robustness wrappers' unseeded streams."""
        if self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(None)
        return self._rngs[i]

    def set_instance_np_random(self, i: int, generator: np.random.Generator) -> None:
        """Give instance ``i`` this generator (as assigning Gymnasium's ``env.np_random``)."""
        if not isinstance(generator, np.random.Generator):
            raise ValueError(f"generator must be a numpy Generator, found {generator!r}")
        self._rngs[i] = generator

    # --- reset -----------------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"reset options must be a dict of {', '.join(RESET_OPTIONS)}, reset_mask, found {options!r}")
        options = dict(options or {})
        mask = self._reset_mask(options.pop("reset_mask", None))
        unknown = set(options) - set(RESET_OPTIONS)
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: {', '.join(RESET_OPTIONS)}, reset_mask")
        idx = np.flatnonzero(mask)
        seeds = [None] * self.num_envs if seed is None else (
            [seed + i for i in range(self.num_envs)] if _is_seed(seed) else list(seed) if np.ndim(seed) == 1 else None)
        if seeds is None or len(seeds) != self.num_envs or not all(s is None or _is_seed(s) for s in seeds):
            raise ValueError(f"seed: expected an integer >= 0 or a list of {self.num_envs} of them (or None), found {seed!r}")
        per = lambda key: (options[key] if isinstance(options.get(key), (list, tuple)) and  # noqa: E731
                           len(options[key]) == self.num_envs and key != "q0" else [options.get(key)] * self.num_envs)
        loads, dists, starts = per("load"), per("disturbance"), self._starts(options.get("q0"))
        for i in idx:
            self._reset_one(i, seeds[i], {"load": loads[i], "q0": starts[i]}, dists[i])
        self._autoreset[idx] = False
        obs = self.task.observation(self.q, self.qd)
        zeros = np.zeros((self.num_envs, self.n))
        return obs, self.task.infos(zeros, zeros, np.zeros(self.num_envs, bool), None, self.task.errors(obs)[0])

    def _reset_mask(self, mask) -> np.ndarray:
        """The ``reset_mask`` option as (N,) bools (None: every instance), as Gymnasium's vector envs take it;
        indices or another length are refused (``np.asarray(..., bool)`` would read [0, 2] as [False, True])."""
        if mask is None:
            return np.ones(self.num_envs, bool)
        arr = np.asarray(mask)
        if arr.dtype != bool or arr.shape != (self.num_envs,):
            raise ValueError(f"reset_mask: expected {self.num_envs} bools (one per instance), found {mask!r}")
        return arr

    def _starts(self, q0) -> list:
        """One start per instance from the ``q0`` option: shared (None, a scalar or one (n,) vector), or
        per instance (an (N, n) array, or a list of N entries each None — the env's own — or a vector)."""
        N = self.num_envs
        if isinstance(q0, (list, tuple)) and len(q0) == N and any(x is None or np.ndim(x) == 1 for x in q0):
            return list(q0)
        if q0 is None or np.ndim(q0) == 0:
            return [q0] * N
        if np.ndim(q0) == 2:
            arr = np.asarray(q0, float)
            if arr.shape != (N, self.n):
                raise ValueError(f"q0: expected ({self.n},) or ({N}, {self.n}) but found {arr.shape}")
            return list(arr)
        return [q0] * N

    def _reset_one(self, i: int, seed, options: dict, disturbance) -> None:
        u = self._specs[i]
        if seed is not None or self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(seed)
        dist = self._disturbances[i] if disturbance is None else u.make_disturbance(disturbance)
        load, q0, w = u.draw_episode(self._rngs[i], options, dist, self.task.times)
        ph = self.physics[i]
        ph.set_params(u.plant_at(load))
        ph.reset(q0)
        self.q[i], self.qd[i] = q0, 0.0
        self.task.start(i, q0, load, w)
        self._enter_phase(i, 0)

    def _enter_phase(self, i: int, k: int) -> None:
        was = self.locked[i] if self.task.phase[i] >= 0 else np.zeros(self.n, bool)
        lock = self.task_spec.plan_table.locked[k]
        if np.any(lock != was):  # the impulse first: the reference starts after it
            ph = self.physics[i]
            ph.data.qpos[:], ph.data.qvel[:], ph.data.time = self.q[i], self.qd[i], self.task.time[i]
            ph.set_brakes(lock)  # impulse on newly locked joints, eq_data, eq_active
            self.qd[i] = ph.data.qvel
        self.task.enter_phase(i, k, self.q[i], self.qd[i])

    # --- step ------------------------------------------------------------------------------------
    def step(self, actions):
        if np.iscomplexobj(actions):
            raise ValueError(f"actions must be real, found {actions!r}")
        try:
            a = np.asarray(actions, float)
        except (TypeError, ValueError):
            raise ValueError(f"actions must be an array of real numbers, found {actions!r}") from None
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions: expected shape {self.action_space.shape} but found {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite")
        done_before = self._autoreset.copy()
        for i in np.flatnonzero(done_before):  # NEXT_STEP autoreset: these instances restart and ignore their action
            self._reset_one(i, None, {}, None)
        a = np.array(a)  # a copy: clipped in place
        task, run = self.task, ~done_before
        torque, w = task.controls(a)
        stable = self._physics_step(torque, w, run)
        for i in task.advance(run):  # phase changes are rare: loop over the few instances that switch
            while task.phase_due()[i]:
                self._enter_phase(i, task.phase[i] + 1)
        obs, reward, terms, diverged, truncated, e = task.outcome(self.q, self.qd, a, stable, run)
        reward = np.where(done_before, 0.0, reward)
        self._autoreset = diverged | truncated
        return obs, reward, diverged, truncated, task.infos(torque, w, diverged, terms, e)

    def _physics_step(self, torque, w, run) -> np.ndarray:
        """Advance the instances ``run`` one control period; returns (N,) False where MuJoCo found the
        state unstable (and reset it)."""
        nstep = self.task_spec.frame_skip
        clock = np.full((self.num_envs, 1), _CLOCK)
        state = np.concatenate([clock, self.q, self.qd], axis=1)
        control = np.concatenate([torque, w, self.locked.astype(float)], axis=1)[:, None, :]
        if self._out is None:  # the rollout's output, allocated once: its checks took 10 % of a step (skipped)
            self._out = np.empty((self.num_envs, nstep, state.shape[1]))
        rollout.rollout(self._models, self._datas, state, np.ascontiguousarray(np.repeat(control, nstep, axis=1)),
                        control_spec=_CONTROL, nstep=nstep, persistent_pool=True, skip_checks=True, state=self._out)
        last = self._out[:, -1]
        self.q[run], self.qd[run] = last[run, 1:1 + self.n], last[run, 1 + self.n:1 + 2 * self.n]
        return last[:, 0] >= _CLOCK

    def close_extras(self, **kwargs):
        self.physics, self._models, self._datas = [], [], []
