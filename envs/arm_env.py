"""The environment shared by every arm: Gymnasium's API and rendering over a :class:`~.task_spec.TaskSpec`.

Domain modules (``uarm2.py``, ``scara.py``) declare their robot, their own arguments and default
plan, document the environment and register its ids; the keyword defaults and their validation
are :meth:`TaskSpec.build`'s; this module runs the spec. The task logic
(references, observation, reward, episode draws) is :mod:`.task`, shared with the batched env; the
simulation is :mod:`.physics`.
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
from gymnasium.error import ResetNeeded

from robustarms.environment import check_rendering

from .observation import OBS_FIELDS, ObsLayout  # noqa: F401  (re-exported: robustarms.envs.arm_env.ObsLayout)
from .params import Robot
from .task_spec import TaskSpec

# What each version of the ids changed, as the keyword arguments that bring the older behaviour back:
# every id `robustarms/<robot>-v<k>` is its class with VERSIONS[k] (the class defaults are the newest).
VERSIONS = {
    0: dict(reference="rest", paper_joints="ends", physics_timestep=0.001),
    1: {},
}
LATEST = max(VERSIONS)

RESET_OPTIONS = ("load", "q0", "disturbance")
# The spec's fields an env exposes as its own attributes (env.unwrapped.<name>), as before the spec existed.
SPEC_ATTRIBUTES = ("n", "active", "setpoint", "q0", "plan", "plan_table", "load_range", "scales", "plane", "nominal",
                   "nominal_load", "torque_limits", "frame_skip", "dt", "reference_mode", "paper_joints", "weights",
                   "divergence_penalty", "max_speed", "reset_noise_scale", "duration", "episode_steps", "layout",
                   "final_targets", "render_mode", "width", "height", "config", "plan_name")


_RUN = np.ones(1, bool)  # the single env's one instance always runs (read-only)


class ArmEnv(gym.Env):
    """Phase-planned tracking on a planar arm in MuJoCo. See the domain classes for documentation.

    The keyword defaults below are every arm's, and the newest version's; a domain class names only
    the arguments it adds or whose default differs and passes the rest through ``**kwargs``, and older
    versions of an id are these classes with the keywords of their time (see ``VERSIONS`` in the
    domain modules).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    robot: Robot  # set by each domain class

    def __init__(self, task: TaskSpec):
        self.task_spec = task
        for name in SPEC_ATTRIBUTES:  # what policies and wrappers read as env.unwrapped.<name>
            setattr(self, name, getattr(task, name))
        self.obs_slices = self.layout.slices
        self.disturbance = task.make_disturbance()
        self.physics = task.make_physics(task.plant_at(self.load_range[0]))
        self.action_space, self.observation_space = task.action_space, task.observation_space
        self.task = task.make_task(1)
        check_rendering(self.render_mode)  # an unknown MUJOCO_GL, or a window without a display: refused now
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self._renderer = None
        self._ended = False  # set by a terminated or truncated step, cleared by reset()
        self._start_episode(self.q0, self.load_range[0], np.zeros((self.episode_steps + 1, self.n)))

    @classmethod
    def check_keywords(cls, kwargs: dict, own: tuple = ()) -> None:
        """Refuse keyword arguments neither the shared :meth:`TaskSpec.build` nor the domain (``own``)
        takes, naming them and the valid ones (instead of Python's TypeError from deep inside ``gym.make``)."""
        base = TaskSpec.keywords()
        unknown = sorted(k for k in kwargs if k not in base and k not in own)
        if unknown:
            raise ValueError(f"unknown keyword argument{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
                             f"for {cls.__name__}; valid: {', '.join(sorted(set(base) | set(own)))}")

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
        self.plant_params = self.task_spec.plant_at(load)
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
        dist = self.task_spec.make_disturbance(options["disturbance"]) if "disturbance" in options else None
        load, q0, w = self.task_spec.draw_episode(self.np_random, options, self.disturbance if dist is None else dist,
                                                  self.task.times)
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
