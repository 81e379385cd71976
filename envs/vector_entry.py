"""Gymnasium's vector entry point of every robustarms id: ``gym.make_vec(id, num_envs=N)`` returns a
:class:`~robustarms.envs.batched.BatchedArmEnv` (one MuJoCo rollout for all N instances) instead of a
``SyncVectorEnv`` of N single envs; ``vectorization_mode="sync"`` or ``"async"`` still builds those.

Each id registers ``vector_entry_point="robustarms.envs.vector_entry:<name of the id>"`` (a string, so
that the spec stays JSON-serialisable, which a callable would not be). Gymnasium calls the entry
with ``num_envs`` and the spec's keyword arguments merged with the user's; the spec's own values
are dropped again here, so that the batched env records only what the user chose (``gym.make``
adds them back for every instance).
"""

from __future__ import annotations

from functools import partial

from gymnasium.envs.registration import registry

NAMESPACE = "robustarms/"


def entry_point(env_id: str) -> str:
    """The ``vector_entry_point`` string registered for ``env_id``."""
    return f"{__name__}:{env_id.removeprefix(NAMESPACE)}"


def make_vector(env_id: str, num_envs: int, **kwargs):
    """``BatchedArmEnv(env_id, num_envs, **kwargs)`` with the registered defaults of ``env_id`` left out."""
    from .batched import BatchedArmEnv

    registered = registry[env_id].kwargs
    chosen = {k: v for k, v in kwargs.items() if k not in registered or not _same(registered[k], v)}
    return BatchedArmEnv(env_id, num_envs, **chosen)


def _same(a, b) -> bool:
    try:
        return bool(a == b)
    except (TypeError, ValueError):  # arrays: an elementwise comparison has no single truth value
        return a is b


def __getattr__(name: str):
    """``load_env_creator`` looks the id's name up as an attribute of this module (PEP 562)."""
    env_id = NAMESPACE + name
    if env_id not in registry or registry[env_id].vector_entry_point != entry_point(env_id):
        raise AttributeError(f"module {__name__!r} has no vector entry for {name!r}: not a registered robustarms id")
    return partial(make_vector, env_id)
