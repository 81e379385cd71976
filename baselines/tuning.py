"""Per-robot tuning of the analytic policies, as data: looked up by robot and configuration.

A policy class holds the law; what a robot or configuration needs (the H∞ weights of each phase,
Lin–Brandt's uncertainty bound, state weight and design load) lives here, keyed by
``(robot name, configuration)`` (the configuration is None for robots that have one). Adding a
robot is a line per table, not a branch in a policy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
# (4, 1, 4, 5) ends 6.96° off under the paper's disturbance with z = 0 (joint 3 swinging 514°) and 9.70° off
# with the null space damped (joint 2 braked short: the soft loop lets the disturbance push it 12.7°);
# with DEFAULT_WEIGHTS on the redundant phase it ends 0.037° off, no joint travelling more than 59°.
PAPER_WEIGHTS_APA_REDUNDANT = [(4.0, 1.0, 4.0, 5.0), (4.5, 1.0, 4.0, 5.0)]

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


def tuning_key(unwrapped) -> tuple[str, str | None]:
    """``(robot name, configuration or None)`` of an unwrapped robustarms environment."""
    return unwrapped.robot.name, getattr(unwrapped, "config", None)


def hinf_weights(unwrapped) -> list:
    """Default (γ, Q1, Q2, R) of every phase: the table's entry for the environment's named plan, else
    for its configuration, when it has one per phase of the plan; else ``DEFAULT_WEIGHTS`` for each
    phase (custom plans, unlisted configs)."""
    n_phases = len(unwrapped.plan)
    key = tuning_key(unwrapped)
    listed = HINF_WEIGHTS.get(key + (getattr(unwrapped, "plan_name", None),), HINF_WEIGHTS.get(key))
    return list(listed) if listed is not None and len(listed) == n_phases else [DEFAULT_WEIGHTS] * n_phases


def lin_brandt_tuning(unwrapped) -> LinBrandtTuning:
    name = unwrapped.robot.name
    if name not in LIN_BRANDT:
        raise ValueError(f"no Lin–Brandt tuning for the robot {name!r}; add it to LIN_BRANDT (known: {', '.join(LIN_BRANDT)})")
    return LIN_BRANDT[name]
