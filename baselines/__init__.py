"""Analytic controllers: Chen's nonlinear H∞ (fully and underactuated), Lin–Brandt's robust LQR and a
computed-torque PD."""

from .hinf_design import hinf_design
from .lin_brandt import PAPER_P, lin_brandt_design
from .policies import DEFAULT_WEIGHTS, PAPER_WEIGHTS, HInfPolicy, LinBrandtPolicy, PDPolicy, PhasePolicy
from .underactuated import PhaseStructure, active_torques

POLICIES = {"hinf": HInfPolicy, "lin-brandt": LinBrandtPolicy, "pd": PDPolicy}


def make_policy(name: str, env, **kwargs):
    """An analytic policy by name, built from ``env`` (see ``POLICIES``)."""
    if name not in POLICIES:
        raise ValueError(f"unknown policy {name!r}; valid: {', '.join(POLICIES)}")
    return POLICIES[name].from_env(env, **kwargs)


__all__ = ["hinf_design", "lin_brandt_design", "PAPER_P", "make_policy", "POLICIES", "HInfPolicy", "LinBrandtPolicy",
           "PDPolicy", "PhasePolicy", "PhaseStructure", "active_torques", "PAPER_WEIGHTS", "DEFAULT_WEIGHTS"]
