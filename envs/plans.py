"""Phase plans: which joints are controlled, which are braked, for how long, towards what.

An underactuated arm is controlled in phases (Siqueira & Terra, Section 3). A phase names the
controlled joints q_c, the locked joints (brakes on), its duration and the targets of q_c. Each
controlled joint follows a fifth-degree polynomial from where it is at the phase start — at its
measured velocity, or from rest in the paper's literal reading — to rest on its target (or a step,
for regulation tasks), then holds the target. Joint indices are 0-based here; the papers count from 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

PROFILES = ("quintic", "step")


@dataclass(frozen=True)
class Phase:
    """One control phase.

    Parameters
    ----------
    controlled : tuple of int
        Joints q_c whose reference is tracked in this phase.
    duration : float
        Length of the phase in seconds (> 0).
    locked : tuple of int
        Joints held by their brakes during the phase.
    target : tuple of float or None
        Target position (rad) of each controlled joint; None takes the environment's set-point.
    profile : {"quintic", "step"}
        Reference shape: a fifth-degree polynomial over the phase, or a step to the target.
    """

    controlled: tuple
    duration: float
    locked: tuple = ()
    target: tuple | None = None
    profile: str = "quintic"

    @classmethod
    def coerce(cls, obj) -> "Phase":
        if isinstance(obj, Phase):
            return obj
        if isinstance(obj, dict):
            unknown = set(obj) - {"controlled", "duration", "locked", "target", "profile"}
            if unknown:
                raise ValueError(f"unknown phase keys {sorted(unknown)}; allowed: controlled, duration, locked, target, profile")
            try:
                return cls(controlled=tuple(obj["controlled"]), duration=obj["duration"],
                           locked=tuple(obj.get("locked", ())),
                           target=None if obj.get("target") is None else tuple(np.atleast_1d(obj["target"]).tolist()),
                           profile=obj.get("profile", "quintic"))
            except KeyError as e:
                raise ValueError(f"a phase needs the key {e.args[0]!r}") from None
        raise ValueError(f"a phase is a Phase or a dict, found {type(obj).__name__}")


def _validate_phase(k: int, ph: Phase, active: np.ndarray) -> None:
    n = len(active)
    where = f"phase {k} (controlled={ph.controlled}, locked={ph.locked})"
    joints = list(ph.controlled) + list(ph.locked)
    if any(not isinstance(j, (int, np.integer)) or not 0 <= j < n for j in joints):
        raise ValueError(f"{where}: joint indices must be integers in 0..{n - 1}")
    if len(set(ph.controlled)) != len(ph.controlled) or len(set(ph.locked)) != len(ph.locked):
        raise ValueError(f"{where}: a joint is listed twice")
    if set(ph.controlled) & set(ph.locked):
        raise ValueError(f"{where}: a joint cannot be both controlled and locked")
    if not ph.controlled:
        raise ValueError(f"{where}: controls no joint")
    if not (np.isfinite(ph.duration) and ph.duration > 0):
        raise ValueError(f"{where}: duration must be a finite number > 0, found {ph.duration!r}")
    if ph.profile not in PROFILES:
        raise ValueError(f"{where}: profile must be one of {PROFILES}, found {ph.profile!r}")
    free = np.ones(n, bool)
    free[list(ph.locked)] = False
    n_free_active = int(np.sum(free & active))
    if len(ph.controlled) > n_free_active:
        raise ValueError(f"{where}: controls {len(ph.controlled)} joints but only {n_free_active} free active "
                         f"joints drive the arm; at most that many joints can be controlled at once")
    free_passive = np.flatnonzero(free & ~active)
    loose = sorted(set(free_passive.tolist()) - set(ph.controlled))
    if loose:
        raise ValueError(f"{where}: passive joints {loose} are neither controlled nor locked; "
                         f"every free passive joint must be controlled (Section 3)")
    if ph.target is not None:
        t = np.asarray(ph.target, float)
        if t.shape != (len(ph.controlled),) or not np.all(np.isfinite(t)):
            raise ValueError(f"{where}: target must be {len(ph.controlled)} finite angles (rad), found {ph.target!r}")


def validate_plan(phases: Iterable, active: Sequence[bool]) -> tuple[Phase, ...]:
    """Coerce and check a plan; errors name the first bad phase (0-based)."""
    active = np.asarray(active, bool)
    try:
        plan = tuple(Phase.coerce(p) for p in phases)
    except TypeError:
        raise ValueError("plan must be a sequence of phases (Phase objects or dicts)") from None
    if not plan:
        raise ValueError("plan must have at least one phase")
    for k, ph in enumerate(plan):
        _validate_phase(k, ph, active)
    return plan


def quintic_profile(tau, T):
    """The normalized fifth-degree polynomial from rest to rest: ``(s, ds/dt, d²s/dt²)`` at ``tau`` =
    t / T in [0, 1] (arrays broadcast), with s(0) = 0, s(1) = 1 and zero velocity and acceleration at
    both ends. The one quintic of the package: the environments' references are built from it."""
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / T
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau) / T**2
    return s, ds, dds


def departure_profile(tau, T):
    """The quintic g that leaves with unit velocity and arrives at rest, as ``(T·g, dg/dt·T/T, …)``:
    ``(T g(τ), g'(τ), g''(τ)/T)`` with g(τ) = τ − 6τ³ + 8τ⁴ − 3τ⁵, so g(0) = 0, g'(0) = 1, g''(0) = 0 and
    g, g', g'' vanish at τ = 1. A joint entering a phase at velocity v follows
    q0 + Δ s(τ) + v T g(τ): position and velocity continuous at the phase change, at rest on the
    target at its end."""
    g = tau - 6 * tau**3 + 8 * tau**4 - 3 * tau**5
    dg = 1 - 18 * tau**2 + 32 * tau**3 - 15 * tau**4
    ddg = -36 * tau + 96 * tau**2 - 60 * tau**3
    return T * g, dg, ddg / T


def quintic(q0, qf, T: float, t):
    """Fifth-degree polynomial from rest at q0 to rest at qf over T; (q, q̇, q̈) at times t.

    ``q0``/``qf`` broadcast against ``t``; beyond T the target is held.
    """
    s, ds, dds = quintic_profile(np.clip(np.asarray(t, float) / T, 0.0, 1.0), T)
    dq = np.asarray(qf, float) - np.asarray(q0, float)
    return q0 + dq * s, dq * ds, dq * dds
