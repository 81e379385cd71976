"""Figures like the papers': joint positions with references, velocities, torques, disturbances, phases marked."""

from __future__ import annotations

import os

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")  # files only; no display needed
    import matplotlib.pyplot as plt

    return plt


def _mark_phases(ax, t, phase):
    changes = np.flatnonzero(np.diff(phase)) + 1
    for k in changes:
        ax.axvline(t[k], color="0.6", lw=0.8, ls=":")


def episode_figure(rec: dict, i: int, title: str, path: str) -> str:
    """One episode (index ``i`` of a :func:`rollout` record) as a 4-panel PNG; returns ``path``."""
    plt = _plt()
    v = rec["valid"][i]
    t, phase = rec["time"][i][v], rec["phase"][i][v]
    n = rec["q"].shape[-1]
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j in range(n):
        c = colors[j % len(colors)]
        axes[0].plot(t, np.rad2deg(rec["q"][i][v, j]), color=c, label=f"q{j + 1}")
        ref = np.where(rec["controlled"][i][v, j], np.rad2deg(rec["q_ref"][i][v, j]), np.nan)  # only while controlled
        axes[0].plot(t, ref, color=c, ls="--", lw=0.9)
        axes[1].plot(t, np.rad2deg(rec["qd"][i][v, j]), color=c, label=f"q̇{j + 1}")
        axes[2].plot(t, rec["torque"][i][v, j], color=c, label=f"τ{j + 1}")
        axes[3].plot(t, rec["disturbance"][i][v, j], color=c, label=f"w{j + 1}")
    labels = ("position (deg), reference dashed\nwhile controlled", "velocity (deg/s)", "motor torque (N·m)", "disturbance (N·m)")
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab, fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=n)
        _mark_phases(ax, t, phase)
    axes[-1].set_xlabel("time (s); dotted lines: phase changes")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def error_figure(records: dict[str, dict], i: int, title: str, path: str) -> str:
    """Tracking error of the controlled joints, every policy overlaid, one panel per joint."""
    plt = _plt()
    n = next(iter(records.values()))["q"].shape[-1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 2.2 * n + 1), sharex=True, squeeze=False)
    for name, rec in records.items():
        v = rec["valid"][i]
        e = np.rad2deg(rec["q"][i] - rec["q_ref"][i])
        e = np.where(rec["controlled"][i], e, np.nan)
        for j in range(n):
            axes[j, 0].plot(rec["time"][i][v], e[v, j], label=name, lw=1.0)
    for j in range(n):
        axes[j, 0].set_ylabel(f"q{j + 1} − q_ref (deg)", fontsize=8)
        axes[j, 0].grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s); gaps: joint not controlled in that phase")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
