"""Residual RL over an analytic policy: a = clip(a_base(obs) + scale · a_learned, −1, 1).

The learned part is bounded by ``scale`` (a fraction of the torque limits), so the agent can only
correct the analytic law, never replace it. :class:`ResidualWrapper` makes the training environment
(the agent's action is the residual); :class:`ResidualPolicy` is the same composition for evaluation.
With ``base=None`` the same pair is a plain agent whose action range is ``scale`` of the torque
limits (``action_scale`` in the hyperparameters): the arms need a few per cent of their limits,
and an agent exploring over the full range mostly learns to shake the arm.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

DEFAULT_SCALE = 0.2


def _check_scale(scale: float) -> float:
    scale = float(scale)
    if not (np.isfinite(scale) and 0 < scale <= 2):
        raise ValueError(f"residual scale must be in (0, 2] (a fraction of the torque limits), found {scale!r}")
    return scale


class ResidualWrapper(gym.Wrapper):
    """Training environment whose action is a residual on top of ``base`` (an analytic policy, or
    None: zero)."""

    def __init__(self, env, base, scale: float = DEFAULT_SCALE):
        super().__init__(env)
        self.base, self.scale = base, _check_scale(scale)
        self._obs = None

    def reset(self, **kwargs):
        self._obs, info = self.env.reset(**kwargs)
        return self._obs, info

    def step(self, action):
        base = self.base.predict(self._obs)[0] if self.base is not None else 0.0
        a = np.clip(base + self.scale * np.asarray(action, float), -1.0, 1.0).astype(np.float32)
        self._obs, r, term, trunc, info = self.env.step(a)
        return self._obs, r, term, trunc, info


class ResidualPolicy:
    """``predict`` of base + scale · model, batched like both parts."""

    def __init__(self, model, base, scale: float = DEFAULT_SCALE):
        self.model, self.base, self.scale = model, base, _check_scale(scale)
        self.observation_space, self.action_space = model.observation_space, model.action_space

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        residual, _ = self.model.predict(observation, deterministic=deterministic)
        base = self.base.predict(observation)[0] if self.base is not None else 0.0
        return np.clip(base + self.scale * residual, -1.0, 1.0).astype(np.float32), state
