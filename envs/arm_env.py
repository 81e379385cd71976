"""The task side shared by every arm: phases and references, brakes, load, disturbance, reward.

Domain modules (``uarm2.py``, ``scara.py``) declare their robot and default plan and document the
environment; this module runs it. Simulation details stay in :mod:`robustarms.envs.physics`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from .disturbances import make_disturbance
from .nominal import NominalModel
from .params import ArmParams, Robot
from .physics import ArmPhysics
from .plans import Phase, quintic, validate_plan

OBS_FIELDS = ("q", "qd", "q_ref", "qd_ref", "qdd_ref", "controlled", "locked", "phase", "progress")


@dataclass(frozen=True)
class ObsLayout:
    """Where each quantity sits in the flat observation vector of an n-joint arm.

    ``q, qd, q_ref, qd_ref, qdd_ref`` (rad, rad/s, rad/s²), the ``controlled`` and ``locked`` joint
    masks (0/1), then the phase index and the phase's progress in [0, 1].
    """

    n: int

    @property
    def size(self) -> int:
        return 7 * self.n + 2

    @property
    def slices(self) -> dict[str, slice]:
        n = self.n
        out = {f: slice(i * n, (i + 1) * n) for i, f in enumerate(OBS_FIELDS[:7])}
        out["phase"] = slice(7 * n, 7 * n + 1)
        out["progress"] = slice(7 * n + 1, 7 * n + 2)
        return out

    def split(self, obs) -> dict[str, np.ndarray]:
        """Views of a single ``(size,)`` or batched ``(B, size)`` observation by field name."""
        obs = np.asarray(obs)
        if obs.ndim not in (1, 2) or obs.shape[-1] != self.size:
            raise ValueError(f"observation: expected shape ({self.size},) or (B, {self.size}) for a "
                             f"{self.n}-joint arm but found {obs.shape}")
        return {k: obs[..., s] for k, s in self.slices.items()}


def _joint_vector(name: str, value, n: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected a finite scalar or {n} values but found {value!r}")
    return arr


def _load_range(load) -> tuple[float, float]:
    lo, hi = (load, load) if np.ndim(load) == 0 else tuple(load) if len(load) == 2 else (None, None)
    if lo is None or not all(isinstance(v, (int, float, np.floating, np.integer)) for v in (lo, hi)):
        raise ValueError(f"load must be a number or a (low, high) pair, found {load!r}")
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0 or hi < lo:
        raise ValueError(f"load must satisfy 0 <= low <= high (finite), found {load!r}")
    return float(lo), float(hi)


class ArmEnv(gym.Env, EzPickle):
    """Phase-planned tracking on a planar arm in MuJoCo. See the domain classes for documentation."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    robot: Robot  # set by each domain class

    def __init__(self, *, active, plan, setpoint, q0, load, nominal_load, mass_scale, inertia_scale,
                 friction_scale, disturbance, disturbance_amplitude, plane, torque_limits, frame_skip,
                 hold_time, tracking_weight, velocity_weight, torque_weight, divergence_penalty, max_speed,
                 reset_noise_scale, render_mode, width, height, ezpickle_kwargs):
        EzPickle.__init__(self, **ezpickle_kwargs)
        robot, n = self.robot, self.robot.params.n
        self.n = n
        self.active = np.asarray(active, bool)
        self.plan: tuple[Phase, ...] = validate_plan(plan, self.active)
        self.setpoint = _joint_vector("setpoint", setpoint, n)
        self.q0 = _joint_vector("q0", q0, n)
        self.load_range = _load_range(load)
        self.scales = dict(mass_scale=mass_scale, inertia_scale=inertia_scale, friction_scale=friction_scale)
        self.plane = plane
        self._plant_at = lambda eps: robot.plant(eps, plane=plane, **self.scales)
        self.plant_params: ArmParams = self._plant_at(self.load_range[0])  # validates scales and plane
        self.nominal = NominalModel(robot.plant(float(nominal_load), plane=plane))
        self.nominal_load = float(nominal_load)
        self.torque_limits = _joint_vector("torque_limits", robot.torque_limits if torque_limits is None
                                           else torque_limits, n)
        if np.any(self.torque_limits <= 0):
            raise ValueError(f"torque_limits must be > 0, found {self.torque_limits.tolist()}")
        if not (isinstance(frame_skip, (int, np.integer)) and frame_skip >= 1):
            raise ValueError(f"frame_skip must be an integer >= 1, found {frame_skip!r}")
        if not (np.isfinite(hold_time) and hold_time >= 0):
            raise ValueError(f"hold_time must be >= 0, found {hold_time!r}")
        self.disturbance = make_disturbance(disturbance, n, disturbance_amplitude, robot.paper_amplitude,
                                            robot.random_amplitude)
        self.weights = dict(tracking=float(tracking_weight), velocity=float(velocity_weight),
                            torque=float(torque_weight))
        self.divergence_penalty, self.max_speed = float(divergence_penalty), float(max_speed)
        self.reset_noise_scale = float(reset_noise_scale)

        self.physics = ArmPhysics(robot.asset, self.plant_params)
        self.frame_skip = int(frame_skip)
        self.dt = self.physics.timestep * self.frame_skip
        self._phase_ends = np.cumsum([p.duration for p in self.plan])
        self.duration = float(self._phase_ends[-1] + hold_time)
        self.episode_steps = int(math.ceil(self.duration / self.dt - 1e-9))
        self.layout = ObsLayout(n)
        self.obs_slices = self.layout.slices
        self.action_space = spaces.Box(-1.0, 1.0, (int(self.active.sum()),), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.layout.size,), dtype=np.float64)

        self.render_mode = render_mode
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, found {render_mode!r}")
        self.width, self.height = width, height
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self._renderer = None
        self._warned_limit = False
        self.load = self.load_range[0]
        self._episode_disturbance = self.disturbance
        self._w_table = np.zeros((self.episode_steps + 1, n))  # filled by reset()
        self._start_episode(self.q0, self.load)

    # --- MuJoCo handles as in Gymnasium's MujocoEnv -------------------------------------------
    @property
    def model(self):
        return self.physics.model

    @property
    def data(self):
        return self.physics.data

    # --- episode state ---------------------------------------------------------------------------
    def _start_episode(self, q0: np.ndarray, load: float) -> None:
        self.load = load
        self.plant_params = self._plant_at(load)
        self.physics.set_params(self.plant_params)
        self.physics.reset(q0)
        self._step_count = 0
        self._hold = q0.copy()  # reference value of each joint outside its controlled phases
        self._phase = -1
        self._enter_phase(0)

    def _enter_phase(self, k: int) -> None:
        ph = self.plan[k]
        q = self.physics.q
        if self._phase >= 0:  # joints leaving control keep their final reference as hold value
            prev = self.plan[self._phase]
            self._hold[list(prev.controlled)] = self._phase_target(prev)
        self._phase = k
        self._phase_start_time = 0.0 if k == 0 else float(self._phase_ends[k - 1])
        # what the step loop reads every step, computed once per phase
        self._idx, self._target = np.array(ph.controlled, int), self._phase_target(ph)
        self._phase_q0 = q[self._idx]
        self._controlled = np.zeros(self.n, bool)
        self._controlled[self._idx] = True
        locked = np.zeros(self.n, bool)
        locked[list(ph.locked)] = True
        self.physics.set_brakes(locked)
        self._locked = self.physics.locked
        self._masks = np.concatenate([self._controlled, self._locked]).astype(float)

    def _phase_target(self, ph: Phase) -> np.ndarray:
        return self.setpoint[list(ph.controlled)] if ph.target is None else np.asarray(ph.target, float)

    def _time(self) -> float:
        return self._step_count * self.dt  # exact multiple, free of floating accumulation

    def reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference (q_ref, q̇_ref, q̈_ref) of every joint now."""
        ph = self.plan[self._phase]
        q_ref, qd_ref, qdd_ref = self._hold.copy(), np.zeros(self.n), np.zeros(self.n)
        idx, target = self._idx, self._target
        if ph.profile == "step":
            q_ref[idx] = target
        else:
            q_ref[idx], qd_ref[idx], qdd_ref[idx] = quintic(self._phase_q0, target, ph.duration,
                                                            self._time() - self._phase_start_time)
        return q_ref, qd_ref, qdd_ref

    @property
    def phase(self) -> int:
        return self._phase

    @property
    def final_targets(self) -> np.ndarray:
        """Where each joint should be at the end of the plan (its last phase target)."""
        out = self.q0.copy()
        for ph in self.plan:
            out[list(ph.controlled)] = self._phase_target(ph)
        return out

    def _progress(self) -> float:
        ph = self.plan[self._phase]
        return min(max((self._time() - self._phase_start_time) / ph.duration, 0.0), 1.0)

    def _obs(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        q_ref, qd_ref, qdd_ref = self.reference()
        return np.concatenate([q, qd, q_ref, qd_ref, qdd_ref, self._masks, (float(self._phase), self._progress())])

    # --- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"load", "q0", "disturbance"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: load, q0, disturbance")
        if "load" in options:
            load = _load_range(options["load"])[0]
        else:
            lo, hi = self.load_range
            load = float(self.np_random.uniform(lo, hi)) if hi > lo else lo
        q0 = _joint_vector("q0", options.get("q0", self.q0), self.n)
        if self.reset_noise_scale > 0:
            q0 = q0 + self.np_random.uniform(-self.reset_noise_scale, self.reset_noise_scale, self.n)
        # options["disturbance"] replaces the environment's disturbance for this episode only (the
        # adversarial search and the torque-pulse wrapper use it): any spec make_disturbance accepts.
        self._episode_disturbance = self.disturbance if "disturbance" not in options else make_disturbance(
            options["disturbance"], self.n, None, self.robot.paper_amplitude, self.robot.random_amplitude)
        self._episode_disturbance.reset(self.np_random, self.duration)
        # the whole episode's zero-order-held values at once: one vectorised call instead of one per step
        self._w_table = np.asarray(self._episode_disturbance(np.arange(self.episode_steps + 1) * self.dt), float)
        self._check_time_limit()
        self._start_episode(q0, load)
        if self.render_mode == "human":
            self.render()
        return self._obs(self.physics.q, self.physics.qd), self._info(np.zeros(self.n), np.zeros(self.n), False, {})

    def _check_time_limit(self) -> None:
        limit = getattr(self.spec, "max_episode_steps", None) if self.spec is not None else None
        if limit is not None and limit < self.episode_steps and not self._warned_limit:
            self._warned_limit = True
            warnings.warn(f"the TimeLimit of {limit} steps ends episodes before the plan does "
                          f"({self.episode_steps} steps); pass max_episode_steps={self.episode_steps} to gym.make",
                          stacklevel=3)

    def step(self, action):
        a = np.asarray(action, dtype=float)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action: expected shape {self.action_space.shape} but found {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, found {a.tolist()}")
        a = np.clip(a, -1.0, 1.0)  # out-of-range actions are clipped, as documented
        torque = np.zeros(self.n)
        torque[self.active] = a * self.torque_limits[self.active]
        w = self._w_table[min(self._step_count, len(self._w_table) - 1)].copy()  # ZOH over the control period
        stable = self.physics.step(torque, w, self.frame_skip)
        self._step_count += 1
        t = self._time()
        while self._phase + 1 < len(self.plan) and t >= self._phase_ends[self._phase] - 1e-9:
            self._enter_phase(self._phase + 1)
        q, qd = self.physics.q, self.physics.qd
        # a NaN or infinite speed fails the comparison too
        diverged = (not stable) or not (np.abs(qd).max() <= self.max_speed and np.isfinite(q).all())
        obs = self._obs(q, qd)
        if diverged:
            obs = np.nan_to_num(obs, nan=0.0, posinf=1e6, neginf=-1e6)
        e, ed = self._errors(obs)
        terms = {"reward_tracking": -self.weights["tracking"] * float(e @ e),
                 "reward_velocity": -self.weights["velocity"] * float(ed @ ed),
                 "reward_torque": -self.weights["torque"] * float(a @ a)}
        terms["reward_divergence"] = -self.divergence_penalty if diverged else 0.0
        reward = float(sum(terms.values()))
        truncated = (not diverged) and self._step_count >= self.episode_steps
        if self.render_mode == "human":
            self.render()
        return obs, reward, diverged, truncated, self._info(torque, w, diverged, terms, e)

    def _errors(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = self.obs_slices
        mask = self._controlled
        return (np.where(mask, obs[s["q"]] - obs[s["q_ref"]], 0.0), np.where(mask, obs[s["qd"]] - obs[s["qd_ref"]], 0.0))

    def _info(self, torque, w, diverged, terms, e=None):
        if e is None:
            e = self._errors(self._obs(self.physics.q, self.physics.qd))[0]
        return {"time": self._time(), "phase": self._phase, "load": self.load, "disturbance": np.asarray(w, float),
                "torque": np.asarray(torque, float), "tracking_error": e, "controlled": self._controlled.copy(),
                "locked": self._locked.copy(), "diverged": bool(diverged), **terms}

    # --- rendering -------------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            self._renderer = MujocoRenderer(self.model, self.data, width=self.width, height=self.height,
                                            camera_name="top")
        return self._renderer.render(self.render_mode)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
