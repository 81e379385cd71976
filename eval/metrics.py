"""Episode metrics of docs/design.md §6, computed from recorded trajectories, batch first.

Every function takes arrays with a leading episode axis ``(B, T, ...)`` and a boolean ``valid`` mask
``(B, T)`` for the steps each episode actually ran (an episode that diverged stops early). Errors are
over the joints controlled at each instant, in SI inside; the reported names end in ``_deg`` where
they are converted.

| metric | definition |
|---|---|
| ``rms_error_deg`` | sqrt(mean over steps of mean over controlled joints of (q − q_ref)²) |
| ``max_error_deg`` | max over steps and controlled joints of \\|q − q_ref\\| |
| ``final_error_deg`` | max over joints of \\|q − q_target\\| at the last step |
| ``settle_time_s`` | first time after which max_j \\|q_j − q_target,j\\| stays within 1° to the end; NaN if never |
| ``success`` | final error ≤ 1° and no divergence |
| ``torque_rms`` | sqrt(mean over steps of mean over active joints of τ²), N·m |
| ``control_energy`` | ∫ \\|τ · q̇\\| dt, J |
| ``l2_gain`` | sqrt(∫ x̃ᵀx̃ dt / ∫ wᵀw dt), x̃ = [q − q_ref; q̇ − q̇_ref] on the controlled joints (rad, rad/s), |
|  | w the applied exogenous torque (N·m); the harness uses :func:`disturbance_gain` (x̃ minus the |
|  | same episode's x̃ without w) |
"""

from __future__ import annotations

import numpy as np

METRICS = ("rms_error_deg", "max_error_deg", "final_error_deg", "settle_time_s", "success_rate", "torque_rms",
           "control_energy", "l2_gain")
SUCCESS_TOLERANCE_DEG = 1.0


def _masked(x: np.ndarray, valid: np.ndarray) -> np.ndarray:
    return np.where(valid.reshape(valid.shape + (1,) * (x.ndim - valid.ndim)), x, 0.0)


def rms_error(e: np.ndarray, controlled: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """RMS of the tracking error over steps and controlled joints, shape (B,) (same unit as ``e``)."""
    e = _masked(np.where(controlled, e, 0.0), valid)
    per_step = np.sum(e**2, axis=-1) / np.maximum(np.sum(controlled, axis=-1), 1)
    return np.sqrt(np.sum(per_step * valid, axis=1) / np.maximum(valid.sum(axis=1), 1))


def max_error(e: np.ndarray, controlled: np.ndarray, valid: np.ndarray) -> np.ndarray:
    return np.max(np.abs(_masked(np.where(controlled, e, 0.0), valid)), axis=(1, 2))


def last_valid(x: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """x at each episode's last valid step, shape (B, ...)."""
    idx = np.maximum(valid.sum(axis=1) - 1, 0)
    return x[np.arange(len(x)), idx]


def settle_time(t: np.ndarray, dist: np.ndarray, valid: np.ndarray, tolerance: float) -> np.ndarray:
    """First time after which ``dist`` (B, T) stays ≤ ``tolerance`` to each episode's end; NaN if never.

    An episode that ends outside the tolerance never settled.
    """
    inside = (dist <= tolerance) | ~valid
    # a step is settled if it and every later step are inside: reverse cumulative AND
    settled = np.flip(np.logical_and.accumulate(np.flip(inside, axis=1), axis=1), axis=1) & valid
    first = np.argmax(settled, axis=1)
    ok = settled.any(axis=1) & last_valid(dist <= tolerance, valid)
    return np.where(ok, t[np.arange(len(t)), first] if t.ndim == 2 else t[first], np.nan)


def torque_rms(tau: np.ndarray, active: np.ndarray, valid: np.ndarray) -> np.ndarray:
    tau = _masked(tau[..., np.asarray(active, bool)], valid)
    return np.sqrt(np.sum(np.mean(tau**2, axis=-1), axis=1) / np.maximum(valid.sum(axis=1), 1))


def control_energy(tau: np.ndarray, qd: np.ndarray, valid: np.ndarray, dt: float) -> np.ndarray:
    return np.sum(np.abs(np.sum(_masked(tau * qd, valid), axis=-1)), axis=1) * dt


def l2_terms(x_tilde: np.ndarray, w: np.ndarray, valid: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(∫x̃ᵀx̃ dt, ∫wᵀw dt) per episode."""
    return (np.sum(_masked(x_tilde**2, valid), axis=(1, 2)) * dt, np.sum(_masked(w**2, valid), axis=(1, 2)) * dt)


def l2_gain(x_tilde: np.ndarray, w: np.ndarray, valid: np.ndarray, dt: float) -> np.ndarray:
    """sqrt(∫x̃ᵀx̃ / ∫wᵀw) per episode; NaN without disturbance energy, inf for a diverged episode."""
    num, den = l2_terms(x_tilde, w, valid, dt)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0, np.sqrt(num / den), np.nan)


def tracking_state_error(rec: dict) -> np.ndarray:
    """x̃ = [q − q_ref; q̇ − q̇_ref] on the joints controlled at each step, (B, T, 2n)."""
    ctrl = rec["controlled"]
    return np.concatenate([np.where(ctrl, rec["q"] - rec["q_ref"], 0.0), np.where(ctrl, rec["qd"] - rec["qd_ref"], 0.0)],
                          axis=-1)


def disturbance_gain(rec: dict, undisturbed: dict) -> np.ndarray:
    """Per-episode sqrt(∫|x̃_w − x̃_0|² dt / ∫|w|² dt): the error the disturbance causes.

    ``undisturbed`` holds the same episodes (same seeds, load and start) with w = 0, or one episode
    that stands for all; x̃_0 is its error. A controller that tracks exactly without disturbance has
    x̃_0 = 0 and this is the plain sqrt(∫x̃ᵀx̃ / ∫wᵀw) (docs/design.md §6); one that does not (an underactuated phase,
    a saturating torque) would otherwise score its own tracking error as gain, largest for the
    smallest w. NaN without disturbance energy, inf for a diverged episode.
    """
    dx = tracking_state_error(rec) - tracking_state_error(undisturbed)
    valid = rec["valid"] & undisturbed["valid"]
    gain = l2_gain(dx, rec["disturbance"], valid, rec["dt"])
    return np.where(rec["diverged"] | undisturbed["diverged"], np.inf, gain)


def episode_metrics(rec: dict, tolerance_deg: float = SUCCESS_TOLERANCE_DEG) -> dict[str, np.ndarray]:
    """Per-episode metrics (each of shape (B,)) from a batch record of :func:`~robustarms.eval.rollout.rollout`."""
    valid, ctrl, dt = rec["valid"], rec["controlled"], rec["dt"]
    e = rec["q"] - rec["q_ref"]
    final_dist = np.max(np.abs(rec["q"] - rec["final_targets"][:, None, :]), axis=-1)
    final = last_valid(final_dist, valid)
    gain = l2_gain(tracking_state_error(rec), rec["disturbance"], valid, dt)
    tol = np.deg2rad(tolerance_deg)
    return {
        "rms_error_deg": np.rad2deg(rms_error(e, ctrl, valid)),
        "max_error_deg": np.rad2deg(max_error(e, ctrl, valid)),
        "final_error_deg": np.rad2deg(final),
        "settle_time_s": settle_time(rec["time"], final_dist, valid, tol),
        "success": (final <= tol) & ~rec["diverged"],
        "torque_rms": torque_rms(rec["torque"], rec["active"], valid),
        "control_energy": control_energy(rec["torque"], rec["qd"], valid, dt),
        "l2_gain": np.where(rec["diverged"], np.inf, gain),
        "diverged": rec["diverged"].copy(),
    }


def reduce_episodes(per_episode: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The row's numbers over the last (episode) axis, batch first: arrays ``(..., E)`` give ``(...)``
    (a bootstrap passes its resamples as ``(R, E)``). Means, except ``max_error_deg`` and ``l2_gain``
    (the largest episode's value; NaN gains left out) and ``settle_time_s`` (mean over the successful
    episodes, NaN if none)."""
    m = per_episode
    ok = m["success"].astype(bool)
    gains = m["l2_gain"]
    has_gain = ~np.isnan(gains)
    n_ok = ok.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        settle = np.where(n_ok > 0, np.sum(np.where(ok, m["settle_time_s"], 0.0), axis=-1) / n_ok, np.nan)
    return {
        "rms_error_deg": np.mean(m["rms_error_deg"], axis=-1),
        "max_error_deg": np.max(m["max_error_deg"], axis=-1),
        "final_error_deg": np.mean(m["final_error_deg"], axis=-1),
        "settle_time_s": settle,
        "success_rate": np.mean(ok, axis=-1),
        "torque_rms": np.mean(m["torque_rms"], axis=-1),
        "control_energy": np.mean(m["control_energy"], axis=-1),
        "l2_gain": np.where(has_gain.any(axis=-1), np.max(np.where(has_gain, gains, -np.inf), axis=-1), np.nan),
    }


def aggregate(per_episode: dict[str, np.ndarray]) -> dict[str, float]:
    """A row's numbers over the episodes of ``per_episode`` (each of shape (E,)): :func:`reduce_episodes`
    as floats, with ``episodes``."""
    return {"episodes": int(len(per_episode["success"])),
            **{k: float(v) for k, v in reduce_episodes(per_episode).items()}}
