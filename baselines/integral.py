"""The state of a law with integral action: ∫q̃ dt per instance, restarted at phase entries, frozen at saturation.

A stateful law (PID, H∞ with integral action, the adaptive law's estimate) keeps its state per row of
the batch it is called with, and finds where to restart it in the observation alone, like the agents'
``error_integral`` feature (:mod:`.agent_inputs`): a row restarts when its observation is an episode's
first (phase 0 at progress 0), when its phase index differs from the one it had at the last call, or
when the batch size changes (a new rollout). So it needs no ``episode_start`` signal and behaves alike
in a single env, in :func:`~robustarms.eval.rollout.rollout_batched` across autoreset, under the
robustness wrappers (the delay repeats the first observation, which restarts again; noise never touches
the phase entries) and as the base of a residual agent (one policy object per training env).

**Bumpless restart.** Each phase's quintic starts at the measured state (``reference="measured"``), so
the error is zero at a phase entry: restarting the integral at zero adds no jump to the command.

**Anti-windup: conditional integration (clamping).** The integral advances only on a row whose commanded
torques were all within the limits; a row with any active joint saturated keeps its integral. Without
it, the SCARA's step (60°, −30° off at t = 0, the torques saturated for the first second) winds the
integral up and the arm diverges (tests/test_classical.py).
"""

from __future__ import annotations

import numpy as np


class ErrorIntegral:
    """∫q̃ dt of the controlled joints per instance, (B, n) joint-indexed (zero on the other joints).

    Parameters
    ----------
    layout : ObsLayout
        The environment's observation layout.
    dt : float
        The control period (s).
    """

    def __init__(self, layout, dt: float):
        self.sl, self.dt = layout.slices, float(dt)
        self.value = None  # (B, n): the committed integral of each instance
        self.phase = None  # (B,): the phase it belongs to
        self._base = self._candidate = None

    def restarts(self, obs: np.ndarray) -> np.ndarray:
        """(B,) whether each row of ``obs`` (B, obs_dim) starts its integral afresh; (re)sizes the state."""
        phase = phase_index(obs, self.sl)
        if self.value is None or len(self.value) != len(obs):
            self.value, self.phase = np.zeros((len(obs), self.sl["q"].stop)), phase
            return np.ones(len(obs), bool)
        return episode_starts(obs, self.sl) | (phase != self.phase)

    def advance(self, obs: np.ndarray) -> np.ndarray:
        """The integral (B, n) the law uses at this step: restarted rows from zero, plus q̃ dt.

        Not kept until :meth:`commit` says which rows saturated."""
        sl = self.sl
        restart = self.restarts(obs)
        ctrl = obs[:, sl["controlled"]] > 0.5
        e = np.where(ctrl, obs[:, sl["q"]] - obs[:, sl["q_ref"]], 0.0)
        self._base = np.where(restart[:, None], 0.0, self.value)
        self._candidate = self._base + e * self.dt
        self.phase = phase_index(obs, sl)
        return self._candidate

    def commit(self, saturated: np.ndarray) -> None:
        """Keep this step's integral on rows that did not saturate (B,), the previous one on those that did."""
        self.value = np.where(np.asarray(saturated)[:, None], self._base, self._candidate)


def phase_index(obs: np.ndarray, sl: dict) -> np.ndarray:
    """(B,) the phase index of each row of ``obs`` (B, obs_dim)."""
    return np.rint(obs[:, sl["phase"].start]).astype(int)


def episode_starts(obs: np.ndarray, sl: dict) -> np.ndarray:
    """(B,) whether each row is an episode's first observation: phase 0 at progress 0."""
    return (phase_index(obs, sl) == 0) & (obs[:, sl["progress"].start] == 0)


def saturated(tau: np.ndarray, active: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """(B,) whether any active joint's torque in ``tau`` (B, n) is beyond its limit (the action clips it)."""
    return np.any(np.abs(tau[:, active]) > limits[active], axis=1)
