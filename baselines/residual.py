"""Residual composition: a = clip(a_base(obs) + scale · a_learned, −1, 1).

The learned part is bounded by ``scale`` (a fraction of the torque limits), so an agent trained as
a residual can only correct the analytic law, never replace it. With ``base=None`` the same
composition is a plain agent acting on ``scale`` of the torque range. The training environment
(``robustarms.train.residual.ResidualWrapper``) and the evaluated policy (:class:`ResidualPolicy`)
both act through :func:`compose`.
"""

from __future__ import annotations

import numpy as np

DEFAULT_SCALE = 0.2


def check_scale(scale: float) -> float:
    scale = float(scale)
    if not (np.isfinite(scale) and 0 < scale <= 2):
        raise ValueError(f"residual scale must be in (0, 2] (a fraction of the torque limits), found {scale!r}")
    return scale


def compose(base, observation, learned, scale: float) -> np.ndarray:
    """``clip(base(observation) + scale · learned, −1, 1)`` as float32 (``base`` None: zero), batched
    like both parts."""
    a_base = base.predict(observation)[0] if base is not None else 0.0
    return np.clip(a_base + scale * np.asarray(learned, float), -1.0, 1.0).astype(np.float32)


class ResidualPolicy:
    """``predict`` of :func:`compose` over a learned model (SB3 ``predict``) and a base policy."""

    def __init__(self, model, base, scale: float = DEFAULT_SCALE):
        self.model, self.base, self.scale = model, base, check_scale(scale)
        self.observation_space, self.action_space = getattr(model, "observation_space", None), model.action_space

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        from .sb3_predict import predict

        learned, _ = predict(self.model, observation, deterministic)
        return compose(self.base, observation, learned, self.scale), state
