"""The environment shared by every arm: keyword defaults, validation, Gymnasium's API, rendering.

Domain modules (``uarm2.py``, ``scara.py``) declare their robot, their own arguments and default
plan, document the environment and register its ids; this module runs it. The task logic
(references, observation, reward, episode draws) is :mod:`.task`, shared with the batched env; the
simulation is :mod:`.physics`.
"""

from __future__ import annotations

import copy
import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from robustarms.environment import check_rendering

from .disturbances import make_disturbance
from .disturbances import paper_joints as joints_of_paper_signals
from .nominal import NominalModel
from .observation import OBS_FIELDS, ObsLayout  # noqa: F401  (re-exported: robustarms.envs.arm_env.ObsLayout)
from .params import ArmParams, Robot
from .physics import ArmPhysics
from .plans import Phase, validate_plan
from .task import REFERENCES, PlanTable, Task, draw_episode, joint_vector, load_range

# What each version of the ids changed, as the keyword arguments that bring the older behaviour back:
# every id `robustarms/<robot>-v<k>` is its class with VERSIONS[k] (the class defaults are the newest).
VERSIONS = {
    0: dict(reference="rest", paper_joints="ends", physics_timestep=0.001),
    1: {},
}
LATEST = max(VERSIONS)

RESET_OPTIONS = ("load", "q0", "disturbance")


MAX_FRAME_SKIP = 1000  # physics steps per control step (1 µs at the UArm II's 5 ms period)
MAX_EPISODE_STEPS = 1_000_000  # control steps per episode (83 min at 5 ms); episodes are held whole
_RUN = np.ones(1, bool)  # the single env's one instance always runs (read-only)


# Magnitudes no arm has: refused rather than simulated into overflow or a 28 GiB frame buffer. Each bound is
# orders of magnitude past the robots' own values (UArm II torques ~1 N·m, SCARA ~10 N·m; speeds ~5 rad/s).
MAX_WEIGHT = 1e6  # reward weights and the divergence penalty
MAX_SPEED_BOUND = 1e4  # rad/s, max_speed
MAX_ANGLE = 2 * math.pi  # rad, |q0| and |setpoint|: one turn either way
MAX_SCALE = 1e3  # mass, inertia and friction scales
MAX_TORQUE = 1e4  # N·m, torque limits and disturbance amplitudes
MAX_PIXELS = 8192  # render width and height


def _number(name: str, value, low: float = 0.0, strict: bool = False, high: float = math.inf) -> float:
    """``value`` (a Python or numpy number, a 0-d array included) as a finite float in [``low``, ``high``]
    (> ``low`` when ``strict``); a bool or a numeric string is refused. Errors name the argument."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok or not np.isfinite(value) or value < low or (strict and value == low) or value > high:
        rule = (f"> {low:g}" if strict else f">= {low:g}") + (f" and <= {high:g}" if high < math.inf else "")
        raise ValueError(f"{name} must be a finite number {rule}, found {value!r}")
    return float(value)


def _at_most(name: str, values, bound: float, unit: str = "") -> None:
    """Refuse a validated vector with an entry past ``bound`` in magnitude, naming the argument."""
    if np.any(np.abs(np.asarray(values, float)) > bound):
        raise ValueError(f"{name}: expected magnitudes <= {bound:g}{unit}, found {np.asarray(values).tolist()}")


def _scale(name: str, value, n: int):
    """A mass or inertia scale: positive, a scalar or one per link (a zero mass has no dynamics)."""
    try:
        arr = np.asarray(value, dtype=float) if not isinstance(value, (bool, str)) else np.array(np.nan)
    except (TypeError, ValueError):
        arr = np.array(np.nan)
    if arr.ndim not in (0, 1) or (arr.ndim == 1 and arr.shape != (n,)) or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}: expected a positive scalar or {n} positive values, found {value!r}")
    _at_most(name, arr, MAX_SCALE)
    return value


class ArmEnv(gym.Env):
    """Phase-planned tracking on a planar arm in MuJoCo. See the domain classes for documentation.

    The keyword defaults below are every arm's, and the newest version's; a domain class names only
    the arguments it adds or whose default differs and passes the rest through ``**kwargs``, and older
    versions of an id are these classes with the keywords of their time (see ``VERSIONS`` in the
    domain modules).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    robot: Robot  # set by each domain class

    def __init__(self, *, active, plan, setpoint=0.0, q0=0.0, load=(0.0, 1.0), nominal_load: float = 0.0,
                 mass_scale=1.0, inertia_scale=1.0, friction_scale=1.0, disturbance="random", disturbance_amplitude=None,
                 paper_joints: str = "active", plane: str = "horizontal", torque_limits=None,
                 physics_timestep: float | None = None, frame_skip: int | None = None, hold_time: float = 1.0,
                 reference: str = "measured",
                 tracking_weight: float = 10.0, velocity_weight: float = 0.1, torque_weight: float = 0.01,
                 divergence_penalty: float = 100.0, max_speed: float = 50.0, reset_noise_scale: float = 0.0,
                 render_mode=None, width: int = 480, height: int = 480):
        robot, n = self.robot, self.robot.params.n
        self.n = n
        self.active = np.asarray(active, bool)
        self.setpoint = joint_vector("setpoint", setpoint, n)
        self.q0 = joint_vector("q0", q0, n)
        _at_most("setpoint", self.setpoint, MAX_ANGLE, " rad (one turn)")
        _at_most("q0", self.q0, MAX_ANGLE, " rad (one turn)")
        # a domain's named plan is a function of the set-point and start (PPA's strokes depend on them)
        self.plan: tuple[Phase, ...] = validate_plan(plan(self.setpoint, self.q0) if callable(plan) else plan, self.active)
        if isinstance(load, bool):
            raise ValueError(f"load must be a number or a (low, high) pair in [0, 1], found {load!r}")
        self.load_range = load_range(load)
        self.scales = dict(mass_scale=_scale("mass_scale", mass_scale, n),
                           inertia_scale=_scale("inertia_scale", inertia_scale, n), friction_scale=friction_scale)
        # the load the model assumes, a fraction of the rated payload like the plant's load (LoadModel)
        nominal_load = _number("nominal_load", nominal_load, high=1.0)
        self.plane = plane
        self.plant_params: ArmParams = self.plant_at(self.load_range[0])  # validates scales and plane
        _at_most("friction_scale", friction_scale, MAX_SCALE)
        self.nominal = NominalModel(robot.plant(float(nominal_load), plane=plane))
        self.nominal_load = float(nominal_load)
        self.torque_limits = joint_vector("torque_limits", robot.torque_limits if torque_limits is None
                                          else torque_limits, n)
        if np.any(self.torque_limits <= 0):
            raise ValueError(f"torque_limits must be > 0, found {self.torque_limits.tolist()}")
        _at_most("torque_limits", self.torque_limits, MAX_TORQUE, " N·m")
        if disturbance_amplitude is not None:
            _at_most("disturbance_amplitude", _number("disturbance_amplitude", disturbance_amplitude), MAX_TORQUE, " N·m")
        timestep, self.frame_skip = self._timing(physics_timestep, frame_skip)
        hold_time = _number("hold_time", hold_time)
        if reference not in REFERENCES:
            raise ValueError(f"reference must be one of {', '.join(REFERENCES)}, found {reference!r}")
        self.reference_mode = reference
        self.paper_joints = joints_of_paper_signals(self.active, paper_joints)
        self.disturbance = self.make_disturbance(disturbance, disturbance_amplitude)
        self.weights = dict(tracking=_number("tracking_weight", tracking_weight, high=MAX_WEIGHT),
                            velocity=_number("velocity_weight", velocity_weight, high=MAX_WEIGHT),
                            torque=_number("torque_weight", torque_weight, high=MAX_WEIGHT))
        self.divergence_penalty = _number("divergence_penalty", divergence_penalty, high=MAX_WEIGHT)
        self.max_speed = _number("max_speed", max_speed, strict=True, high=MAX_SPEED_BOUND)
        self.reset_noise_scale = _number("reset_noise_scale", reset_noise_scale, high=MAX_ANGLE)

        self.plan_table = PlanTable(self.plan, self.setpoint, n)
        self.duration = float(self.plan_table.end[-1] + hold_time)
        steps = math.ceil(self.duration / (timestep * self.frame_skip) - 1e-9) if self.duration < 1e12 else math.inf
        if steps > MAX_EPISODE_STEPS:  # the batched env and the metrics hold whole episodes
            raise ValueError(f"hold_time={hold_time:g} s and the plan make an episode of {self.duration:g} s, "
                             f"{steps:g} control steps; at most {MAX_EPISODE_STEPS} are allowed")
        self.episode_steps = int(steps)
        self.physics = self.make_physics(self.plant_params, timestep)
        self.dt = self.physics.timestep * self.frame_skip
        self.layout = ObsLayout(n)
        self.obs_slices = self.layout.slices
        self.action_space = spaces.Box(-1.0, 1.0, (int(self.active.sum()),), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.layout.size,), dtype=np.float64)
        self.task = self.make_task(1)

        self.render_mode = render_mode
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, found {render_mode!r}")
        check_rendering(render_mode)  # an unknown MUJOCO_GL, or a window without a display: refused now
        for name, v in (("width", width), ("height", height)):
            if not (isinstance(v, (int, np.integer)) and not isinstance(v, bool) and 1 <= v <= MAX_PIXELS):
                raise ValueError(f"{name} must be an integer in [1, {MAX_PIXELS}] (pixels), found {v!r}")
        self.width, self.height = int(width), int(height)
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self._renderer = None
        self._ended = False  # set by a terminated or truncated step, cleared by reset()
        self._start_episode(self.q0, self.load_range[0], np.zeros((self.episode_steps + 1, n)))

    def _timing(self, physics_timestep, frame_skip) -> tuple[float, int]:
        """(physics step, physics steps per control step). The control period is
        ``frame_skip × physics_timestep``; what is not given follows from the robot's control period
        (one physics step per control period when neither is given)."""
        if frame_skip is not None and not (isinstance(frame_skip, (int, np.integer)) and not isinstance(frame_skip, bool)
                                           and 1 <= frame_skip <= MAX_FRAME_SKIP):
            raise ValueError(f"frame_skip must be an integer in [1, {MAX_FRAME_SKIP}] or None, found {frame_skip!r}")
        period = self.robot.control_period
        if physics_timestep is None:
            return period / (frame_skip or 1), int(frame_skip or 1)
        ts = physics_timestep
        if isinstance(ts, bool) or not isinstance(ts, (int, float, np.floating)) or not (np.isfinite(ts) and ts > 0):
            raise ValueError(f"physics_timestep must be a number > 0 (s) or None, found {physics_timestep!r}")
        if frame_skip is not None:
            return float(ts), int(frame_skip)
        steps = int(round(period / ts)) if period / ts < 2 * MAX_FRAME_SKIP else 2 * MAX_FRAME_SKIP
        if steps > MAX_FRAME_SKIP:
            raise ValueError(f"physics_timestep={ts!r} would take more than {MAX_FRAME_SKIP} physics steps per "
                             f"control period of {period} s; at least {period / MAX_FRAME_SKIP:g} s")
        if steps < 1 or abs(steps * ts - period) > 1e-9 * period:
            raise ValueError(f"physics_timestep={ts!r} does not divide the control period of {period} s; "
                             f"pass frame_skip too, or a divisor such as {period / 5:g}")
        return float(ts), steps

    @classmethod
    def check_keywords(cls, kwargs: dict, own: tuple = ()) -> None:
        """Refuse keyword arguments neither this class nor the domain (``own``) takes, naming them and
        the valid ones (instead of Python's TypeError from deep inside ``gym.make``)."""
        import inspect

        base = [p for p in inspect.signature(ArmEnv.__init__).parameters if p not in ("self", "active", "plan")]
        unknown = sorted(k for k in kwargs if k not in base and k not in own)
        if unknown:
            raise ValueError(f"unknown keyword argument{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
                             f"for {cls.__name__}; valid: {', '.join(sorted(set(base) | set(own)))}")

    # --- what the batched env shares ------------------------------------------------------------
    def make_task(self, num: int) -> Task:
        """The task state of ``num`` instances of this environment's plan, timing and reward."""
        return Task(self.plan_table, num, self.dt, self.episode_steps, self.active, self.torque_limits, self.weights,
                    self.divergence_penalty, self.max_speed, self.reference_mode)

    def make_physics(self, params: ArmParams, timestep: float | None = None) -> ArmPhysics:
        """A MuJoCo model of this robot with ``params``, this environment's physics step and torque limits."""
        return ArmPhysics(self.robot.asset, params, self.physics.timestep if timestep is None else timestep,
                          self.torque_limits)

    def plant_at(self, load: float) -> ArmParams:
        """The true plant's parameters at load ``load`` (this environment's scales and plane)."""
        return self.robot.plant(load, plane=self.plane, **self.scales)

    def make_disturbance(self, spec, amplitude=None):
        """A disturbance of this robot from any ``disturbance`` value (``amplitude`` overrides its scale)."""
        return make_disturbance(spec, self.n, amplitude, self.robot.paper_amplitude, self.robot.random_amplitude,
                                self.paper_joints)

    def draw_episode(self, rng, options: dict, disturbance=None):
        """``(load, q0, w)`` of a new episode drawn from ``rng`` (:func:`~robustarms.envs.task.draw_episode`)
        under reset ``options`` (``load``, ``q0``; ``disturbance`` is resolved by the caller)."""
        load = options.get("load")
        if load is not None and np.ndim(load) != 0:  # load_range would take a pair's low end silently
            raise ValueError(f"reset option load must be one number, this episode's load, found {load!r}; the "
                             f"env's load= keyword takes a (low, high) range to draw from")
        load = load_range(load)[0] if load is not None else None
        q0 = joint_vector("q0", self.q0 if options.get("q0") is None else options["q0"], self.n)
        _at_most("q0", q0, MAX_ANGLE, " rad (one turn)")
        return draw_episode(rng, self.load_range, q0, self.reset_noise_scale,
                            self.disturbance if disturbance is None else disturbance, load, self.duration, self.task.times)

    # --- MuJoCo handles as in Gymnasium's MujocoEnv -------------------------------------------
    @property
    def model(self):
        return self.physics.model

    @property
    def data(self):
        return self.physics.data

    # --- episode state ---------------------------------------------------------------------------
    def _start_episode(self, q0: np.ndarray, load: float, w: np.ndarray) -> None:
        self.load = load
        self.plant_params = self.plant_at(load)
        self.physics.set_params(self.plant_params)
        self.physics.reset(q0)
        self.task.start(0, q0, load, w)
        self._enter_phase(0)

    def _enter_phase(self, k: int) -> None:
        self.physics.set_brakes(self.plan_table.locked[k])  # the impulse first: the reference starts after it
        self.task.enter_phase(0, k, self.physics.q, self.physics.qd)

    @property
    def phase(self) -> int:
        return int(self.task.phase[0])

    def reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Reference (q_ref, q̇_ref, q̈_ref) of every joint now."""
        return tuple(r[0] for r in self.task.current_reference())

    @property
    def final_targets(self) -> np.ndarray:
        """Where each joint should be at the end of the plan (its last phase target)."""
        return self.plan_table.final_targets(self.q0)

    def __deepcopy__(self, memo):
        """A copy that continues the episode exactly as the original would: the simulation state
        (MjData), the task (step count, phase, hold values), the disturbance table and the random
        generator are copied (a renderer is not: the copy opens its own). Pickling instead makes a
        fresh env from the constructor arguments, as Gymnasium's ``EzPickle`` does."""
        cls = type(self)
        new = cls.__new__(cls)
        memo[id(self)] = new
        for k, v in self.__dict__.items():
            new.__dict__[k] = None if k == "_renderer" else copy.deepcopy(v, memo)
        return new

    # --- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"reset options must be a dict of {', '.join(RESET_OPTIONS)}, found {options!r}")
        options = dict(options or {})
        unknown = set(options) - set(RESET_OPTIONS)
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: {', '.join(RESET_OPTIONS)}")
        # options["disturbance"] replaces the environment's disturbance for this episode only (the
        # adversarial search and the torque-pulse wrapper use it): any spec make_disturbance accepts.
        dist = self.make_disturbance(options["disturbance"]) if "disturbance" in options else None
        load, q0, w = self.draw_episode(self.np_random, options, dist)
        self._start_episode(q0, load, w)
        self._ended = False
        if self.render_mode == "human":
            self.render()
        q, qd = self.physics.q, self.physics.qd
        obs = self.task.observation(q[None], qd[None])
        zeros = np.zeros((1, self.n))
        return obs[0], self.task.info(zeros, zeros, [False], None, self.task.errors(obs)[0])

    def step(self, action):
        if self._ended:  # Gymnasium does not stop it; past the horizon the task has no reference or disturbance
            raise ResetNeeded("Cannot call env.step() on an episode that has ended (terminated or truncated); "
                              "call env.reset() first")
        if np.iscomplexobj(action):
            raise ValueError(f"action must be real, found {action!r}")
        try:
            a = np.array(action, dtype=float)  # a copy: clipped in place below
        except (TypeError, ValueError):
            raise ValueError(f"action must be an array of real numbers, found {action!r}") from None
        if a.shape != self.action_space.shape:
            raise ValueError(f"Action dimension mismatch: expected shape {self.action_space.shape} but found {a.shape}")
        task, a = self.task, a[None]
        controls = task.controls(a)  # out-of-range actions are clipped, as documented
        if controls is None:
            raise ValueError(f"action must be finite, found {a[0].tolist()}")
        torque, w = controls
        stable = self.physics.step(torque[0], w[0], self.frame_skip)
        if len(task.advance(_RUN)):
            while task.phase_due()[0]:
                self._enter_phase(self.phase + 1)
        data = self.physics.data  # read, not kept: the observation copies the state
        obs, reward, terms, diverged, truncated, e = task.outcome(data.qpos[None], data.qvel[None], a,
                                                                  _RUN if stable else ~_RUN, _RUN)
        if self.render_mode == "human":
            self.render()
        self._ended = bool(diverged[0] or truncated[0])
        return obs[0], float(reward[0]), bool(diverged[0]), bool(truncated[0]), task.info(torque, w, diverged, terms, e)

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
