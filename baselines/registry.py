"""One registry of policies by name: every list of names in the package derives from it.

The command line's choices, :func:`make_policy`, ``load_policy``, the default policies of
``compare`` and of the leaderboard, and the bases ``train --residual`` accepts are all read from
here. Adding a controller is one class with ``from_env(env, **kwargs)`` and ``predict`` (SB3's
signature) and one :func:`register_policy` line.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from robustarms.envs.task_spec import as_task, task_of

KINDS = ("analytic", "baseline")


@dataclass(frozen=True)
class PolicyEntry:
    """A registered policy.

    Attributes
    ----------
    name : str
        Its name on the command line and in result tables.
    factory : callable
        A class (or function) with ``from_env(env, **kwargs)`` building the policy for an environment.
    kind : {"analytic", "baseline"}
        The ``kind`` column of its result rows.
    default : bool
        Whether ``compare`` and ``leaderboard`` run it when no policies are named.
    residual_base : bool
        Whether an agent may be trained as a residual over it (``train --residual NAME``).
    defined_on : callable, optional
        ``defined_on(task)``: whether it exists for that task (a
        :class:`~robustarms.envs.task_spec.TaskSpec`; a tuned law, only on the ids it was tuned on);
        None: every task. The default lists of ``compare`` and ``leaderboard`` leave it out elsewhere.
    """

    name: str
    factory: Callable
    kind: str
    default: bool = True
    residual_base: bool = True
    defined_on: Callable | None = None


_REGISTRY: dict[str, PolicyEntry] = {}


def register_policy(name: str, factory, kind: str, *, default: bool = True, residual_base: bool = True,
                    replace: bool = False, defined_on: Callable | None = None) -> PolicyEntry:
    """Add a policy under ``name``; ``replace=True`` to redefine an existing one."""
    if not isinstance(name, str) or not name or any(c in name for c in ",/\\") or not name.isprintable():
        raise ValueError(f"policy name must be a non-empty printable string without ',', '/' or '\\', found {name!r}")
    if kind not in KINDS:
        raise ValueError(f"policy kind must be one of {', '.join(KINDS)}, found {kind!r}")
    if not callable(getattr(factory, "from_env", None)):
        raise ValueError(f"policy {name!r}: the factory must have from_env(env, **kwargs), found {factory!r}")
    if name in _REGISTRY and not replace:
        raise ValueError(f"a policy named {name!r} is registered already; pass replace=True to redefine it")
    entry = PolicyEntry(name, factory, kind, bool(default), bool(residual_base), defined_on)
    _REGISTRY[name] = entry
    return entry


def unregister_policy(name: str) -> None:
    _REGISTRY.pop(name, None)


def policy_names(*, default: bool | None = None, residual_base: bool | None = None,
                 env_id=None) -> tuple[str, ...]:
    """Registered names in registration order, optionally only the default ones or residual bases, or
    those defined on ``env_id`` (an id, or its :class:`~robustarms.envs.task_spec.TaskSpec`)."""
    task = None if env_id is None else as_task(env_id)
    return tuple(e.name for e in _REGISTRY.values()
                 if (default is None or e.default == default) and (residual_base is None or e.residual_base == residual_base)
                 and (task is None or e.defined_on is None or e.defined_on(task)))


def policy_entry(name: str) -> PolicyEntry:
    if name not in _REGISTRY:
        raise ValueError(f"unknown policy {name!r}; valid: {', '.join(_REGISTRY)}")
    return _REGISTRY[name]


def make_policy(name: str, env, **kwargs):
    """The registered policy ``name`` built for ``env`` (a :class:`~robustarms.envs.task_spec.TaskSpec`, or a
    robustarms environment, wrapped or not)."""
    entry = policy_entry(name)
    try:
        task = task_of(env)
    except ValueError:
        u = getattr(env, "unwrapped", env)
        raise ValueError(f"policy {name!r} needs a robustarms environment (robustarms/…), found {type(u).__name__}") from None
    return entry.factory.from_env(task, **kwargs)


def refuse_non_finite(observation, who: str) -> None:
    """Every policy's ``predict`` refuses a NaN or inf observation, naming where it is: a law's torques
    would be NaN (NaN survives a clip) and a network acts on it silently (or torch fails obscurely)."""
    if not np.isfinite(observation).all():
        bad = np.argwhere(~np.isfinite(np.asarray(observation, float)))[0].tolist()
        raise ValueError(f"predict: the observation holds a non-finite value at index {bad}; {who} cannot act on it")
