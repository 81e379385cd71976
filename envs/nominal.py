"""Batched rigid-body model of a planar revolute arm: M(q), C(q, q̇) (Christoffel), F(q̇), G(q).

This is what a model-based controller knows: it is built from :class:`ArmParams` (the nominal
parameters), never from the simulated plant. Every function takes a leading batch axis: ``q`` of
shape ``(n,)`` or ``(B, n)`` gives ``(n, n)`` or ``(B, n, n)``.

The model is derived from the body Jacobians, so it holds for any number of links: each point body
(link centre of mass, or the payload at the tip) contributes ``m Jvᵀ Jv + I Jwᵀ Jw`` to M, and C is
built from ∂M/∂q with Christoffel symbols, so that Ṁ − 2C is skew-symmetric.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .params import ArmParams


def _batch(x, n: int, name: str) -> tuple[np.ndarray, bool]:
    x = np.asarray(x, dtype=float)
    if x.ndim not in (1, 2) or x.shape[-1] != n:
        raise ValueError(f"{name}: expected shape ({n},) or (B, {n}) but found {x.shape}")
    return np.atleast_2d(x), x.ndim == 1


class NominalModel:
    """Dynamics ``τ = M(q) q̈ + C(q, q̇) q̇ + F(q̇) + G(q)`` of a planar arm, batched.

    Parameters
    ----------
    params : ArmParams
        Nominal parameters (load included as a point payload at the tip).

    Notes
    -----
    ``joints`` selects the free joints: the returned matrices are the rows and columns of those
    joints, the dynamics of the arm with every other joint locked (locked joints have q̇ = q̈ = 0,
    so the values passed for their velocities are ignored).
    """

    def __init__(self, params: ArmParams):
        self.params = params
        self.n = params.n
        # Point bodies as (link index, distance along the link, mass, rotational inertia).
        self._bodies = [(k, params.coms[k], params.masses[k], params.inertias[k]) for k in range(self.n)]
        if params.load_mass > 0 or params.load_inertia > 0:
            self._bodies.append((self.n - 1, params.lengths[-1], params.load_mass, params.load_inertia))
        # Λ[b, a]: lever of link a in body b's position; later[c, j] = max(c, j) (see _jacobians)
        self._lever = np.zeros((len(self._bodies), self.n))
        for b, (k, r, _, _) in enumerate(self._bodies):
            self._lever[b, :k] = params.lengths[:k]
            self._lever[b, k] = r
        self._later = np.maximum.outer(np.arange(self.n), np.arange(self.n))
        self._mass = np.array([b[2] for b in self._bodies])
        self._inertia = np.array([b[3] for b in self._bodies])
        # angular-velocity Jacobian rows (nb, n): a body on link k turns with joints 0..k
        self._omega = (np.arange(self.n)[None, :] <= np.array([b[0] for b in self._bodies])[:, None]).astype(float)

    def body_arrays(self) -> tuple:
        """The model as plain arrays, for compiled code: ``(lever, later, masses, inertias, omega,
        friction, gravity)`` — the lever matrix Λ (nb, n) of each point body, ``later[c, j] = max(c, j)``
        (int64), the bodies' masses and rotational inertias (nb,), their angular-velocity Jacobian rows
        (nb, n), the joints' viscous friction (n,) and the in-plane gravity (a float)."""
        return (self._lever, self._later.astype(np.int64), self._mass, self._inertia, self._omega,
                np.asarray(self.params.friction, float), float(self.params.gravity))

    def __repr__(self) -> str:
        return f"NominalModel(n={self.n}, load_mass={self.params.load_mass:.4g}, gravity={self.params.gravity})"

    # --- kinematics -------------------------------------------------------------------------
    def _angles(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        th = np.cumsum(q, axis=-1)  # absolute link angles θ_a = q_1 + … + q_a
        return np.cos(th), np.sin(th)

    def _jacobians(self, q: np.ndarray):
        """Linear-velocity Jacobians of every point body and their derivatives w.r.t. q.

        Returns ``jv`` of shape (nb, B, 2, n) and ``djv`` of shape (nb, B, n_c, 2, n) with
        ``djv[.., c, :, j] = ∂ jv[.., :, j] / ∂q_c``. With the lever Λ[b, a] of link a in body b's
        position (L_a before the body's link, its distance r on it, 0 after), column j of the Jacobian
        is Σ_{a≥j} Λ[b, a] (−sin θ_a, cos θ_a), and ∂/∂q_c of it is −Σ_{a≥max(j, c)} Λ[b, a] (cos θ_a, sin θ_a):
        reverse cumulative sums, no loop over bodies or links.
        """
        c, s = self._angles(q)  # (B, n)
        lc = self._lever[:, None, :] * c[None]  # (nb, B, n)
        ls = self._lever[:, None, :] * s[None]
        Rc = np.flip(np.cumsum(np.flip(lc, -1), -1), -1)  # Σ_{a≥j}
        Rs = np.flip(np.cumsum(np.flip(ls, -1), -1), -1)
        jv = np.stack([-Rs, Rc], axis=2)  # (nb, B, 2, n)
        djv = -np.stack([Rc[..., self._later], Rs[..., self._later]], axis=3)  # (nb, B, n_c, 2, n)
        return jv, djv

    # --- dynamics ---------------------------------------------------------------------------
    def _full_M_dM(self, q: np.ndarray):
        return self._mass_from(*self._jacobians(q))

    def _mass_from(self, jv: np.ndarray, djv: np.ndarray):
        m, inertia = self._mass, self._inertia
        w = self._omega
        M = np.einsum("b,bkxi,bkxj->kij", m, jv, jv) + np.einsum("b,bi,bj->ij", inertia, w, w)[None]
        dMh = np.einsum("b,bkcxi,bkxj->kcij", m, djv, jv)
        return M, dMh + np.swapaxes(dMh, -1, -2)

    @staticmethod
    def _select(A: np.ndarray, joints, axes: int) -> np.ndarray:
        if joints is None:
            return A
        idx = np.asarray(joints, dtype=int)
        for ax in range(A.ndim - axes, A.ndim):
            A = np.take(A, idx, axis=ax)
        return A

    def _check_joints(self, joints) -> Sequence[int] | None:
        if joints is None:
            return None
        js = list(joints)
        if not js or len(set(js)) != len(js) or any(not (0 <= j < self.n) for j in js):
            raise ValueError(f"joints: expected distinct indices in 0..{self.n - 1}, found {joints!r}")
        return js

    def M(self, q, joints=None) -> np.ndarray:
        """Mass matrix, ``(B, k, k)`` for ``k`` selected joints (all by default)."""
        q, single = _batch(q, self.n, "q")
        out = self._select(self._full_M_dM(q)[0], self._check_joints(joints), 2)
        return out[0] if single else out

    def dM(self, q) -> np.ndarray:
        """∂M/∂q, shape ``(B, n, n, n)`` with ``dM[b, c] = ∂M/∂q_c``."""
        q, single = _batch(q, self.n, "q")
        out = self._full_M_dM(q)[1]
        return out[0] if single else out

    def C(self, q, qd, joints=None) -> np.ndarray:
        """Coriolis/centripetal matrix from Christoffel symbols, so Ṁ − 2C is skew-symmetric."""
        q, single = _batch(q, self.n, "q")
        qd, _ = _batch(qd, self.n, "qd")
        js = self._check_joints(joints)
        out = self._select(self._christoffel(self._full_M_dM(q)[1], self._at_rest_outside(qd, js)), js, 2)
        return out[0] if single else out

    def _at_rest_outside(self, qd: np.ndarray, js) -> np.ndarray:
        """q̇ with the joints outside ``js`` (locked ones) set to zero: they do not move."""
        if js is None:
            return qd
        keep = np.zeros(self.n, bool)
        keep[js] = True
        return np.where(keep, qd, 0.0)

    @staticmethod
    def _christoffel(dM: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """C_kj = ½ Σ_i (∂_i M_kj + ∂_j M_ki − ∂_k M_ij) q̇_i, with dM[b, c, i, j] = ∂M_ij/∂q_c."""
        return 0.5 * (np.einsum("bikj,bi->bkj", dM, qd) + np.einsum("bjki,bi->bkj", dM, qd)
                      - np.einsum("bkij,bi->bkj", dM, qd))

    def F(self, qd, joints=None) -> np.ndarray:
        """Viscous friction torques ``f ⊙ q̇``."""
        qd, single = _batch(qd, self.n, "qd")
        out = self._select(qd * np.asarray(self.params.friction), self._check_joints(joints), 1)
        return out[0] if single else out

    def G(self, q, joints=None) -> np.ndarray:
        """Gravity torques (zero for a horizontal arm); gravity acts along −y of the arm's plane."""
        q, single = _batch(q, self.n, "q")
        if self.params.gravity == 0.0:
            out = np.zeros_like(q)
        else:
            jv, _ = self._jacobians(q)
            out = self.params.gravity * np.einsum("b,bkj->kj", self._mass, jv[:, :, 1, :])
        out = self._select(out, self._check_joints(joints), 1)
        return out[0] if single else out

    def bias(self, q, qd, joints=None) -> np.ndarray:
        """``C(q, q̇) q̇ + F(q̇) + G(q)`` on the selected joints (locked joints at rest)."""
        q2, single = _batch(q, self.n, "q")
        qd2, _ = _batch(qd, self.n, "qd")
        out = self.dynamics(q2, qd2, joints)[2]
        return out[0] if single else out

    def dynamics(self, q, qd, joints=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M, C, b)`` on the selected joints from one pass over the Jacobians (the controllers' hot path).

        Same values as :meth:`M`, :meth:`C` and :meth:`bias`; batched only (``q``, ``qd`` of shape (B, n)).
        """
        q, _ = _batch(q, self.n, "q")
        qd, _ = _batch(qd, self.n, "qd")
        js = self._check_joints(joints)
        qd = self._at_rest_outside(qd, js)
        jv, djv = self._jacobians(q)
        M, dM = self._mass_from(jv, djv)
        C = self._christoffel(dM, qd)
        b = np.einsum("bkj,bj->bk", C, qd) + qd * np.asarray(self.params.friction)
        if self.params.gravity != 0.0:
            b = b + self.params.gravity * np.einsum("b,bkj->kj", self._mass, jv[:, :, 1, :])
        return self._select(M, js, 2), self._select(C, js, 2), self._select(b, js, 1)

    def kinetic_energy(self, q, qd) -> np.ndarray:
        """½ q̇ᵀ M(q) q̇, shape ``(B,)`` (or a scalar for one state)."""
        q2, single = _batch(q, self.n, "q")
        qd2, _ = _batch(qd, self.n, "qd")
        e = 0.5 * np.einsum("bi,bij,bj->b", qd2, self.M(q2), qd2)
        return e[0] if single else e
