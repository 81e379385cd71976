"""Per-robot tuning of the analytic policies, as data: looked up by robot and configuration.

A policy class holds the law; what a robot or configuration needs (the H∞ weights of each phase,
Lin–Brandt's uncertainty bound, state weight and design load) lives here, keyed by
``(robot name, configuration)`` (the configuration is None for robots that have one). Adding a
robot is a line per table, not a branch in a policy.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass

import numpy as np

from robustarms.envs.task_spec import task_of

from .lin_brandt import PAPER_P

# (γ, Q1, Q2, R) per phase, each a multiple of the identity (Siqueira & Terra Section 5; docs/design.md §5).
# PAP's repositioning phase has no weights in the paper; it uses those of the same joint's last phase.
PAPER_WEIGHTS = {
    "AAA": [(3.0, 1.0, 2.0, 5.0)],
    "APA": [(4.0, 1.0, 4.0, 5.0), (4.5, 1.0, 4.0, 5.0)],
    "PAP": [(5.0, 0.8, 1.5, 5.0), (3.0, 1.0, 2.2, 5.0), (5.0, 0.5, 3.0, 5.0), (3.0, 1.0, 2.2, 5.0)],
}
# The SCARA is about ten times lighter than the UArm II (smallest eigenvalue of M ≈ 1.5e-3 kg·m²):
# with AAA's R = 5 the loop ż1 = −M⁻¹R⁻¹z1 is too fast for the 10 ms control period and chatters at
# the torque limit, 20° short. R = 50 (and γ = 10, keeping γ²/R ≈ 2 as in AAA) regulates from (60°, −30°)
# to 0.01° within 20 s for ε = 0 and 1 with torques below 0.05 N·m.
SCARA_WEIGHTS = [(10.0, 1.0, 2.0, 50.0)]
# For configurations the paper does not cover (AAP, PAA, APP, PPA). APA's weights (4, 1, 4, 5) left
# PAA 1.2° and APP 4.3° short of the set-point; with R = 1 and Q2 = 8 they end within 0.07° and 0.26°.
DEFAULT_WEIGHTS = (4.0, 1.0, 8.0, 1.0)

# APA's actuation-redundant plan (plan="redundant", the paper's case 2) with the paper's case-2 weights
# [(4, 1, 4, 5), (4.5, 1, 4, 5)] ends 6.96° off under the paper's disturbance with z = 0 (joint 3 swinging
# 514°) and 9.70° off with the null space damped (joint 2 braked short: the soft loop lets the disturbance push it 12.7°);
# with DEFAULT_WEIGHTS on the redundant phase it ends 0.037° off, no joint travelling more than 59°.

# keyed by (robot, configuration) or (robot, configuration, named plan); the longer key wins
HINF_WEIGHTS = {("UArmII", c): w for c, w in PAPER_WEIGHTS.items()} | {
    ("SCARA", None): SCARA_WEIGHTS,
    ("UArmII", "APA", "redundant"): [DEFAULT_WEIGHTS, (4.5, 1.0, 4.0, 5.0)],
}


@dataclass(frozen=True)
class LinBrandtTuning:
    """``P``: the uncertainty bound (None: computed from the model for each phase); ``omega``: the
    state weight's bandwidth (None: the paper's W = I); ``design_load``: the load of M_o, N_o (None:
    the environment's nominal load)."""

    P: np.ndarray | None
    omega: float | None
    design_load: float | None


# On the SCARA, the paper's P, W = I and M_o at ε = 1. On the UArm II P is computed, and W = I would
# make the position gain 1 s⁻², far too slow for 1–4 s phases (1.7–33° left at the end): ω = 10 rad/s.
LIN_BRANDT = {
    "UArmII": LinBrandtTuning(P=None, omega=10.0, design_load=None),
    "SCARA": LinBrandtTuning(P=PAPER_P, omega=None, design_load=1.0),
}


def tuning_key(task) -> tuple[str, str | None]:
    """``(robot name, configuration or None)`` of a robustarms task."""
    return task.robot.name, getattr(task, "config", None)


def hinf_weights(task) -> list:
    """Default (γ, Q1, Q2, R) of every phase: the table's entry for the environment's named plan, else
    for its configuration, when it has one per phase of the plan; else ``DEFAULT_WEIGHTS`` for each
    phase (custom plans, unlisted configs)."""
    n_phases = len(task.plan)
    key = tuning_key(task)
    listed = HINF_WEIGHTS.get(key + (getattr(task, "plan_name", None),), HINF_WEIGHTS.get(key))
    return list(listed) if listed is not None and len(listed) == n_phases else [DEFAULT_WEIGHTS] * n_phases


def lin_brandt_tuning(task) -> LinBrandtTuning:
    name = task.robot.name
    if name not in LIN_BRANDT:
        raise ValueError(f"no Lin–Brandt tuning for the robot {name!r}; add it to LIN_BRANDT (known: {', '.join(LIN_BRANDT)})")
    return LIN_BRANDT[name]


# rad/s: the closed-loop pole of the laws with integral action (PID: a triple pole at −ω; H∞ with integral
# action: a double pole at −ω on z1 = 0 and z1 decaying at ω). ω = 20 rad/s on the UArm II: its 5 ms control
# period is 1/10 of 1/ω (10 episodes, seed 0: PID success 1.0 on all seven configurations). On the SCARA the
# step starts 60° and 30° off with the torques saturated for about a second: the PID at ω = 20 ends within
# 0.001° (anti-windup on), the integral H∞ at 20 limit-cycles at the limits on 4 seeds of 10 (the C z1 term
# at a large z1); at 10 it ends within 0.006° on all 10 (15: 1 of 10 diverges). Keyed by (robot,
# configuration); (robot, None) is the robot's default.
PID_OMEGA = {("UArmII", None): 20.0, ("SCARA", None): 20.0}
HINF_I_OMEGA = {("UArmII", None): 20.0, ("SCARA", None): 10.0}


def _omega(table: dict, table_name: str, task) -> float:
    name, config = tuning_key(task)
    for key in ((name, config), (name, None)):
        if key in table:
            return table[key]
    raise ValueError(f"no entry for the robot {name!r} in {table_name}; add one "
                     f"(known: {', '.join(sorted({k[0] for k in table}))})")


def pid_omega(task) -> float:
    """The PID's pole ω (rad/s) on this environment (:data:`PID_OMEGA`)."""
    return _omega(PID_OMEGA, "PID_OMEGA", task)


def hinf_i_omega(task) -> float:
    """The integral H∞ law's pole ω (rad/s) on this environment (:data:`HINF_I_OMEGA`)."""
    return _omega(HINF_I_OMEGA, "HINF_I_OMEGA", task)


def hinf_i_weights(task, omega: float | None = None) -> list:
    """(γ, Q1, Q2, Q3, R) of every phase of the integral H∞ law by pole placement at ω: on z1 = 0 the integral
    obeys Q1 p² + S2 p + Q3 = 0 with S2² = Q2² + 2 Q1 Q3,
    a double pole at −ω for Q1 = 1, Q2 = √2 ω, Q3 = ω² (ω: :data:`HINF_I_OMEGA`); z1 decays as M_cc⁻¹R⁻¹,
    at ω at the start for the matrix R = (ω M0)⁻¹, M0 the nominal M_cc at q0; γ = 2 √λmax(R) (R < γ²I).

    Why a matrix: with a scalar R = 1 / (ω m̄) (m̄ the mean eigenvalue of M0) the AAA's lightest direction
    (eigenvalues of M0 from 0.0027 to 0.32 kg·m²) decays ~10× faster than ω, chatters at the 5 ms period with the torques
    saturated, and the plan ends 0.85° off (success 0.7); with the matrix R every direction decays at ω."""
    w = hinf_i_omega(task) if omega is None else float(omega)
    u = task
    q0 = np.atleast_2d(np.asarray(u.q0, float))
    out = []
    for ph in u.plan:
        free = [j for j in range(u.n) if j not in ph.locked]
        M = u.nominal.dynamics(q0, np.zeros_like(q0), free)[0][0]
        pos = [free.index(j) for j in ph.controlled]
        R = np.linalg.inv(w * M[np.ix_(pos, pos)])
        R = 0.5 * (R + R.T)
        out.append((2.0 * float(np.sqrt(np.linalg.eigvalsh(R).max())), 1.0, np.sqrt(2.0) * w, w**2, R))
    return out


@dataclass(frozen=True)
class AdaptiveTuning:
    """``omega``: Λ = κ (rad/s) of the Slotine–Li law; ``rate``: Γ = diag(rate) for (m_L, J_L)."""

    omega: float
    rate: tuple


ADAPTIVE = {
    ("UArmII", None): AdaptiveTuning(omega=20.0, rate=(5.0, 5.0)),
    ("SCARA", None): AdaptiveTuning(omega=10.0, rate=(5.0, 5.0)),
}


def adaptive_tuning(task) -> AdaptiveTuning:
    return _omega(ADAPTIVE, "ADAPTIVE", task)


# Gains found by `robustarms tune` (robustarms.eval.tune) on training seeds within a stated budget of
# episodes: {"pid-tuned": {env_id: {"key": "omega", "value": …, "budget_episodes": …, …}}, …}. Each tuned
# law is its own policy (``<law>-tuned``), scored on the leaderboard's seeds like every other row.
TUNED_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tuned.json")
TUNABLE = ("pid", "hinf-i", "adaptive")


def read_tuned(path: str) -> dict:
    """The tuning data in ``path``, checked: one object per tuned policy, one entry per id with key and value."""
    with open(path, encoding="utf-8") as f:
        try:
            data = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected an object of tuned policies, found {type(data).__name__}")
    for name, by_id in data.items():
        if not isinstance(by_id, dict) or not all(isinstance(v, dict) and {"key", "value"} <= set(v) for v in by_id.values()):
            raise ValueError(f"{path}: {name!r} must map env ids to objects with 'key' and 'value'")
    return data


TUNED = read_tuned(TUNED_PATH) if os.path.exists(TUNED_PATH) else {}


def tuned_name(law: str) -> str:
    return f"{law}-tuned"


def tuned_kwargs(law: str, env) -> dict:
    """The keyword arguments ``robustarms tune`` found for ``law`` on ``env``'s id (a spec made from an id,
    or an env made by ``gym.make``)."""
    env_id = task_of(env).env_id
    entries = TUNED.get(tuned_name(law), {})
    if env_id not in entries:
        raise ValueError(f"{tuned_name(law)}: no tuned gains for {env_id!r} (tuned: {', '.join(sorted(entries)) or 'none'}); "
                         f"run `robustarms tune --env ID --policy {law}`")
    entry = entries[env_id]
    return {entry["key"]: float(entry["value"])}
