"""Phase plans: which joints are controlled, which are braked, for how long, towards what.

An underactuated arm is controlled in phases (Siqueira & Terra, Section 3). A phase names the
controlled joints q_c, the locked joints (brakes on), its duration and the targets of q_c. Each
controlled joint follows a fifth-degree polynomial from where it is at the phase start to its target
(or a step, for regulation tasks), then holds the target. Joint indices are 0-based here; the papers
count from 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

CONFIGS = ("AAA", "AAP", "APA", "PAA", "APP", "PAP", "PPA")
SETPOINT = float(np.deg2rad(20.0))  # the paper's set-point of every joint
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


def active_mask(config: str) -> np.ndarray:
    if not isinstance(config, str) or config not in CONFIGS:
        raise ValueError(f"unknown configuration {config!r}; valid: {', '.join(CONFIGS)}")
    return np.array([c == "A" for c in config])


# Paper plans (Siqueira & Terra Section 5; DESIGN.md §3) and plans for the other configurations built
# by the rule of Section 3. Repositioning target of PAP's joint 2 is our choice: controlling the passive
# joint 1 through joint 2 swings joint 2 back by about twice joint 1's travel (M11/M12 ≈ 2 near the
# set-point), so joint 2 is first moved to 60° and ends that phase near its 20° set-point.
PAP_REPOSITION = np.deg2rad(60.0)


def ratchet(passive: int, driver: int, other: int, start: float, goal: float, home: float, steps: int,
            duration: float, reset: float) -> tuple[Phase, ...]:
    """Move a passive joint from ``start`` to ``goal`` in ``steps`` strokes of a driver joint, as a ratchet.

    Each stroke controls ``passive`` (``other`` locked) over ``duration``; then ``passive`` is locked
    and ``driver`` returns to ``home`` over ``reset``. Why strokes: with ``other`` locked the passive joint's
    generalised momentum p = M_pp q̇_p + M_pd q̇_d changes only by its own friction, ṗ = −f_p q̇_p, so a
    stroke of Δ ends with q̇_d = −f_p Δ / M_pd and the driver swings by about (M_pp/M_pd + f_p T/(2M_pd)) Δ.
    For PPA's base joint (M00/M02 ≈ 8.4, f0/M02 ≈ 15 s⁻¹) one 20° stroke needs a swing past 110°,
    where M02 changes sign and the arm is lost; eight 2.5° strokes swing joint 2 by about 30°.
    """
    out = []
    for i in range(1, steps + 1):
        out.append(Phase((passive,), duration, locked=(other,), target=(float(start + (goal - start) * i / steps),)))
        out.append(Phase((driver,), reset, locked=(passive, other), target=(float(home),)))
    return tuple(out)


def paper_plan(config: str, plan: str = "default", setpoint=SETPOINT, q0=0.0) -> tuple[Phase, ...]:
    """The default phase plan of a UArm II configuration (targets None → the set-point).

    ``setpoint`` and ``q0`` (rad, scalar or per joint) are used only by plans whose intermediate
    targets depend on them (PPA's strokes).
    """
    active = active_mask(config)
    sp, q0 = np.broadcast_to(np.asarray(setpoint, float), (3,)), np.broadcast_to(np.asarray(q0, float), (3,))
    if plan not in ("default", "redundant"):
        raise ValueError(f"plan must be 'default', 'redundant' or a sequence of phases, found {plan!r}")
    if plan == "redundant" and config != "APA":
        raise ValueError(f"plan='redundant' (actuation-redundant first phase) exists for APA only, not {config}")
    plans = {
        "AAA": (Phase((0, 1, 2), 4.0),),
        # Possibility 2, then 3: the passive joint is controlled together with one active joint while
        # the active joint next to it (the proximal one when there are two, as the paper's APA) stays
        # free to drive it; then the passive joint is locked and the active joints are controlled.
        "APA": (Phase((1, 2), 1.0), Phase((0, 2), 4.0, locked=(1,))),
        "AAP": (Phase((0, 2), 1.0), Phase((0, 1), 4.0, locked=(2,))),
        "PAA": (Phase((0, 2), 1.0), Phase((1, 2), 4.0, locked=(0,))),
        # Possibility 1 (one passive joint at a time, the other locked, the distal one first as in the
        # paper's PAP), then the active joint.
        "PAP": (Phase((2,), 1.0, locked=(0,)), Phase((1,), 4.0, locked=(0, 2), target=(PAP_REPOSITION,)),
                Phase((0,), 0.7, locked=(2,)), Phase((1,), 3.0, locked=(0, 2))),
        "APP": (Phase((2,), 1.0, locked=(1,)), Phase((1,), 1.0, locked=(2,)), Phase((0,), 3.0, locked=(1, 2))),
        # Possibility 1 as a ratchet (see `ratchet`): joint 1 in four strokes, joint 0 in eight, each
        # followed by joint 2 returning to 0 with both passive joints locked, then joint 2 to its set-point.
        "PPA": (ratchet(1, 2, 0, q0[1], sp[1], q0[2], 4, 0.4, 0.3) + ratchet(0, 2, 1, q0[0], sp[0], q0[2], 8, 0.3, 0.3)[:-1]
                + (Phase((2,), 1.0, locked=(0, 1)),)),
    }
    out = plans[config]
    if plan == "redundant":
        out = (Phase((1,), 1.0),) + out[1:]
    return validate_plan(out, active)


def quintic(q0, qf, T: float, t):
    """Fifth-degree polynomial from rest at q0 to rest at qf over T; (q, q̇, q̈) at times t.

    ``q0``/``qf`` broadcast against ``t``; beyond T the target is held.
    """
    if np.ndim(t) == 0:  # one time (the env's step): Python floats, same values, no array overhead
        tau = min(max(float(t) / T, 0.0), 1.0)
    else:
        tau = np.clip(np.asarray(t, float) / T, 0.0, 1.0)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / T
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau) / T**2
    dq = np.asarray(qf, float) - np.asarray(q0, float)
    return q0 + dq * s, dq * ds, dq * dds
