"""Evaluation: metrics, the L2-gain search, the robustness suite, compare, the leaderboard, plots."""

from .load_policy import LoadedPolicy, load_policy

__all__ = ["load_policy", "LoadedPolicy"]
