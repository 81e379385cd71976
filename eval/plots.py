"""Figures like the papers': joint positions with references, velocities, torques, disturbances, phases marked."""

from __future__ import annotations

import os

import numpy as np

from robustarms.plotting import pyplot

# two policies' error curves are said to (nearly) coincide when they stay within this share of the
# larger one's peak, or within COINCIDE_DEG: one hides the other (Lin–Brandt under PD on the UArm II)
COINCIDE_SHARE, COINCIDE_DEG = 0.15, 1e-2


def _phase_spans(t: np.ndarray, phase: np.ndarray) -> list[tuple[int, float, float]]:
    """(phase index, start time, end time) of each run of one phase."""
    cuts = np.r_[0, np.flatnonzero(np.diff(phase)) + 1, len(phase)]
    return [(int(phase[a]), float(t[a]), float(t[b - 1])) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]


def _phase_label(ph) -> str:
    joints = lambda js: ",".join(str(j + 1) for j in js) or "–"  # noqa: E731  (the papers count from 1)
    return f"q_c={joints(ph.controlled)}" + (f"\nlocked {joints(ph.locked)}" if ph.locked else "")


def _shade_phases(axes, t, phase, plan) -> None:
    """Alternate grey bands per phase; the top panel names each phase's controlled and locked joints
    (nothing to mark for a single-phase plan such as the SCARA's regulation)."""
    if plan is None or len(plan) < 2:
        return
    spans = _phase_spans(t, phase)
    for ax in axes:
        for n, (_, a, b) in enumerate(spans):
            if n % 2:
                ax.axvspan(a, b, color="0.92", zorder=0, lw=0)
    top = axes[0]
    for k, a, b in spans:
        if b - a > 0.04 * (t[-1] - t[0]):  # label the phases wide enough to hold a label
            top.text((a + b) / 2, 1.02, _phase_label(plan[k]), transform=top.get_xaxis_transform(), ha="center",
                     va="bottom", fontsize=6)


def _robust_ylim(ax, y: np.ndarray) -> bool:
    """Keep a few extreme samples (the first step's torque spike) from flattening the axis: limit it to
    the 0.5–99.5 percentile range, widened by 20 %, when the full range is over five times that.
    Returns whether it clipped."""
    y = y[np.isfinite(y)]
    if y.size == 0:
        return False
    lo, hi = np.percentile(y, [0.5, 99.5])
    full = y.max() - y.min()
    if hi - lo <= 0 or full <= 5 * (hi - lo):
        return False
    pad = 0.2 * (hi - lo)
    ax.set_ylim(lo - pad, hi + pad)
    return True


def _legend_outside(ax, **kw) -> None:
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, borderaxespad=0.0, **kw)


def episode_figure(rec: dict, i: int, title: str, path: str, plan=None) -> str:
    """One episode (index ``i`` of a rollout record) as a 4-panel PNG; returns ``path``. With the
    environment's ``plan``, phases are shaded and labelled with their controlled and locked joints."""
    plt = pyplot()
    v = rec["valid"][i]
    t, phase = rec["time"][i][v], rec["phase"][i][v]
    n = rec["q"].shape[-1]
    fig, axes = plt.subplots(4, 1, figsize=(9, 9.5), sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j in range(n):
        c = colors[j % len(colors)]
        axes[0].plot(t, np.rad2deg(rec["q"][i][v, j]), color=c, label=f"q{j + 1}")
        ref = np.where(rec["controlled"][i][v, j], np.rad2deg(rec["q_ref"][i][v, j]), np.nan)  # only while controlled
        axes[0].plot(t, ref, color=c, ls="--", lw=0.9)
        axes[1].plot(t, np.rad2deg(rec["qd"][i][v, j]), color=c, label=f"q̇{j + 1}")
        axes[2].plot(t, rec["torque"][i][v, j], color=c, label=f"τ{j + 1}")
        axes[3].plot(t, rec["disturbance"][i][v, j], color=c, label=f"w{j + 1}")
    clipped = _robust_ylim(axes[2], rec["torque"][i][v].ravel())
    labels = ("position (deg)\nreference dashed\nwhile controlled", "velocity (deg/s)",
              "motor torque (N·m)" + ("\n(axis clipped:\nfirst-step spike)" if clipped else ""), "disturbance (N·m)")
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab, fontsize=8)
        ax.grid(alpha=0.3)
        _legend_outside(ax)
    _shade_phases(axes, t, phase, plan)
    axes[-1].set_xlabel("time (s)" + ("; shaded bands alternate phases" if plan is not None and len(plan) > 1 else ""))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def coinciding(records: dict[str, dict], i: int) -> list[tuple[str, str, float]]:
    """Pairs of policies whose controlled-joint errors of episode ``i`` stay within ``COINCIDE_SHARE``
    of the larger peak (or ``COINCIDE_DEG``) of each other, with the largest difference (deg)."""
    names, out = list(records), []
    err = {k: np.where(r["controlled"][i] & r["valid"][i][:, None], np.rad2deg(r["q"][i] - r["q_ref"][i]), 0.0)
           for k, r in records.items()}
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            ea, eb = err[names[a]], err[names[b]]
            if ea.shape == eb.shape:
                d = float(np.abs(ea - eb).max())
                if d < max(COINCIDE_DEG, COINCIDE_SHARE * max(np.abs(ea).max(), np.abs(eb).max())):
                    out.append((names[a], names[b], d))
    return out


def error_figure(records: dict[str, dict], i: int, title: str, path: str, plan=None) -> str:
    """Tracking error of the controlled joints, every policy overlaid, one panel per joint; policies
    whose curves coincide are said so in the legend."""
    plt = pyplot()
    n = next(iter(records.values()))["q"].shape[-1]
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.2 * n + 1.2), sharex=True, squeeze=False)
    same = coinciding(records, i)
    note = {b: f"{b} ≈ {a} (within {d:.2g}°)" for a, b, d in same}
    for name, rec in records.items():
        v = rec["valid"][i]
        e = np.rad2deg(rec["q"][i] - rec["q_ref"][i])
        e = np.where(rec["controlled"][i], e, np.nan)
        style = {"ls": "--"} if name in note else {}
        for j in range(n):
            axes[j, 0].plot(rec["time"][i][v], e[v, j], label=note.get(name, name), lw=1.0, **style)
    for j in range(n):
        axes[j, 0].set_ylabel(f"q{j + 1} − q{j + 1},ref (deg)", fontsize=8)
        axes[j, 0].grid(alpha=0.3)
    _legend_outside(axes[0, 0])
    first = next(iter(records.values()))
    _shade_phases(axes[:, 0], first["time"][i][first["valid"][i]], first["phase"][i][first["valid"][i]], plan)
    axes[-1, 0].set_xlabel("time (s); gaps: joint not controlled in that phase")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
