"""What one robustarms task is, validated once: :class:`TaskSpec`.

A task spec is the frozen description every part builds from: the robot, the actuation, the plan
table, the timing, the reward weights, the load and disturbance models, the limits and the
observation layout. ``TaskSpec.make(env_id, **kwargs)`` resolves a registered id and its keyword
arguments (the same ones ``gym.make`` takes) without building MuJoCo; :class:`~.arm_env.ArmEnv`
and :class:`~.batched.BatchedArmEnv` run a spec, and the policies' ``from_env``, the evaluation
harness and training read one instead of probing a gym environment. Every keyword is validated
here, once; errors name the argument and what is allowed.
"""

from __future__ import annotations

import copy
import inspect
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Callable

import numpy as np
from gymnasium import spaces

from .disturbances import make_disturbance
from .disturbances import paper_joints as joints_of_paper_signals
from .nominal import NominalModel
from .observation import ObsLayout
from .params import ArmParams, Robot
from .physics import ArmPhysics
from .plans import Phase, validate_plan
from .reward import REWARD_TERMS
from .task import REFERENCES, PlanTable, Task, draw_episode, joint_vector, load_range

MAX_FRAME_SKIP = 1000  # physics steps per control step (1 µs at the UArm II's 5 ms period)
MAX_EPISODE_STEPS = 1_000_000  # control steps per episode (83 min at 5 ms); episodes are held whole
RENDER_MODES = ("human", "rgb_array")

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


def at_most(name: str, values, bound: float, unit: str = "") -> None:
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
    at_most(name, arr, MAX_SCALE)
    return value


def _frozen(arr) -> np.ndarray:
    arr = np.array(arr)
    arr.setflags(write=False)
    return arr


def timing(control_period: float, physics_timestep, frame_skip) -> tuple[float, int]:
    """(physics step, physics steps per control step). The control period is
    ``frame_skip × physics_timestep``; what is not given follows from the robot's control period
    (one physics step per control period when neither is given)."""
    if frame_skip is not None and not (isinstance(frame_skip, (int, np.integer)) and not isinstance(frame_skip, bool)
                                       and 1 <= frame_skip <= MAX_FRAME_SKIP):
        raise ValueError(f"frame_skip must be an integer in [1, {MAX_FRAME_SKIP}] or None, found {frame_skip!r}")
    period = control_period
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


def _reward_weights(given: dict) -> dict:
    """Every reward term's weight by name (:data:`~.reward.REWARD_TERMS`): the keyword's value, else its default."""
    known = {t.keyword for t in REWARD_TERMS}
    unknown = sorted(set(given) - known)
    if unknown:
        raise ValueError(f"unknown keyword argument(s) {', '.join(map(repr, unknown))}; the reward's weights are "
                         f"{', '.join(sorted(known))}")
    return {t.name: _number(t.keyword, given.get(t.keyword, t.default), high=MAX_WEIGHT) for t in REWARD_TERMS}


def _render(render_mode, width, height) -> tuple:
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be one of {list(RENDER_MODES)} or None, found {render_mode!r}")
    for name, v in (("width", width), ("height", height)):
        if not (isinstance(v, (int, np.integer)) and not isinstance(v, bool) and 1 <= v <= MAX_PIXELS):
            raise ValueError(f"{name} must be an integer in [1, {MAX_PIXELS}] (pixels), found {v!r}")
    return render_mode, int(width), int(height)


@dataclass(frozen=True, eq=False)
class TaskSpec:
    """One task, validated: what :class:`~.arm_env.ArmEnv` and :class:`~.batched.BatchedArmEnv` run.

    Made by :meth:`make` (a registered id and its keywords) or a domain class's ``task_spec``
    (its own arguments) through :meth:`build` (the keywords every arm shares, with their
    defaults). Arrays are read-only and nothing is reassigned. ``derive(**changes)`` is the same task with some of
    :meth:`build`'s keywords changed (the batched env's per-instance plants).

    Attributes
    ----------
    env_id : str or None
        The registered id, when made from one.
    robot : Robot
        The arm (asset, nominal parameters, control period, torque limits).
    config, plan_name : str or None
        The domain's configuration ("APA") and named plan ("default"), where it has them.
    arguments : dict
        The keywords of :meth:`build` this spec was made from.
    chosen : dict
        The keywords the user gave :meth:`make` (and :meth:`derive`), without the id's registered ones.
    n, active, plan, plan_table, setpoint, q0, final_targets
        Joints, actuated mask, phases and their array form, set-point, start, the plan's end targets.
    load_range, nominal_load, nominal, scales, plane
        The load's draw range and the model's (fractions of the rated payload), the nominal
        model, the true plant's scales, the plane ("vertical" adds gravity).
    torque_limits, disturbance_spec, disturbance_amplitude, paper_joints
        N·m at action ±1; the disturbance keyword and its amplitude; where the paper's signal acts.
    timestep, frame_skip, dt, duration, episode_steps
        Physics step, physics steps per control step, control period (s); episode length (s, steps).
    reference_mode, weights, divergence_penalty, max_speed, reset_noise_scale
        How references start; every reward term's weight by name (``divergence_penalty`` is the
        divergence term's); the speed bound of divergence; start-position noise.
    layout, observation_size, action_size, observation_space, action_space
        The observation's named fields (:class:`~.observation.ObsLayout`), the spaces and their sizes.
    render_mode, width, height
        Rendering (not part of the task's dynamics).
    """

    robot: Robot
    arguments: dict
    active: np.ndarray
    plan: tuple[Phase, ...]
    setpoint: np.ndarray
    q0: np.ndarray
    load_range: tuple[float, float]
    nominal_load: float
    scales: dict
    plane: str
    torque_limits: np.ndarray
    disturbance_spec: Any
    disturbance_amplitude: float | None
    paper_joints: tuple
    timestep: float
    frame_skip: int
    hold_time: float
    reference_mode: str
    weights: dict
    max_speed: float
    reset_noise_scale: float
    render_mode: str | None
    width: int
    height: int
    env_id: str | None = None
    config: str | None = None
    plan_name: str | None = None
    chosen: dict = field(default_factory=dict)
    _disturbance: Any = field(default=None, repr=False)

    # --- construction --------------------------------------------------------------------------
    @classmethod
    def build(cls, robot: Robot, *, active, plan, setpoint=0.0, q0=0.0, load=(0.0, 1.0), nominal_load: float = 0.0,
              mass_scale=1.0, inertia_scale=1.0, friction_scale=1.0, disturbance="random", disturbance_amplitude=None,
              paper_joints: str = "active", plane: str = "horizontal", torque_limits=None,
              physics_timestep: float | None = None, frame_skip: int | None = None, hold_time: float = 1.0,
              reference: str = "measured",
              max_speed: float = 50.0, reset_noise_scale: float = 0.0,
              render_mode=None, width: int = 480, height: int = 480,
              env_id: str | None = None, config: str | None = None, plan_name: str | None = None,
              **weights) -> "TaskSpec":
        """Validate every keyword (errors name the argument and what is allowed) and make the spec.
        These are the keyword defaults of every arm and of the newest version (``weights``: the reward
        terms' weights, ``tracking_weight=10.0`` …, :data:`~.reward.REWARD_TERMS`); a domain passes its
        own values and the user's rest through."""
        arguments = {k: v for k, v in locals().items() if k not in ("cls", "robot", "env_id", "config", "plan_name",
                                                                     "weights")}
        arguments.update(weights)
        n = robot.params.n
        active = _frozen(np.asarray(active, bool))
        setpoint, q0 = joint_vector("setpoint", setpoint, n), joint_vector("q0", q0, n)
        at_most("setpoint", setpoint, MAX_ANGLE, " rad (one turn)")
        at_most("q0", q0, MAX_ANGLE, " rad (one turn)")
        # a domain's named plan is a function of the set-point and start (PPA's strokes depend on them)
        plan = validate_plan(plan(setpoint, q0) if callable(plan) else plan, active)
        arguments["plan"] = plan  # resolved: a derived spec keeps this plan whatever its set-point
        if isinstance(load, bool):
            raise ValueError(f"load must be a number or a (low, high) pair in [0, 1], found {load!r}")
        loads = load_range(load)
        scales = dict(mass_scale=_scale("mass_scale", mass_scale, n),
                      inertia_scale=_scale("inertia_scale", inertia_scale, n), friction_scale=friction_scale)
        # the load the model assumes, a fraction of the rated payload like the plant's load (LoadModel)
        nominal_load = _number("nominal_load", nominal_load, high=1.0)
        robot.plant(loads[0], plane=plane, **scales)  # validates the scales and the plane
        at_most("friction_scale", friction_scale, MAX_SCALE)
        limits = joint_vector("torque_limits", robot.torque_limits if torque_limits is None else torque_limits, n)
        if np.any(limits <= 0):
            raise ValueError(f"torque_limits must be > 0, found {limits.tolist()}")
        at_most("torque_limits", limits, MAX_TORQUE, " N·m")
        if disturbance_amplitude is not None:
            disturbance_amplitude = _number("disturbance_amplitude", disturbance_amplitude)
            at_most("disturbance_amplitude", disturbance_amplitude, MAX_TORQUE, " N·m")
        timestep, frame_skip = timing(robot.control_period, physics_timestep, frame_skip)
        if reference not in REFERENCES:
            raise ValueError(f"reference must be one of {', '.join(REFERENCES)}, found {reference!r}")
        joints = joints_of_paper_signals(active, paper_joints)
        reward = dict(weights=_reward_weights(weights), max_speed=_number("max_speed", max_speed, strict=True,
                                                                           high=MAX_SPEED_BOUND))
        noise = _number("reset_noise_scale", reset_noise_scale, high=MAX_ANGLE)
        render = dict(zip(("render_mode", "width", "height"), _render(render_mode, width, height), strict=True))
        spec = cls(robot=robot, arguments=arguments, active=active, plan=plan,
                   setpoint=_frozen(setpoint), q0=_frozen(q0), load_range=loads, nominal_load=nominal_load,
                   scales=scales, plane=plane, torque_limits=_frozen(limits),
                   disturbance_spec=disturbance, disturbance_amplitude=disturbance_amplitude, paper_joints=joints,
                   timestep=float(timestep), frame_skip=int(frame_skip), hold_time=_number("hold_time", hold_time),
                   reference_mode=reference, **reward, reset_noise_scale=noise, **render,
                   env_id=env_id, config=config, plan_name=plan_name)
        object.__setattr__(spec, "_disturbance", spec.make_disturbance(disturbance, disturbance_amplitude))
        spec.episode_steps  # noqa: B018  (refuses an episode past MAX_EPISODE_STEPS now)
        return spec

    @staticmethod
    def make(env_id: str, **kwargs) -> "TaskSpec":
        """The spec of a registered robustarms id with ``gym.make``'s keyword arguments, without MuJoCo."""
        import gymnasium as gym

        from . import check_id

        check_id(env_id)
        spec = SPEC_FACTORIES[env_id](**{**gym.spec(env_id).kwargs, **kwargs}).named(env_id)
        object.__setattr__(spec, "chosen", dict(kwargs))
        return spec

    def derive(self, **changes) -> "TaskSpec":
        """The same task with some of :meth:`build`'s keywords changed (``load``, the scales, ``disturbance``, …)."""
        unknown = sorted(set(changes) - set(self.arguments))
        if unknown:
            raise ValueError(f"derive: unknown keyword argument(s) {unknown}; valid: {', '.join(sorted(self.arguments))}")
        spec = TaskSpec.build(self.robot, **{**self.arguments, **changes}, env_id=self.env_id, config=self.config,
                              plan_name=self.plan_name)
        object.__setattr__(spec, "chosen", {**self.chosen, **changes})
        return spec

    def named(self, env_id: str | None) -> "TaskSpec":
        """This spec under the id it was made by (``gym.make`` names an env after its constructor); a copy."""
        if env_id is None or env_id == self.env_id:
            return self
        out = copy.copy(self)
        object.__setattr__(out, "env_id", env_id)
        return out

    @staticmethod
    def keywords() -> tuple[str, ...]:
        """The keyword arguments every arm takes (those of :meth:`build`, the reward weights included)."""
        skip = ("robot", "active", "plan", "env_id", "config", "plan_name", "weights")
        return tuple(p for p in inspect.signature(TaskSpec.build).parameters if p not in skip) + tuple(
            t.keyword for t in REWARD_TERMS)

    @property
    def divergence_penalty(self) -> float:
        return self.weights["divergence"]

    def __deepcopy__(self, memo):  # immutable: an env's copy shares its spec
        return self

    # --- derived, once -------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return self.robot.params.n

    @cached_property
    def plan_table(self) -> PlanTable:
        return PlanTable(self.plan, self.setpoint, self.n)

    @property
    def duration(self) -> float:
        return float(self.plan_table.end[-1] + self.hold_time)

    @property
    def dt(self) -> float:
        return self.timestep * self.frame_skip

    @cached_property
    def episode_steps(self) -> int:
        steps = math.ceil(self.duration / self.dt - 1e-9) if self.duration < 1e12 else math.inf
        if steps > MAX_EPISODE_STEPS:  # the batched env and the metrics hold whole episodes
            raise ValueError(f"hold_time={self.hold_time:g} s and the plan make an episode of {self.duration:g} s, "
                             f"{steps:g} control steps; at most {MAX_EPISODE_STEPS} are allowed")
        return int(steps)

    @cached_property
    def nominal(self) -> NominalModel:
        return NominalModel(self.robot.plant(self.nominal_load, plane=self.plane))

    @cached_property
    def layout(self) -> ObsLayout:
        return ObsLayout(self.n)

    @property
    def observation_size(self) -> int:
        return self.layout.size

    @property
    def action_size(self) -> int:
        return int(self.active.sum())

    @property
    def action_space(self) -> spaces.Box:
        """The single env's action space (a new one each call: a space holds its own sampling generator)."""
        return spaces.Box(-1.0, 1.0, (self.action_size,), dtype=np.float32)

    @property
    def observation_space(self) -> spaces.Box:
        """The single env's observation space (a new one each call)."""
        return spaces.Box(-np.inf, np.inf, (self.observation_size,), dtype=np.float64)

    @cached_property
    def final_targets(self) -> np.ndarray:
        """Where each joint should be at the end of the plan (its last phase target, else ``q0``)."""
        return _frozen(self.plan_table.final_targets(self.q0))

    # --- what the environments make from it ----------------------------------------------------
    def plant_at(self, load: float) -> ArmParams:
        """The true plant's parameters at load ``load`` (this task's scales and plane)."""
        return self.robot.plant(load, plane=self.plane, **self.scales)

    def make_physics(self, params: ArmParams) -> ArmPhysics:
        """A MuJoCo model of this robot with ``params``, this task's physics step and torque limits."""
        return ArmPhysics(self.robot.asset, params, self.timestep, self.torque_limits)

    def make_task(self, num: int) -> Task:
        """The task state of ``num`` instances of this plan, timing and reward."""
        return Task(self.plan_table, num, self.dt, self.episode_steps, self.active, self.torque_limits,
                    dict(self.weights), self.max_speed, self.reference_mode)

    def make_disturbance(self, spec=None, amplitude=None):
        """A fresh disturbance: this task's own (``spec`` None), or any ``disturbance`` value
        (``amplitude`` overrides its scale)."""
        if spec is None and self._disturbance is not None:
            return copy.deepcopy(self._disturbance)
        return make_disturbance(spec, self.n, amplitude, self.robot.paper_amplitude, self.robot.random_amplitude,
                                self.paper_joints)

    def draw_episode(self, rng, options: dict, disturbance, times: np.ndarray):
        """``(load, q0, w)`` of a new episode drawn from ``rng`` (:func:`~.task.draw_episode`) under
        reset ``options`` (``load``, ``q0``); ``w`` is ``disturbance`` at ``times``."""
        load = options.get("load")
        if load is not None and np.ndim(load) != 0:  # load_range would take a pair's low end silently
            raise ValueError(f"reset option load must be one number, this episode's load, found {load!r}; the "
                             f"env's load= keyword takes a (low, high) range to draw from")
        load = load_range(load)[0] if load is not None else None
        q0 = joint_vector("q0", self.q0 if options.get("q0") is None else options["q0"], self.n)
        at_most("q0", q0, MAX_ANGLE, " rad (one turn)")
        return draw_episode(rng, self.load_range, q0, self.reset_noise_scale, disturbance, load, self.duration, times)

    def initial_reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_ref, q̇_ref, q̈_ref) at the start of an episode at rest at ``q0``."""
        task = self.make_task(1)
        zeros = np.zeros(self.n)
        task.start(0, self.q0, self.load_range[0], np.zeros((self.episode_steps + 1, self.n)))
        task.enter_phase(0, 0, self.q0, zeros)
        return tuple(r[0] for r in task.current_reference())


# id -> the function that makes its spec from the registered keywords and the user's (``gym.make``'s):
# filled by each domain module's ``register_ids``.
SPEC_FACTORIES: dict[str, Callable[..., TaskSpec]] = {}


def task_of(env) -> TaskSpec:
    """The :class:`TaskSpec` of ``env``: a spec itself, a robustarms env (any wrappers) or a batched env."""
    if isinstance(env, TaskSpec):
        return env
    u = getattr(env, "unwrapped", env)
    spec = getattr(u, "task_spec", None)
    if not isinstance(spec, TaskSpec):
        raise ValueError(f"expected a TaskSpec or a robustarms environment, found {env!r}")
    gym_spec = getattr(u, "spec", None)
    return spec.named(getattr(gym_spec, "id", None))


def as_task(env, env_kwargs: dict | None = None) -> TaskSpec:
    """A spec from what the harness is given: a registered id with its keyword arguments (validated
    here, once), or a spec (``env_kwargs`` then derive a variant of it)."""
    if isinstance(env, TaskSpec):
        return env.derive(**env_kwargs) if env_kwargs else env
    return TaskSpec.make(env, **(env_kwargs or {}))
