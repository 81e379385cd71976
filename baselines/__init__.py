"""Analytic controllers: Chen's nonlinear H∞ (fully and underactuated) and a computed-torque PD.

Lin–Brandt's robust LQR is still to come (issue 3).
"""

from .hinf_design import hinf_design
from .policies import DEFAULT_WEIGHTS, PAPER_WEIGHTS, HInfPolicy, PDPolicy, PhasePolicy
from .underactuated import PhaseStructure, active_torques

POLICIES = {"hinf": HInfPolicy, "pd": PDPolicy}


def make_policy(name: str, env, **kwargs):
    """An analytic policy by name, built from ``env`` (see ``POLICIES``)."""
    if name not in POLICIES:
        raise ValueError(f"unknown policy {name!r}; valid: {', '.join(POLICIES)}")
    return POLICIES[name].from_env(env, **kwargs)


__all__ = ["hinf_design", "make_policy", "POLICIES", "HInfPolicy", "PDPolicy", "PhasePolicy", "PhaseStructure",
           "active_torques", "PAPER_WEIGHTS", "DEFAULT_WEIGHTS"]
