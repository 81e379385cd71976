"""A batched vector environment: N instances of one robustarms task stepped in one call.

The task logic (phases, references, brakes, rewards, observations) runs on arrays with a leading
instance axis, and the physics of all instances advances in one ``mujoco.rollout`` call over a
persistent thread pool: one MjModel per instance (each holds its own load and brake positions), a few
MjData shared by the threads. Motor torques, exogenous torques and brake states enter as rollout
controls (``ctrl``, ``qfrc_applied``, ``eq_active``), held over the ``frame_skip`` physics steps of a
control period, exactly as :class:`~robustarms.envs.arm_env.ArmEnv` holds them. Brake engagement (the
inelastic impulse) and resets touch only the instances concerned.

Each instance draws from its own generator seeded as Gymnasium seeds a single environment, in the
same order (load, start noise, disturbance), so ``BatchedArmEnv(id, N).reset(seed=s)`` gives the
trajectories of N ``gym.make(id)`` reset with seeds ``s, s + 1, …`` — the tests check this, through
autoreset and brake switching. Autoreset follows Gymnasium's default ``NEXT_STEP`` mode.
"""

from __future__ import annotations

import copy
import os
from typing import Sequence

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from mujoco import rollout

from .arm_env import _joint_vector, _load_range
from .disturbances import make_disturbance
from .physics import ArmPhysics

_CONTROL = int(mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_QFRC_APPLIED | mujoco.mjtState.mjSTATE_EQ_ACTIVE)
_STATE = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)
INSTANCE_KWARGS = ("load", "mass_scale", "inertia_scale", "friction_scale", "disturbance")


class BatchedArmEnv(VectorEnv):
    """``num_envs`` instances of ``env_id`` (any robustarms id, with its keyword arguments).

    Parameters
    ----------
    env_id : str
        A registered robustarms id.
    num_envs : int
        Number of instances.
    threads : int, optional
        Threads of the physics rollout (default: the CPU count).
    instance_kwargs : sequence of dict, optional
        One dict per instance overriding the plant and its randomization for that instance only
        (keys among ``INSTANCE_KWARGS``: load range, mass/inertia/friction scales, disturbance); the
        task (plan, timing, reward) stays the same for all. The robustness suite's model category
        runs its settings side by side this way.
    **kwargs
        Keyword arguments of the environment, the same for every instance.

    Notes
    -----
    ``reset(seed, options)``: ``seed`` an int (instance i gets ``seed + i``) or a list; ``options``
    may hold ``load`` (a number or one per instance), ``q0``, ``disturbance`` (one spec, or a list of
    one per instance) and ``reset_mask`` (reset only those instances). ``infos`` hold arrays of
    ``time, phase, load, disturbance, torque, tracking_error, diverged`` and the reward terms.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, env_id: str, num_envs: int, threads: int | None = None,
                 instance_kwargs: Sequence[dict] | None = None, **kwargs):
        if not (isinstance(num_envs, (int, np.integer)) and num_envs >= 1):
            raise ValueError(f"num_envs must be an integer >= 1, found {num_envs!r}")
        self.spec_id, self.kwargs = env_id, dict(kwargs)
        proto = gym.make(env_id, **kwargs).unwrapped
        self.proto = proto
        self._protos = self._instance_protos(env_id, int(num_envs), instance_kwargs, kwargs)
        self.num_envs, self.n, self.dt = int(num_envs), proto.n, proto.dt
        self.single_observation_space, self.single_action_space = proto.observation_space, proto.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.layout, self.obs_slices, self.plan = proto.layout, proto.obs_slices, proto.plan
        self.active, self.torque_limits = np.asarray(proto.active), np.asarray(proto.torque_limits)
        self._plan_arrays()
        N = self.num_envs
        self.physics = [ArmPhysics(proto.robot.asset, u.plant_params) for u in self._protos]
        self._models = [p.model for p in self.physics]
        self._threads = int(threads or os.cpu_count() or 1)
        self._datas = [mujoco.MjData(self._models[0]) for _ in range(self._threads)]
        self._disturbances = [copy.deepcopy(u.disturbance) for u in self._protos]
        self._rngs = [None] * N
        self._steps = proto.episode_steps
        self.q, self.qd = np.zeros((N, self.n)), np.zeros((N, self.n))
        self.time = np.zeros(N)
        self.step_count, self.phase = np.zeros(N, int), np.zeros(N, int)
        self.phase_q0, self.hold = np.zeros((N, self.n)), np.zeros((N, self.n))
        self.locked = np.zeros((N, self.n), bool)
        self.load = np.zeros(N)
        self._w = np.zeros((N, self._steps + 1, self.n))
        self._autoreset = np.zeros(N, bool)

    def _instance_protos(self, env_id: str, N: int, instance_kwargs, kwargs) -> list:
        """The unwrapped env each instance draws its plant from: ``proto`` itself, or one per distinct
        override (made once each: a sweep of 9 settings × 2 repetitions builds 9)."""
        if instance_kwargs is None:
            return [self.proto] * N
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
                made[key] = gym.make(env_id, **{**kwargs, **ik}).unwrapped if ik else self.proto
        return [made[repr(sorted(ik.items()))] for ik in instance_kwargs]

    def disturbance(self, i: int):
        """Instance ``i``'s own disturbance (what its resets draw from unless options name another)."""
        return self._disturbances[i]

    def set_disturbance(self, i: int, disturbance) -> None:
        """Replace instance ``i``'s own disturbance from its next reset on (any spec ``make_disturbance``
        accepts), e.g. the robustness suite's torque pulses."""
        u = self._protos[i]
        self._disturbances[i] = make_disturbance(disturbance, self.n, None, u.robot.paper_amplitude,
                                                 u.robot.random_amplitude)

    # --- the plan as arrays indexed by phase ---------------------------------------------------
    def _plan_arrays(self) -> None:
        P, n = len(self.plan), self.n
        self._ctrl = np.zeros((P, n), bool)
        self._lock = np.zeros((P, n), bool)
        self._target = np.zeros((P, n))
        self._step_profile = np.array([ph.profile == "step" for ph in self.plan])
        self._dur = np.array([ph.duration for ph in self.plan])
        self._ends = np.cumsum(self._dur)
        self._starts = np.r_[0.0, self._ends[:-1]]
        for k, ph in enumerate(self.plan):
            c = list(ph.controlled)
            self._ctrl[k, c] = True
            self._lock[k, list(ph.locked)] = True
            self._target[k, c] = self.proto._phase_target(ph)

    # --- reset -----------------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        options = dict(options or {})
        mask = np.asarray(options.pop("reset_mask", np.ones(self.num_envs, bool)), bool)
        unknown = set(options) - {"load", "q0", "disturbance"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: load, q0, disturbance, reset_mask")
        idx = np.flatnonzero(mask)
        seeds = [None] * self.num_envs if seed is None else (
            [seed + i for i in range(self.num_envs)] if np.ndim(seed) == 0 else list(seed))
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed: expected an int or {self.num_envs} seeds, found {len(seeds)}")
        per = lambda key: (options[key] if isinstance(options.get(key), (list, tuple)) and  # noqa: E731
                           len(options[key]) == self.num_envs and key != "q0" else [options.get(key)] * self.num_envs)
        loads, dists = per("load"), per("disturbance")
        for i in idx:
            self._reset_one(i, seeds[i], loads[i] if "load" in options else None, options.get("q0"),
                            dists[i] if "disturbance" in options else None)
        self._autoreset[idx] = False
        return self._obs(), self._infos(np.zeros((self.num_envs, self.n)), np.zeros((self.num_envs, self.n)),
                                        np.zeros(self.num_envs, bool), None)

    def _reset_one(self, i: int, seed, load, q0, disturbance) -> None:
        u = self._protos[i]
        if seed is not None or self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(seed)
        rng = self._rngs[i]
        if load is not None:
            load = _load_range(load)[0]
        else:
            lo, hi = u.load_range
            load = float(rng.uniform(lo, hi)) if hi > lo else lo
        q0 = _joint_vector("q0", u.q0 if q0 is None else q0, self.n)
        if u.reset_noise_scale > 0:
            q0 = q0 + rng.uniform(-u.reset_noise_scale, u.reset_noise_scale, self.n)
        dist = self._disturbances[i] if disturbance is None else make_disturbance(
            disturbance, self.n, None, u.robot.paper_amplitude, u.robot.random_amplitude)
        dist.reset(rng, u.duration)
        self._w[i] = dist(np.arange(self._steps + 1) * self.dt)  # the whole episode's ZOH values
        ph = self.physics[i]
        self.load[i] = load
        ph.set_params(u._plant_at(load))
        ph.reset(q0)
        self.q[i], self.qd[i], self.time[i] = q0, 0.0, 0.0
        self.step_count[i], self.hold[i], self.locked[i] = 0, q0, False
        self.phase[i] = -1
        self._enter_phase(i, 0)

    def _enter_phase(self, i: int, k: int) -> None:
        if self.phase[i] >= 0:  # joints leaving control keep their final reference
            prev = self.phase[i]
            self.hold[i, self._ctrl[prev]] = self._target[prev, self._ctrl[prev]]
        self.phase[i] = k
        self.phase_q0[i] = self.q[i]
        if np.any(self._lock[k] != self.locked[i]):
            ph = self.physics[i]
            ph.data.qpos[:], ph.data.qvel[:], ph.data.time = self.q[i], self.qd[i], self.time[i]
            ph.set_brakes(self._lock[k])  # impulse on newly locked joints, eq_data, eq_active
            self.qd[i] = ph.data.qvel
            self.locked[i] = self._lock[k]

    # --- step ------------------------------------------------------------------------------------
    def step(self, actions):
        a = np.asarray(actions, float)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions: expected shape {self.action_space.shape} but found {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite")
        done_before = self._autoreset.copy()
        if done_before.any():  # NEXT_STEP autoreset: these instances restart and ignore their action
            for i in np.flatnonzero(done_before):
                self._reset_one(i, None, None, None, None)
        a = np.clip(a, -1.0, 1.0)
        N = self.num_envs
        torque = np.zeros((N, self.n))
        torque[:, self.active] = a * self.torque_limits[self.active]
        w = self._w[np.arange(N), self.step_count]
        self._physics_step(torque, w, ~done_before)
        run = ~done_before
        self.step_count[run] += 1
        self.time[run] = self.step_count[run] * self.dt
        due = run & (self.phase + 1 < len(self.plan)) & (self.time >= self._ends[self.phase] - 1e-9)
        for i in np.flatnonzero(due):  # phase changes are rare: loop over the few instances that switch
            while self.phase[i] + 1 < len(self.plan) and self.time[i] >= self._ends[self.phase[i]] - 1e-9:
                self._enter_phase(i, self.phase[i] + 1)
        diverged = run & ~(np.all(np.isfinite(self.q), axis=1) & np.all(np.isfinite(self.qd), axis=1)
                           & (np.max(np.abs(self.qd), axis=1) <= self.proto.max_speed))
        obs = np.nan_to_num(self._obs(), nan=0.0, posinf=1e6, neginf=-1e6)
        ctrl = self._ctrl[self.phase]
        e = np.where(ctrl, obs[:, self.obs_slices["q"]] - obs[:, self.obs_slices["q_ref"]], 0.0)
        ed = np.where(ctrl, obs[:, self.obs_slices["qd"]] - obs[:, self.obs_slices["qd_ref"]], 0.0)
        wts = self.proto.weights
        terms = {"reward_tracking": -wts["tracking"] * np.sum(e**2, axis=1),
                 "reward_velocity": -wts["velocity"] * np.sum(ed**2, axis=1),
                 "reward_torque": -wts["torque"] * np.sum(a**2, axis=1),
                 "reward_divergence": np.where(diverged, -self.proto.divergence_penalty, 0.0)}
        reward = sum(terms.values())
        truncated = run & ~diverged & (self.step_count >= self._steps)
        reward = np.where(done_before, 0.0, reward)
        self._autoreset = diverged | truncated
        return obs, reward, diverged, truncated, self._infos(torque, w, diverged, terms, e)

    def _physics_step(self, torque, w, run) -> None:
        nstep = self.proto.frame_skip
        state = np.concatenate([self.time[:, None], self.q, self.qd], axis=1)
        control = np.concatenate([torque, w, self.locked.astype(float)], axis=1)[:, None, :]
        out, _ = rollout.rollout(self._models, self._datas, state, np.repeat(control, nstep, axis=1),
                                 control_spec=_CONTROL, nstep=nstep, persistent_pool=True)
        last = out[:, -1]
        self.q[run], self.qd[run] = last[run, 1:1 + self.n], last[run, 1 + self.n:1 + 2 * self.n]

    # --- observations and infos ------------------------------------------------------------------
    def reference(self):
        """(q_ref, q̇_ref, q̈_ref) of every instance, (N, n) each."""
        k = self.phase
        ctrl, target, q0 = self._ctrl[k], self._target[k], self.phase_q0
        tau = np.clip((self.time - self._starts[k]) / self._dur[k], 0.0, 1.0)[:, None]
        T = self._dur[k][:, None]
        step = self._step_profile[k][:, None]
        s = np.where(step, 1.0, tau**3 * (10 - 15 * tau + 6 * tau**2))
        ds = np.where(step, 0.0, 30 * tau**2 * (1 - tau) ** 2 / T)
        dds = np.where(step, 0.0, 60 * tau * (1 - tau) * (1 - 2 * tau) / T**2)
        dq = target - q0
        return (np.where(ctrl, q0 + dq * s, self.hold), np.where(ctrl, dq * ds, 0.0), np.where(ctrl, dq * dds, 0.0))

    def _obs(self) -> np.ndarray:
        q_ref, qd_ref, qdd_ref = self.reference()
        k = self.phase
        progress = np.clip((self.time - self._starts[k]) / self._dur[k], 0.0, 1.0)
        return np.concatenate([self.q, self.qd, q_ref, qd_ref, qdd_ref, self._ctrl[k].astype(float),
                               self.locked.astype(float), k[:, None].astype(float), progress[:, None]], axis=1)

    def _infos(self, torque, w, diverged, terms, e=None) -> dict:
        if e is None:
            obs = self._obs()
            e = np.where(self._ctrl[self.phase], obs[:, self.obs_slices["q"]] - obs[:, self.obs_slices["q_ref"]], 0.0)
        info = {"time": self.time.copy(), "phase": self.phase.copy(), "load": self.load.copy(),
                "disturbance": np.asarray(w, float).copy(), "torque": np.asarray(torque, float).copy(),
                "tracking_error": e, "controlled": self._ctrl[self.phase].copy(), "locked": self.locked.copy(),
                "diverged": np.asarray(diverged, bool).copy()}
        if terms:
            info.update(terms)
        return info

    def close_extras(self, **kwargs):
        self.physics, self._models, self._datas = [], [], []
