"""From a control acceleration of the controlled joints to the torques of the active joints.

Siqueira & Terra, Section 3 (after Bergerman 1996). With the locked joints removed, the free joints
obey ``M q̈ + b = τ`` (b = C q̇ + F + G) with zero torque on the passive ones. Given q̈_c for the
controlled joints, the passive rows fix the accelerations of the remaining joints q_r,

    q̈_r = −M_ur^# (M_uc q̈_c + b_u)

(an inverse when there are as many remaining joints as passive equations, possibility 1 and 2), and
the active rows give the torques, ``τ_a = M_ar q̈_r + M_ac q̈_c + b_a``. Everything is batched.

In the actuation-redundant case (q_c passive only, n_p < n_a) the remaining joints have a null space
the passive rows do not see: q̈_r = M_ur^# rhs + (I − M_ur^# M_ur) z. The paper takes z = 0, which
leaves that motion undamped (under the paper's disturbance APA's joint 3 swings to 235°);
``null_space_damping`` = k takes z = −k q̇_r, damping the redundant joints' motion without touching
the controlled ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PhaseStructure:
    """Index sets of one phase: free, controlled, remaining, free passive and free active joints."""

    n: int
    active: tuple
    controlled: tuple
    locked: tuple

    @property
    def free(self) -> list[int]:
        return [j for j in range(self.n) if j not in self.locked]

    @property
    def remaining(self) -> list[int]:
        return [j for j in self.free if j not in self.controlled]

    @property
    def passive_free(self) -> list[int]:
        return [j for j in self.free if not self.active[j]]

    @property
    def active_free(self) -> list[int]:
        return [j for j in self.free if self.active[j]]


def active_torques(nominal, ps: PhaseStructure, q: np.ndarray, qd: np.ndarray, qdd_c: np.ndarray,
                   extra_bias: np.ndarray | None = None, dynamics=None, null_space_damping: float = 0.0) -> np.ndarray:
    """Joint torques ``(B, n)`` (zero on passive and locked joints) realising ``qdd_c``.

    Parameters
    ----------
    nominal : NominalModel
        The model the controller believes in.
    ps : PhaseStructure
        The phase's index sets.
    q, qd : ndarray, shape (B, n)
        Measured state.
    qdd_c : ndarray, shape (B, len(ps.controlled))
        Desired accelerations of the controlled joints, in ``ps.controlled`` order.
    extra_bias : ndarray, shape (B, n), optional
        Added to b (e.g. a disturbance estimate); zero by default.
    dynamics : tuple, optional
        ``nominal.dynamics(q, qd, ps.free)`` when the caller has it already.
    null_space_damping : float
        k ≥ 0 (s⁻¹) of z = −k q̇_r in an actuation-redundant phase (0: the paper's z = 0).
    """
    free = ps.free
    B = q.shape[0]
    M, _, b = nominal.dynamics(q, qd, free) if dynamics is None else dynamics  # rows/cols in `free` order
    if extra_bias is not None:
        b = b + extra_bias[:, free]
    pos = {j: i for i, j in enumerate(free)}
    c = [pos[j] for j in ps.controlled]
    r = [pos[j] for j in ps.remaining]
    u = [pos[j] for j in ps.passive_free]
    a = [pos[j] for j in ps.active_free]
    qdd = np.zeros((B, len(free)))
    qdd[:, c] = qdd_c
    if r and u:
        rhs = -(np.einsum("bij,bj->bi", M[:, u][:, :, c], qdd_c) + b[:, u])
        M_ur = M[:, u][:, :, r]
        if len(u) == len(r):
            qdd[:, r] = np.linalg.solve(M_ur, rhs[..., None])[..., 0]
        else:  # actuation-redundant: minimum-norm solution plus the damped null-space motion
            pinv = np.linalg.pinv(M_ur)
            qdd[:, r] = np.einsum("bij,bj->bi", pinv, rhs)
            if null_space_damping:
                z = -null_space_damping * qd[:, np.asarray(free)[r]]
                null = np.eye(len(r)) - np.einsum("bij,bjk->bik", pinv, M_ur)
                qdd[:, r] += np.einsum("bij,bj->bi", null, z)
    tau = np.zeros((B, ps.n))
    tau[:, np.asarray(free)[a]] = np.einsum("bij,bj->bi", M[:, a], qdd) + b[:, a]
    return tau
