"""UArm II: the three-link planar arm of Siqueira & Terra in its seven actuation configurations.

The domain module: the configurations and their phase plans, the environment class and its
documentation, and the registration of its ids.
"""

from __future__ import annotations

import numpy as np
from gymnasium.envs.registration import register, registry
from gymnasium.utils import EzPickle

from . import vector_entry
from .arm_env import LATEST, VERSIONS, ArmEnv
from .params import UARM2
from .plans import Phase, validate_plan
from .task_spec import SPEC_FACTORIES, TaskSpec

CONFIGS = ("AAA", "AAP", "APA", "PAA", "APP", "PAP", "PPA")
SETPOINT = float(np.deg2rad(20.0))  # the paper's set-point of every joint
IDS = {v: tuple(f"robustarms/UArmII-{c}-v{v}" for c in CONFIGS) for v in VERSIONS}


def active_mask(config: str) -> np.ndarray:
    if not isinstance(config, str) or config not in CONFIGS:
        raise ValueError(f"unknown configuration {config!r}; valid: {', '.join(CONFIGS)}")
    return np.array([c == "A" for c in config])


# Paper plans (Siqueira & Terra Section 5; docs/design.md §3) and plans for the other configurations built
# by the rule of Section 3. Repositioning target of PAP's joint 2 is our choice: controlling the passive
# joint 1 through joint 2 swings joint 2 back by about twice joint 1's travel (M11/M12 ≈ 2 near the
# set-point), so joint 2 is first moved to 60° and ends that phase near its 20° set-point.
PAP_REPOSITION = np.deg2rad(60.0)


def ratchet(passive: int, driver: int, other: int, start: float, goal: float, home: float, steps: int,
            duration: float, reset: float) -> tuple[Phase, ...]:
    """Move a passive joint from ``start`` to ``goal`` in ``steps`` strokes of a driver joint, as a ratchet.

    Each stroke controls ``passive`` (``other`` locked) over ``duration``; then ``passive`` is locked
    and ``driver`` returns to ``home`` over ``reset``. Why strokes: with ``other`` locked the passive joint's
    generalised momentum p = M_pp q̇_p + M_pd q̇_d changes only by its own friction, ṗ = −f_p q̇_p, so a
    stroke of Δ ends with q̇_d = −f_p Δ / M_pd and the driver swings by about (M_pp/M_pd + f_p T/(2M_pd)) Δ.
    For PPA's base joint (M00/M02 ≈ 8.4, f0/M02 ≈ 15 s⁻¹) one 20° stroke needs a swing past 110°,
    where M02 changes sign and the arm is lost; eight 2.5° strokes swing joint 2 by about 30°.
    """
    out = []
    for i in range(1, steps + 1):
        out.append(Phase((passive,), duration, locked=(other,), target=(float(start + (goal - start) * i / steps),)))
        out.append(Phase((driver,), reset, locked=(passive, other), target=(float(home),)))
    return tuple(out)


def paper_plan(config: str, plan: str = "default", setpoint=SETPOINT, q0=0.0) -> tuple[Phase, ...]:
    """The default phase plan of a UArm II configuration (targets None → the set-point).

    ``setpoint`` and ``q0`` (rad, scalar or per joint) are used only by plans whose intermediate
    targets depend on them (PPA's strokes).
    """
    active = active_mask(config)
    sp, q0 = np.broadcast_to(np.asarray(setpoint, float), (3,)), np.broadcast_to(np.asarray(q0, float), (3,))
    if plan not in ("default", "redundant"):
        raise ValueError(f"plan must be 'default', 'redundant' or a sequence of phases, found {plan!r}")
    if plan == "redundant" and config != "APA":
        raise ValueError(f"plan='redundant' (actuation-redundant first phase) exists for APA only, not {config}")
    plans = {
        "AAA": (Phase((0, 1, 2), 4.0),),
        # Possibility 2, then 3: the passive joint is controlled together with one active joint while
        # the active joint next to it (the proximal one when there are two, as the paper's APA) stays
        # free to drive it; then the passive joint is locked and the active joints are controlled.
        "APA": (Phase((1, 2), 1.0), Phase((0, 2), 4.0, locked=(1,))),
        "AAP": (Phase((0, 2), 1.0), Phase((0, 1), 4.0, locked=(2,))),
        "PAA": (Phase((0, 2), 1.0), Phase((1, 2), 4.0, locked=(0,))),
        # Possibility 1 (one passive joint at a time, the other locked, the distal one first as in the
        # paper's PAP), then the active joint.
        "PAP": (Phase((2,), 1.0, locked=(0,)), Phase((1,), 4.0, locked=(0, 2), target=(PAP_REPOSITION,)),
                Phase((0,), 0.7, locked=(2,)), Phase((1,), 3.0, locked=(0, 2))),
        "APP": (Phase((2,), 1.0, locked=(1,)), Phase((1,), 1.0, locked=(2,)), Phase((0,), 3.0, locked=(1, 2))),
        # Possibility 1 as a ratchet (see `ratchet`): joint 1 in four strokes, joint 0 in eight, each
        # followed by joint 2 returning to 0 with both passive joints locked, then joint 2 to its set-point.
        "PPA": (ratchet(1, 2, 0, q0[1], sp[1], q0[2], 4, 0.4, 0.3) + ratchet(0, 2, 1, q0[0], sp[0], q0[2], 8, 0.3, 0.3)[:-1]
                + (Phase((2,), 1.0, locked=(0, 1)),)),
    }
    out = plans[config]
    if plan == "redundant":
        out = (Phase((1,), 1.0),) + out[1:]
    return validate_plan(out, active)


class UArmIIEnv(ArmEnv, EzPickle):
    r"""
    ## Description
    The UArm II (Siqueira & Terra, "Nonlinear H∞ control for underactuated manipulators with
    robustness tests") is a three-link planar arm with revolute joints, each with a motor and a brake.
    A configuration string such as ``"APA"`` says which joints are Active (motor on) and which are
    Passive (motor off, brake available). The arm moves in the horizontal plane (``plane="vertical"``
    adds gravity). Parameters are Table 1 of the paper (masses 0.850/0.850/0.625 kg, inertias
    0.0075/0.0075/0.0060 kg·m², links 0.203 m, centres of mass 0.096/0.096/0.077 m, viscous friction
    0.45/0.22/0.22 N·m·s/rad). A payload of mass ε·0.25 kg (a 2 cm sphere) sits at the tip; ε is the
    *load*, unknown to model-based controllers, which see only ``env.unwrapped.nominal``.

    The task is the paper's: move every joint from q(0) = 0 to the 20° set-point by following, in
    phases, fifth-degree polynomial references. A phase names the controlled joints, the locked
    joints (brakes on) and its duration. Default plans (0-based joints):

    | config | phases |
    |---|---|
    | AAA | q_c=(0,1,2) 4 s |
    | APA | q_c=(1,2) 1 s; q_c=(0,2), 1 locked, 4 s. ``plan="redundant"``: q_c=(1) 1 s; then the same |
    | AAP | q_c=(0,2) 1 s; q_c=(0,1), 2 locked, 4 s |
    | PAA | q_c=(0,2) 1 s; q_c=(1,2), 0 locked, 4 s |
    | PAP | q_c=(2), 0 locked, 1 s; joint 1 to 60°, 0 and 2 locked, 4 s; q_c=(0), 2 locked, 0.7 s; q_c=(1), 0 and 2 locked, 3 s |
    | APP | q_c=(2), 1 locked, 1 s; q_c=(1), 2 locked, 1 s; q_c=(0), 1 and 2 locked, 3 s |
    | PPA | ratchet: 4 × (q_c=(1), 0 locked, 0.4 s; q_c=(2) home, 0 and 1 locked, 0.3 s); 8 × (q_c=(0), 1 locked, 0.3 s; q_c=(2) home, 0.3 s), the last stroke's return replaced by q_c=(2), 0 and 1 locked, 1 s (8.3 s) |

    AAA, APA and PAP are the paper's. AAP and PAA follow Section 3's possibility 2 (the passive joint
    with one active joint, while the active joint next to it stays free to drive it, as in the paper's
    APA), APP and PPA possibility 1 (one passive joint at a time, the other locked, the distal one
    first as in the paper's PAP); the active joints come last. In PPA the only active joint is the
    distal one, and a passive joint's friction makes one stroke swing it far past where its coupling
    changes sign, so each passive joint moves in small strokes with joint 2 returning home between
    them (:func:`~robustarms.envs.uarm2.ratchet`). A custom plan is a sequence of :class:`~robustarms.envs.plans.Phase` or dicts.

    ## Action Space
    ``Box(-1, 1, (n_active,), float32)``: normalized torques of the active joints in joint order,
    scaled by ``torque_limits`` (default 6, 4, 2 N·m for joints 0, 1, 2). Out-of-range actions are
    clipped to [-1, 1]; a non-finite action raises ``ValueError``. Passive joints get no torque.

    ## Observation Space
    ``Box(-inf, inf, (23,), float64)``, laid out as ``env.unwrapped.obs_slices``:

    | slice | field | unit |
    |---|---|---|
    | 0:3 | q, joint positions | rad |
    | 3:6 | q̇, joint velocities | rad/s |
    | 6:9 | q_ref, reference positions | rad |
    | 9:12 | q̇_ref | rad/s |
    | 12:15 | q̈_ref | rad/s² |
    | 15:18 | controlled-joint mask | 0/1 |
    | 18:21 | locked-joint mask | 0/1 |
    | 21 | phase index | integer |
    | 22 | progress of the phase | [0, 1] |

    Each phase's reference of a controlled joint is a quintic from its measured position and
    velocity when the phase begins (after the brakes' impulse; zero initial acceleration) to rest on
    its target at the phase's end, then held: continuous in position and velocity at a phase change.
    ``reference="rest"`` starts it at rest instead (the paper's literal reading, v0). Joints outside
    the controlled set keep the last reference they had (their start position before they were first
    controlled), with zero reference velocity and acceleration.

    ## Rewards
    ``reward = reward_tracking + reward_velocity + reward_torque + reward_divergence`` with
    ``reward_tracking = −tracking_weight·Σ_c (q − q_ref)²``, ``reward_velocity =
    −velocity_weight·Σ_c (q̇ − q̇_ref)²`` over the controlled joints (rad), ``reward_torque =
    −torque_weight·Σ a²`` on the normalized action, and ``−divergence_penalty`` on divergence. Each
    term is in ``info``; the terms are the rows of ``REWARD_TERMS`` (``envs/reward.py``).

    ## Starting State
    At rest at ``q0`` (default 0), plus uniform noise of ``reset_noise_scale`` rad (default 0, so that
    episodes start on the reference as the L2-gain metric requires). The load is drawn uniformly from
    ``load`` at each reset (default [0, 1]); ``reset(options={"load": ε, "q0": q})`` fixes either, and
    ``options={"disturbance": w}`` (any ``disturbance`` value) replaces the disturbance for one episode.

    ## Episode End
    Truncated after the plan plus ``hold_time`` (1 s): ``env.unwrapped.episode_steps`` control steps
    of 5 ms (AAA 1000; APA, AAP, PAA, APP 1200; PAP 1940; PPA 1860). The environment truncates
    itself (the ids register no TimeLimit), so a plan or ``hold_time`` that keyword arguments
    lengthen runs to its end. Terminated on divergence: a non-finite
    or unstable MuJoCo state, or a joint speed above ``max_speed`` (50 rad/s); then
    ``info["diverged"]`` is True.

    ## Arguments
    ``gym.make("robustarms/UArmII-APA-v1", **kwargs)`` with keyword arguments:

    | argument | default | meaning |
    |---|---|---|
    | config | from the id | "AAA", "AAP", "APA", "PAA", "APP", "PAP" or "PPA" |
    | plan | "default" | "default", "redundant" (APA only) or a sequence of phases |
    | setpoint | 20° | target of every joint (rad; scalar or (3,)) |
    | q0 | 0 | start position (rad) |
    | load | (0.0, 1.0) | load ε, or a (low, high) range drawn at each reset |
    | nominal_load | 0.0 | load assumed by ``env.unwrapped.nominal`` |
    | mass_scale, inertia_scale, friction_scale | 1.0 | scale of the true plant's parameters (scalar or per link) |
    | disturbance | "random" | "none", "paper", "random" or a callable w(t) → (3,) N·m |
    | paper_joints | "active" | where "paper" acts: w1 on the first active joint, w3 on the last (with one active joint, w1 alone); "ends": joints 0 and 2 whatever they are (v0). "random" acts on every joint (external pushes) |
    | disturbance_amplitude | None | N·m; "paper" defaults to the paper's 0.5, "random" to a 0.1 bound per joint |
    | plane | "horizontal" | "vertical" adds gravity (Appendix A's G(q)) |
    | torque_limits | (6, 4, 2) | N·m at action ±1 |
    | physics_timestep | None | physics step (s); None: one RK4 step per control period (5 ms); 0.001 is v0's |
    | frame_skip | None | physics steps per control step (control period = frame_skip × physics_timestep; None: from the 5 ms control period) |
    | reference | "measured" | where each phase's quintic starts: "measured" (position and velocity) or "rest" (v0) |
    | hold_time | 1.0 | seconds after the plan before truncation |
    | tracking_weight, velocity_weight, torque_weight | 10, 0.1, 0.01 | reward weights |
    | divergence_penalty, max_speed | 100, 50 rad/s | divergence handling |
    | reset_noise_scale | 0.0 | start-position noise (rad) |
    | render_mode, width, height | None, 480, 480 | "rgb_array" or "human" |

    ``info`` holds ``time, phase, load, disturbance`` (the exogenous torque applied this step, N·m,
    per joint), ``torque`` (motor torques), ``tracking_error`` (q − q_ref on controlled joints, rad),
    ``controlled``, ``locked``, ``diverged`` and the reward terms.

    ## Version History
    * v1: references start at the measured position and velocity of each phase's joints; the paper's
      disturbance acts on the active joints; one RK4 step of 5 ms per control step (was five of 1 ms;
      joint angles within 0.002° of 1 ms steps under H∞). No TimeLimit: the env truncates itself.
    * v0: initial release (MuJoCo 4, Gymnasium 1.x): rest-start references, the paper's disturbance on
      joints 0 and 2, 1 ms RK4 (``reference="rest", paper_joints="ends", physics_timestep=0.001``).
    """

    robot = UARM2

    def __init__(self, config: str = "AAA", plan="default", setpoint=SETPOINT, **kwargs):
        EzPickle.__init__(self, config=config, plan=plan, setpoint=setpoint, **kwargs)
        super().__init__(self.task_spec(config, plan, setpoint, **kwargs))

    @classmethod
    def task_spec(cls, config: str = "AAA", plan="default", setpoint=SETPOINT, **kwargs) -> TaskSpec:
        """The :class:`TaskSpec` of this environment with these arguments (the class's own, and
        :meth:`TaskSpec.build`'s through ``kwargs``)."""
        cls.check_keywords(kwargs, ("config", "plan", "setpoint"))
        active = active_mask(config)
        named = (lambda sp, q0: paper_plan(config, plan, sp, q0)) if isinstance(plan, str) else plan
        return TaskSpec.build(cls.robot, active=active, plan=named, setpoint=setpoint, config=config,
                              plan_name=plan if isinstance(plan, str) else None, **kwargs)


def register_ids() -> None:
    """Register ``robustarms/UArmII-<config>-v<k>`` for every configuration and version. No TimeLimit:
    the environment truncates itself at the end of its plan, however keyword arguments lengthen it."""
    for version, ids in IDS.items():
        for config, env_id in zip(CONFIGS, ids, strict=True):
            if env_id not in registry:
                SPEC_FACTORIES[env_id] = registered_spec
                register(id=env_id, entry_point="robustarms.envs.uarm2:make_registered",
                         vector_entry_point=vector_entry.entry_point(env_id),
                         kwargs={"id_config": config, **VERSIONS[version]})


def _registered_config(id_config: str, config: str | None) -> str:
    """The id fixes the configuration, so a ``config`` keyword that contradicts it
    (``gym.make("robustarms/UArmII-AAA-v1", config="PAP")``, which would run PAP under the AAA id) is
    refused; an unknown one is refused by :func:`active_mask`, with the valid configurations."""
    if config is not None and config in CONFIGS and config != id_config:
        raise ValueError(f"config={config!r} contradicts the id, whose configuration is {id_config}; "
                         f"make robustarms/UArmII-{config}-v{LATEST} instead")
    return id_config if config is None else config


def make_registered(id_config: str, config: str | None = None, **kwargs) -> "UArmIIEnv":
    """The registered ids' entry point (see :func:`_registered_config`)."""
    return UArmIIEnv(_registered_config(id_config, config), **kwargs)


def registered_spec(id_config: str, config: str | None = None, **kwargs) -> TaskSpec:
    """The registered ids' :class:`TaskSpec` (what :func:`make_registered` runs)."""
    return UArmIIEnv.task_spec(_registered_config(id_config, config), **kwargs)


LATEST_IDS = IDS[LATEST]


__all__ = ["UArmIIEnv", "CONFIGS", "IDS", "LATEST_IDS", "SETPOINT", "active_mask", "paper_plan", "ratchet", "register_ids"]
