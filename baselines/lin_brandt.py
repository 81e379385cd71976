"""Lin & Brandt's robust control by an optimal-control (LQR) approach.

With x = [q; q̇] (tracking: errors) and the control u = M_o⁻¹(τ − N_o), the arm is
ẋ = Ax + B(u + h(x)u) + Bf(x), A = [[0, I], [0, 0]], B = [0; I], h = M⁻¹M_o − I ≥ 0. If
f(x)ᵀf(x) ≤ xᵀPx on the feasible region, the LQR law for ẋ = Ax + Bu with cost
∫ xᵀ(P + I)x + uᵀu dt is robust: u = −BᵀSx with AᵀS + SA + P + I − SBBᵀS = 0 (γ = 1).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_continuous_are

# Section V: the quadratic bound of the SCARA's uncertainty over its feasible region.
PAPER_P = np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 218, 24], [0, 0, 24, 7]], dtype=float)


def lin_brandt_design(P, gamma: float = 1.0) -> np.ndarray:
    """Gain G of Lin & Brandt's robust law u = −G x, x = [q; q̇].

    Parameters
    ----------
    P : array_like, shape (2n, 2n)
        Symmetric positive semi-definite bound, f(x)ᵀf(x) ≤ xᵀPx.
    gamma : float
        Control weight (the paper takes γ = 1): cost ∫ xᵀ(P + I)x + γ²uᵀu dt.

    Returns
    -------
    G : ndarray, shape (n, 2n)
        ``u = −G x`` with ``G = γ⁻² BᵀS``.
    """
    P = np.atleast_2d(np.asarray(P, dtype=float))
    if P.ndim != 2 or P.shape[0] != P.shape[1] or P.shape[0] % 2:
        raise ValueError(f"P: expected a (2n, 2n) matrix but found shape {P.shape}")
    if not np.all(np.isfinite(P)) or not np.allclose(P, P.T, atol=1e-12 * max(1.0, np.abs(P).max())):
        raise ValueError("P must be finite and symmetric")
    if np.linalg.eigvalsh(P).min() < -1e-9 * max(1.0, np.abs(P).max()):
        raise ValueError(f"P must be positive semi-definite (smallest eigenvalue {np.linalg.eigvalsh(P).min():.4g})")
    if not (np.isfinite(gamma) and gamma != 0):
        raise ValueError(f"gamma must be a finite non-zero number, found {gamma!r}")
    n = P.shape[0] // 2
    A = np.block([[np.zeros((n, n)), np.eye(n)], [np.zeros((n, n)), np.zeros((n, n))]])
    B = np.vstack([np.zeros((n, n)), np.eye(n)])
    S = solve_continuous_are(A, B, P + np.eye(2 * n), gamma**2 * np.eye(n))
    return B.T @ S / gamma**2
