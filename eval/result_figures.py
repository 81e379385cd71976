"""The leaderboard's figures: per id, every row's RMS error with its 95 % interval (a forest plot), and a
performance profile over ids (the fraction of runs whose RMS, relative to PD's on the same id, is at
or below each threshold).

A "run" of the profile is one trained seed of a recipe (its ``seeds.csv``), one shipped preview, or one
classical law on one id; RMS is divided by the ``pd`` row's of the same id, so that the SCARA's degrees
and the UArm II's hundredths share an axis. Written by ``robustarms figures``.
"""

from __future__ import annotations

import math
import os

import numpy as np

import robustarms.envs as E
from robustarms.plotting import pyplot

from . import results
from .recipes import is_recipe, seeds_path

COLOURS = {"analytic": "#1f77b4", "baseline": "#2ca02c", "rl": "#d62728", "residual": "#9467bd", "robust": "#8c564b"}


_f = results.as_float


def forest_marks(row: dict, column: str) -> dict:
    """What the forest draws for one row: its number, its 95 % interval (None without one) and, for a recipe,
    its seeds' range (None otherwise) — drawn apart because the interval is the IQM's, not the draws'."""
    lo, hi = _f(row.get(f"{column}_lo")), _f(row.get(f"{column}_hi"))
    smin, smax = _f(row.get(f"{column}_seed_min")), _f(row.get(f"{column}_seed_max"))
    return {"value": _f(row[column]), "interval": None if math.isnan(lo) else (lo, hi),
            "seeds": None if math.isnan(smin) else (smin, smax)}


def forest(rows: list[dict], path: str, column: str = "rms_error_deg") -> str:
    """One panel per v1 id: every row's ``column`` with its interval, sorted, log scale; previews hollow; a
    recipe's seed range as a thin dotted line with end ticks behind its interval."""
    plt = pyplot()
    ids = [e for e in E.ENV_IDS if any(r["env_id"] == e for r in rows)]
    cols = 2 if len(ids) > 1 else 1
    rows_n = -(-len(ids) // cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(6.5 * cols, 3.6 * rows_n), squeeze=False)
    for ax in axes.flat[len(ids):]:
        ax.set_visible(False)
    for ax, env_id in zip(axes.flat, ids, strict=False):  # the grid may have a spare panel
        here = sorted((r for r in rows if r["env_id"] == env_id and not math.isnan(_f(r[column]))),
                      key=lambda r: _f(r[column]))
        for y, r in enumerate(here):
            marks = forest_marks(r, column)
            preview = str(r.get("preview")) in ("1", "True")
            c = COLOURS.get(r["kind"], "k")
            if marks["seeds"] is not None:
                ax.plot(marks["seeds"], [y, y], color=c, lw=0.8, ls=":", marker="|", ms=6)
            if marks["interval"] is not None:
                ax.plot(marks["interval"], [y, y], color=c, lw=2, alpha=0.5 if preview else 1)
            ax.plot([marks["value"]], [y], "o", color=c, mfc="white" if preview else c)
        ax.set_yticks(range(len(here)))
        ax.set_yticklabels([f"{r['policy']}" + (" (1 seed)" if str(r.get("preview")) in ("1", "True") else
                                                 f" ({int(_f(r['n_seeds']))} seeds)" if r["kind"] in results.AGENT_KINDS else "")
                            for r in here], fontsize=7)
        ax.set_xscale("log")
        ax.set_title(env_id.split("/")[-1], fontsize=9, loc="left")
        ax.grid(True, axis="x", which="both", alpha=0.3)
        ax.set_xlabel(f"{column}: 95 % interval; dotted: a recipe's seeds, lowest to highest; hollow: a preview",
                      fontsize=7)
    from matplotlib.lines import Line2D

    kinds = [k for k in COLOURS if any(r["kind"] == k for r in rows)]
    fig.legend([Line2D([], [], color=COLOURS[k], marker="o", lw=2) for k in kinds], kinds, loc="upper center",
               ncol=len(kinds), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def profile_runs(rows: list[dict]) -> dict[str, list[float]]:
    """Policy name → its runs' RMS relative to PD's on the same id (each recipe seed a run)."""
    out: dict[str, list[float]] = {}
    for env_id in E.ENV_IDS:
        here = {r["policy"]: r for r in rows if r["env_id"] == env_id}
        if "pd" not in here:
            continue
        ref = _f(here["pd"]["rms_error_deg"])
        for name, r in here.items():
            if is_recipe(env_id, name) and os.path.isfile(seeds_path(env_id, name)):
                values = [_f(s["rms_error_deg"]) for s in results.read(seeds_path(env_id, name))]
            else:
                values = [_f(r["rms_error_deg"])]
            out.setdefault(name, []).extend(v / ref for v in values)
    return out


def performance_profile(rows: list[dict], path: str) -> str:
    """Fraction of runs with RMS / RMS(pd) ≤ τ against τ, one curve per policy name."""
    plt = pyplot()
    runs = profile_runs(rows)
    kinds = {r["policy"]: r["kind"] for r in rows}
    taus = np.logspace(-3, 1, 400)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    palette = plt.get_cmap("tab20")
    for i, (name, values) in enumerate(sorted(runs.items(), key=lambda kv: np.median(kv[1]))):
        v = np.asarray(values)
        learned = kinds.get(name) in results.AGENT_KINDS
        ax.plot(taus, (v[None, :] <= taus[:, None]).mean(axis=1), label=f"{name} ({len(v)} runs)",
                color=palette(i % 20), ls="--" if learned else "-", lw=1.6)
    ax.set_xscale("log")
    ax.set_xlabel("τ: RMS error relative to PD's on the same id")
    ax.set_ylabel("fraction of runs with RMS ≤ τ·RMS(pd)")
    ax.set_title("performance profile over the v1 ids (solid: classical laws; dashed: learned)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def figures(leaderboard: str, out: str) -> list[str]:
    """``forest.png`` (v1 ids) and ``profile.png`` of the leaderboard at ``leaderboard`` into ``out``."""
    rows = [r for r in results.read(leaderboard) if r["env_id"] in E.ENV_IDS]
    if not rows:
        raise ValueError(f"{leaderboard}: no rows of the current ids ({', '.join(E.ENV_IDS)})")
    os.makedirs(out, exist_ok=True)
    return [forest(rows, os.path.join(out, "forest.png")), performance_profile(rows, os.path.join(out, "profile.png"))]
