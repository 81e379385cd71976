"""Analytic controllers: Chen's nonlinear H∞ (fully and underactuated), Lin–Brandt's robust LQR and a
computed-torque PD, registered by name (:mod:`.registry`), tuned per robot from data (:mod:`.tuning`)."""

from .adaptive import AdaptivePolicy
from .hinf_design import hinf_design, hinf_integral_design
from .lin_brandt import PAPER_P, lin_brandt_design
from .policies import HInfIntegralPolicy, HInfPolicy, LinBrandtPolicy, PDPolicy, PhasePolicy, PIDPolicy
from .registry import KINDS, PolicyEntry, make_policy, policy_entry, policy_names, register_policy, unregister_policy
from .residual import ResidualPolicy
from .tuning import DEFAULT_WEIGHTS, PAPER_WEIGHTS, TUNABLE, TUNED, tuned_kwargs, tuned_name
from .underactuated import PhaseStructure, active_torques

register_policy("hinf", HInfPolicy, "analytic")
register_policy("lin-brandt", LinBrandtPolicy, "analytic")
register_policy("pd", PDPolicy, "baseline")
register_policy("pid", PIDPolicy, "baseline")
register_policy("hinf-i", HInfIntegralPolicy, "analytic")
register_policy("adaptive", AdaptivePolicy, "baseline")


class Tuned:
    """The factory of ``<law>-tuned``: the law with the gains ``robustarms tune`` stored for the env's id."""

    def __init__(self, law: str):
        self.law = law

    def from_env(self, env, **kwargs):
        return policy_entry(self.law).factory.from_env(env, **{**tuned_kwargs(self.law, env), **kwargs})

    def defined_on(self, task) -> bool:
        return task.env_id in TUNED.get(tuned_name(self.law), {})


for _law in TUNABLE:
    _tuned = Tuned(_law)
    register_policy(tuned_name(_law), _tuned, policy_entry(_law).kind, residual_base=False, defined_on=_tuned.defined_on)

__all__ = ["hinf_design", "lin_brandt_design", "PAPER_P", "make_policy", "register_policy", "unregister_policy",
           "policy_names", "policy_entry", "PolicyEntry", "KINDS", "HInfPolicy", "LinBrandtPolicy", "PDPolicy",
           "PIDPolicy", "HInfIntegralPolicy", "AdaptivePolicy", "hinf_integral_design", "PhasePolicy", "ResidualPolicy",
           "PhaseStructure", "active_torques", "PAPER_WEIGHTS", "DEFAULT_WEIGHTS"]
