"""Two-joint SCARA of Lin & Brandt with an unknown load ε at the tip: the domain module (environment,
documentation, registration)."""

from __future__ import annotations

import numpy as np
from gymnasium.envs.registration import register, registry
from gymnasium.utils import EzPickle

from . import vector_entry
from .arm_env import LATEST, VERSIONS, ArmEnv
from .params import SCARA
from .plans import Phase
from .task_spec import SPEC_FACTORIES, TaskSpec

START = np.deg2rad([60.0, -30.0])
EPISODE_SECONDS = 80.0
IDS = {v: f"robustarms/SCARA-v{v}" for v in VERSIONS}
ID = IDS[LATEST]


class SCARAEnv(ArmEnv, EzPickle):
    r"""
    ## Description
    The two-joint SCARA of Lin & Brandt ("An optimal control approach to robust control of robot
    manipulators", Section V), horizontal (G = 0), converted from ounce-mass and inch to SI
    (1 oz = 0.028349523125 kg, 1 in = 0.0254 m): m1 = 13.86 oz, m2 = 3.33 oz, J1 = 62.39 oz·in²,
    J2 = 16.70 oz·in², r1 = 6.12 in, r2 = 3.22 in, l1 = 8 in, l2 = 6 in, friction b = (0.2, 0.5)
    oz·in²/s. The unknown load at the end of link 2 has m_L = 10ε oz and J_L = 60ε² oz·in², so that
    M(q) is the paper's (846 + 60ε² + 1000ε + 172 cos q2 + 960ε cos q2, …) times 1 oz·in² in kg·m².

    The task is the paper's regulation: from q = (60°, −30°) at rest to q = 0, a single phase whose
    reference steps to the target at t = 0 (``profile="step"``). The paper's law (γ = 1) is slow
    (time constant about 15 s), so an episode lasts 80 s.

    ## Action Space
    ``Box(-1, 1, (2,), float32)``, scaled by ``torque_limits`` (default 0.5, 0.2 N·m). Out-of-range
    actions are clipped; non-finite ones raise ``ValueError``.

    ## Observation Space
    ``Box(-inf, inf, (16,), float64)``: q (0:2), q̇ (2:4), q_ref (4:6), q̇_ref (6:8), q̈_ref (8:10),
    controlled mask (10:12), locked mask (12:14), phase index (14), phase progress (15); see
    ``env.unwrapped.obs_slices``.

    ## Rewards
    As for the UArm II: ``−tracking_weight·Σ e² − velocity_weight·Σ ė² − torque_weight·Σ a²`` and
    ``−divergence_penalty`` on divergence, each term in ``info``.

    ## Starting State
    At rest at ``q0`` = (60°, −30°). The load ε is drawn uniformly from ``load`` (default [0, 1]) at
    each reset, or fixed with ``reset(options={"load": ε})``; ``options={"disturbance": w}`` replaces the
    disturbance for one episode.

    ## Episode End
    Truncated after 80 s (8000 control steps of 10 ms; the environment truncates itself); terminated
    on divergence (non-finite or unstable state, or a speed above ``max_speed``).

    ## Arguments
    The SCARA's own arguments and defaults; every other keyword argument is the UArm II's
    (``load``, the scales, ``disturbance``, ``plane``, ``torque_limits``, reward weights,
    ``max_speed``, ``reset_noise_scale``, ``render_mode``; see :class:`~robustarms.envs.uarm2.UArmIIEnv`):

    | argument | default | meaning |
    |---|---|---|
    | plan | "default" | "default" (the regulation phase) or a sequence of phases |
    | duration | 80.0 | s, of the regulation phase |
    | setpoint | 0 | target of both joints (rad) |
    | q0 | (60°, −30°) | start position (rad) |
    | nominal_load | 0.5 | load assumed by ``env.unwrapped.nominal`` |
    | hold_time | 0.0 | seconds after the plan before truncation |

    ``disturbance="random"`` (the default) is bounded by 0.002 N·m per joint; ``"paper"`` is the
    Siqueira–Terra signal on joints 0 and 1 at a 0.01 N·m peak scale (Lin & Brandt have no exogenous
    disturbance). The control period is 10 ms; ``physics_timestep`` defaults to it (one RK4 step).

    ## Version History
    * v1: one RK4 step of 10 ms per control step (was ten of 1 ms; joint angles within 4e-8° of v0's
      under H∞). No TimeLimit: the env truncates itself. (Its single step phase has no quintic, and
      both joints are active: the reference and disturbance changes of the UArm II's v1 do not apply.)
    * v0: initial release (MuJoCo 4, Gymnasium 1.x; ``physics_timestep=0.001``).
    """

    robot = SCARA

    def __init__(self, plan="default", duration: float = EPISODE_SECONDS, q0=START, nominal_load: float = 0.5,
                 hold_time: float = 0.0, **kwargs):
        EzPickle.__init__(self, plan=plan, duration=duration, q0=q0, nominal_load=nominal_load, hold_time=hold_time,
                          **kwargs)
        super().__init__(self.task_spec(plan, duration, q0, nominal_load, hold_time, **kwargs))

    @classmethod
    def task_spec(cls, plan="default", duration: float = EPISODE_SECONDS, q0=START, nominal_load: float = 0.5,
                  hold_time: float = 0.0, **kwargs) -> TaskSpec:
        """The :class:`TaskSpec` of this environment with these arguments (the class's own, and
        :meth:`TaskSpec.build`'s through ``kwargs``)."""
        cls.check_keywords(kwargs, ("plan", "duration", "q0", "nominal_load", "hold_time"))
        if isinstance(plan, str):
            if plan != "default":
                raise ValueError(f"plan must be 'default' or a sequence of phases, found {plan!r}")
            plan = (Phase((0, 1), duration, profile="step"),)
        return TaskSpec.build(cls.robot, active=(True, True), plan=plan, q0=q0, nominal_load=nominal_load,
                              hold_time=hold_time, **kwargs)


def register_ids() -> None:
    """Register ``robustarms/SCARA-v<k>`` for every version (no TimeLimit: the environment truncates itself)."""
    for version, env_id in IDS.items():
        if env_id not in registry:
            SPEC_FACTORIES[env_id] = SCARAEnv.task_spec
            register(id=env_id, entry_point="robustarms.envs.scara:SCARAEnv", kwargs=dict(VERSIONS[version]),
                     vector_entry_point=vector_entry.entry_point(env_id))


__all__ = ["SCARAEnv", "ID", "IDS", "START", "EPISODE_SECONDS", "register_ids"]
