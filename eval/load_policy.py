"""One resolver for every command: a policy by name (analytic) or by path (a saved SB3 model)."""

from __future__ import annotations

import os
import zipfile

import numpy as np

from robustarms.baselines import POLICIES, make_policy

KINDS = {"hinf": "analytic", "lin-brandt": "analytic", "pd": "baseline"}
SB3_ALGOS = ("PPO", "SAC", "TD3")


class LoadedPolicy:
    """A policy with SB3's ``predict`` plus the ``name`` and ``kind`` a leaderboard row needs."""

    def __init__(self, policy, name: str, kind: str):
        self.policy, self.name, self.kind = policy, name, kind

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return self.policy.predict(observation, state=state, episode_start=episode_start, deterministic=deterministic)

    def __getattr__(self, item):  # design_signals, designs, … of the analytic policies
        return getattr(self.policy, item)


def load_policy(name_or_path: str, env) -> LoadedPolicy:
    """Resolve ``hinf``, ``lin-brandt``, ``pd`` or the path of a saved SB3 model (``.zip``) for ``env``.

    A model's algorithm is read from ``algo.txt`` beside it (written by ``robustarms train``) or found by
    trying PPO, SAC and TD3. Raises ``ValueError`` — before any work starts — for an unknown name, an
    unreadable file, or a model whose observation or action space does not match the environment.
    """
    if name_or_path in POLICIES:
        return LoadedPolicy(make_policy(name_or_path, env), name_or_path, KINDS[name_or_path])
    path = str(name_or_path)
    if not (path.endswith(".zip") or os.path.sep in path or os.path.exists(path)):
        raise ValueError(f"unknown policy {name_or_path!r}; valid: {', '.join(POLICIES)}, or the path of a saved "
                         f"stable-baselines3 model (.zip)")
    if not os.path.isfile(path):
        raise ValueError(f"policy file {path!r} does not exist")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"policy file {path!r} is not a stable-baselines3 model (not a zip archive)")
    model, algo = _load_sb3(path)
    _check_spaces(model, env, path)
    meta = os.path.join(os.path.dirname(path), "kind.txt")
    kind = open(meta).read().strip() if os.path.exists(meta) else "rl"
    name = os.path.basename(os.path.dirname(os.path.abspath(path))) or algo.lower()
    return LoadedPolicy(model, name, kind)


def _load_sb3(path: str):
    try:
        import stable_baselines3 as sb3
    except ImportError as e:
        raise ValueError("loading a saved model needs the rl extra: pip install 'robustarms[rl]'") from e
    hint = os.path.join(os.path.dirname(path), "algo.txt")
    algos = [open(hint).read().strip().upper()] if os.path.exists(hint) else list(SB3_ALGOS)
    errors = []
    for algo in algos:
        cls = getattr(sb3, algo, None)
        if cls is None:
            errors.append(f"{algo}: not an SB3 algorithm")
            continue
        try:
            return cls.load(path, device="cpu"), algo
        except Exception as e:  # noqa: BLE001 - report every attempt below
            errors.append(f"{algo}: {type(e).__name__}: {e}")
    raise ValueError(f"cannot load {path!r} as a stable-baselines3 model ({'; '.join(errors)})")


def _check_spaces(model, env, path: str) -> None:
    for what, mine, theirs in (("action", env.action_space, model.action_space),
                               ("observation", env.observation_space, model.observation_space)):
        if tuple(mine.shape) != tuple(theirs.shape):
            raise ValueError(f"model {path!r} does not fit {env.spec.id if env.spec else env}: {what} shape expected "
                             f"{tuple(mine.shape)} but found {tuple(theirs.shape)}")
    if hasattr(model.action_space, "low") and not np.allclose(model.action_space.low, env.action_space.low):
        raise ValueError(f"model {path!r}: action bounds differ from the environment's")
