"""Evaluation: metrics, the L2-gain search, the robustness suite, compare, the leaderboard, plots."""

import robustarms.environment as _environment

__all__ = ["load_policy", "LoadedPolicy"]

# Where a core dependency is missing only the commands' parsers (eval/commands.py: the standard library) can
# be imported from here, so that ``robustarms --help`` works; the names below then say what is missing.
if not _environment.missing_core():
    from .load_policy import LoadedPolicy, load_policy
else:
    def __getattr__(name):
        if name in __all__:
            _environment.require_core()
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
