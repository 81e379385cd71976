"""The training side of residual RL: an environment whose action is the residual over a base policy.

The composition itself (:func:`robustarms.baselines.residual.compose`) is the evaluated policy's
too, so that an agent is scored exactly as it was trained.
"""

from __future__ import annotations

import gymnasium as gym

from robustarms.baselines.residual import DEFAULT_SCALE, ResidualPolicy, check_scale, compose

__all__ = ["ResidualWrapper", "ResidualPolicy", "DEFAULT_SCALE", "check_scale"]


class ResidualWrapper(gym.Wrapper):
    """Training environment whose action is a residual on top of ``base`` (an analytic policy, or
    None: zero)."""

    def __init__(self, env, base, scale: float = DEFAULT_SCALE):
        super().__init__(env)
        self.base, self.scale = base, check_scale(scale)
        self._obs = None

    def reset(self, **kwargs):
        self._obs, info = self.env.reset(**kwargs)
        return self._obs, info

    def step(self, action):
        self._obs, r, term, trunc, info = self.env.step(compose(self.base, self._obs, action, self.scale))
        return self._obs, r, term, trunc, info
