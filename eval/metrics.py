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

from dataclasses import dataclass
from typing import Callable

import numpy as np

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


def _mean(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    return np.mean(x, axis=-1)


def _max(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    return np.max(x, axis=-1)


def _max_defined(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The largest value that is not NaN (NaN if none is): an episode without disturbance energy has no gain."""
    has = ~np.isnan(x)
    return np.where(has.any(axis=-1), np.max(np.where(has, x, -np.inf), axis=-1), np.nan)


def _mean_of_successes(x: np.ndarray, ok: np.ndarray) -> np.ndarray:
    n_ok = ok.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n_ok > 0, np.sum(np.where(ok, x, 0.0), axis=-1) / n_ok, np.nan)


@dataclass(frozen=True)
class Metric:
    """One number of a leaderboard row, defined once. :data:`METRICS` is the table every other place
    derives from: the CSV columns and their intervals (:mod:`.results`), ``leaderboard.md``, ``compare``'s
    table, the learning curve's fields, the README's findings. A metric of the tracking episodes needs
    only its per-episode value in :func:`episode_metrics` and a row here (tests/test_architecture.py adds one)."""

    column: str
    label: str  # how a table or a figure names it
    doc: str  # what the row's number is
    reduce: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None  # (episode values (..., E), successes) → row
    episode_key: str | None = None  # the per-episode array it reduces (default: ``column``)
    part: str = "tracking"  # which part of an evaluation measures it: tracking, worst_case or suite
    larger_is_better: bool = False
    markdown: bool = True  # a column of leaderboard.md and the README's table
    curve: bool = False  # a field of every learning curve
    findings: bool = False  # compared, learned against classical, in the README's findings
    categories: bool = False  # the robustness categories' columns (the parts of this score) follow it
    older_files: str | None = "nan"  # what a file written before this column existed reads it as (None: in every file)

    @property
    def key(self) -> str:
        return self.episode_key or self.column


METRICS = (
    Metric("rms_error_deg", "RMS error (°)", "mean over episodes of the RMS tracking error", _mean, curve=True,
           findings=True, older_files=None),
    Metric("max_error_deg", "max error (°)", "largest tracking error of any episode (a maximum: compared at one count)",
           _max, older_files=None),
    Metric("final_error_deg", "final error (°)", "mean final distance to the set-point", _mean, curve=True, findings=True,
           older_files=None),
    Metric("settle_time_s", "settle time (s)", "mean settle time of the successful episodes", _mean_of_successes,
           markdown=False, older_files=None),
    Metric("success_rate", "success rate", "fraction of episodes ending within 1° without divergence", _mean,
           episode_key="success", larger_is_better=True, curve=True, findings=True, older_files=None),
    Metric("torque_rms", "torque RMS (N·m)", "mean RMS torque of the active joints", _mean, markdown=False, older_files=None),
    Metric("control_energy", "control energy (J)", "mean ∫|τ·q̇| dt", _mean, markdown=False, older_files=None),
    Metric("l2_gain", "L2 gain", "largest disturbance gain of the episodes' own random disturbances (a maximum)",
           _max_defined, older_files=None),
    Metric("l2_gain_worst", "worst-case L2 gain", "largest gain a search over bounded disturbances found",
           part="worst_case", findings=True, older_files=None),
    Metric("robustness_score", "robustness score", "mean success over the robustness suite's categories",
           part="suite", larger_is_better=True, findings=True, categories=True, older_files=None),
    Metric("robustness_error_deg", "robustness error (°)", "mean final error over the suite's episodes", part="suite"),
)
BY_COLUMN = {m.column: m for m in METRICS}


def columns(part: str | None = None, **flags: bool) -> tuple[str, ...]:
    """The columns of the metrics of ``part`` (every part if None) whose flags are as given
    (``columns(curve=True)``: the learning curve's)."""
    return tuple(m.column for m in METRICS if (part is None or m.part == part)
                 and all(getattr(m, k) == v for k, v in flags.items()))


def reduce_episodes(per_episode: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The row's numbers of the tracking metrics over the last (episode) axis, batch first: arrays
    ``(..., E)`` give ``(...)`` (a bootstrap passes its resamples as ``(R, E)``); each metric's own
    reduction (:data:`METRICS`: means; the largest episode's for maxima; the settle time over the
    successful episodes)."""
    ok = per_episode["success"].astype(bool)
    return {m.column: m.reduce(per_episode[m.key], ok) for m in METRICS if m.part == "tracking"}


def aggregate(per_episode: dict[str, np.ndarray]) -> dict[str, float]:
    """A row's numbers over the episodes of ``per_episode`` (each of shape (E,)): :func:`reduce_episodes`
    as floats, with ``episodes``."""
    return {"episodes": int(len(per_episode["success"])),
            **{k: float(v) for k, v in reduce_episodes(per_episode).items()}}
