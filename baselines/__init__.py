"""Analytic controllers: Chen's nonlinear H∞ (fully and underactuated), Lin–Brandt's robust LQR and a
computed-torque PD, registered by name (:mod:`.registry`), tuned per robot from data (:mod:`.tuning`)."""

from .hinf_design import hinf_design
from .lin_brandt import PAPER_P, lin_brandt_design
from .policies import HInfPolicy, LinBrandtPolicy, PDPolicy, PhasePolicy
from .registry import KINDS, PolicyEntry, make_policy, policy_entry, policy_names, register_policy, unregister_policy
from .residual import ResidualPolicy
from .tuning import DEFAULT_WEIGHTS, PAPER_WEIGHTS
from .underactuated import PhaseStructure, active_torques

register_policy("hinf", HInfPolicy, "analytic")
register_policy("lin-brandt", LinBrandtPolicy, "analytic")
register_policy("pd", PDPolicy, "baseline")

__all__ = ["hinf_design", "lin_brandt_design", "PAPER_P", "make_policy", "register_policy", "unregister_policy",
           "policy_names", "policy_entry", "PolicyEntry", "KINDS", "HInfPolicy", "LinBrandtPolicy", "PDPolicy",
           "PhasePolicy", "ResidualPolicy", "PhaseStructure", "active_torques", "PAPER_WEIGHTS", "DEFAULT_WEIGHTS"]
