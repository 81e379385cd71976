"""Chen's nonlinear H∞ design for robot tracking (Siqueira & Terra, Section 4; misprints corrected).

Given γ, Q = [[Q1ᵀQ1, Q12], [Q12ᵀ, Q2ᵀQ2]] and R, the design returns

    T0 = [[R1ᵀQ1, R1ᵀQ2], [0, I]],   R1ᵀR1 = (R⁻¹ − γ⁻²I)⁻¹ (Cholesky),
    K  = ½(Q1ᵀQ2 + Q2ᵀQ1) − ½(Q12ᵀ + Q12)

(the seed prints a minus inside the first bracket, which gives K = 0 for its own weights), and
refuses unless R < γ²I and K > 0. :func:`hinf_integral_design` is the same design on the
integral-augmented state x̃ = [q̃̇; q̃; ∫q̃] (derivation in docs/design.md §5).
"""

from __future__ import annotations

import numpy as np


def _square(name: str, A, n: int | None = None) -> np.ndarray:
    A = np.atleast_2d(np.asarray(A, dtype=float))
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"{name}: expected a square matrix but found shape {A.shape}")
    if n is not None and A.shape != (n, n):
        raise ValueError(f"{name}: expected ({n}, {n}) but found {A.shape}")
    if not np.all(np.isfinite(A)):
        raise ValueError(f"{name}: entries must be finite")
    return A


def hinf_design(gamma: float, Q1, Q2, R, Q12=None) -> tuple[np.ndarray, np.ndarray]:
    """Chen et al.'s H∞ tracking design.

    Parameters
    ----------
    gamma : float
        Attenuation level γ > 0.
    Q1, Q2 : array_like, shape (n, n)
        Factors of the diagonal blocks of the state weight Q (scalars allowed for n = 1).
    R : array_like, shape (n, n)
        Symmetric positive definite control weight with R < γ²I.
    Q12 : array_like, shape (n, n), optional
        Off-diagonal block of Q (zero by default).

    Returns
    -------
    T0 : ndarray, shape (2n, 2n)
        The state transformation [[T11, T12], [0, I]].
    K : ndarray, shape (n, n)
        The positive definite matrix of the storage function.

    Raises
    ------
    ValueError
        Naming the violated condition: γ > 0, shapes, symmetry of R, R > 0, R < γ²I, K > 0.
    """
    R = _check_gamma_R(gamma, R)
    n = R.shape[0]
    Q1, Q2 = _square("Q1", Q1, n), _square("Q2", Q2, n)
    Q12 = np.zeros((n, n)) if Q12 is None else _square("Q12", Q12, n)
    K = 0.5 * (Q1.T @ Q2 + Q2.T @ Q1) - 0.5 * (Q12.T + Q12)
    eig_K = np.linalg.eigvalsh(0.5 * (K + K.T))
    if not np.allclose(K, K.T) or eig_K.min() <= 0:
        raise ValueError(f"condition K > 0 violated: K = ½(Q1ᵀQ2 + Q2ᵀQ1) − ½(Q12ᵀ + Q12) has smallest "
                         f"eigenvalue {eig_K.min():.4g}")
    R1 = _r1(gamma, R)
    T0 = np.block([[R1.T @ Q1, R1.T @ Q2], [np.zeros((n, n)), np.eye(n)]])
    return T0, K


def _check_gamma_R(gamma, R) -> np.ndarray:
    if not (np.isfinite(gamma) and gamma > 0):
        raise ValueError(f"gamma must be a finite number > 0, found {gamma!r}")
    R = _square("R", R)
    if not np.allclose(R, R.T, rtol=1e-12, atol=1e-12):
        raise ValueError("R must be symmetric")
    eig_R = np.linalg.eigvalsh(R)
    if eig_R.min() <= 0:
        raise ValueError(f"R must be positive definite (smallest eigenvalue {eig_R.min():.4g})")
    if eig_R.max() >= gamma**2:
        raise ValueError(f"condition R < γ²I violated: largest eigenvalue of R is {eig_R.max():.4g} "
                         f">= γ² = {gamma**2:.4g}")
    return R


def _r1(gamma, R) -> np.ndarray:
    """Upper-triangular R1 with R1ᵀR1 = (R⁻¹ − γ⁻²I)⁻¹."""
    X = np.linalg.inv(np.linalg.inv(R) - np.eye(len(R)) / gamma**2)
    return np.linalg.cholesky(0.5 * (X + X.T)).T


def hinf_integral_design(gamma: float, Q1, Q2, Q3, R) -> tuple[np.ndarray, np.ndarray]:
    """Chen's H∞ tracking design with integral action, on x̃ = [q̃̇; q̃; ∫q̃] (docs/design.md §5).

    With Q = diag(Q1ᵀQ1, Q2ᵀQ2, Q3ᵀQ3), S2 the upper Cholesky factor of
    S2ᵀS2 = Q2ᵀQ2 + Q1ᵀQ3 + Q3ᵀQ1 and R1ᵀR1 = (R⁻¹ − γ⁻²I)⁻¹:

        T0 = [[R1ᵀQ1, R1ᵀS2, R1ᵀQ3], [0, I, 0], [0, 0, I]],
        Y  = [[S2ᵀQ1, Q1ᵀQ3], [Q3ᵀQ1, S2ᵀQ3]],

    and the storage V = ½ z1ᵀ M z1 + ½ wᵀ Y w (z1 = T0[:n] x̃, w = [q̃; ∫q̃]) gives
    V̇ ≤ ½γ²dᵀd − ½(x̃ᵀQx̃ + uᵀRu) for u = −R⁻¹z1. Refused unless R < γ²I, S2ᵀS2 > 0, and Y is
    symmetric and positive definite.

    Returns
    -------
    T0 : ndarray, shape (3n, 3n)
    Y : ndarray, shape (2n, 2n)
    """
    R = _check_gamma_R(gamma, R)
    n = R.shape[0]
    Q1, Q2, Q3 = (_square(name, A, n) for name, A in (("Q1", Q1), ("Q2", Q2), ("Q3", Q3)))
    S = Q2.T @ Q2 + Q1.T @ Q3 + Q3.T @ Q1
    eig_S = np.linalg.eigvalsh(0.5 * (S + S.T))
    if eig_S.min() <= 0:
        raise ValueError(f"condition Q2ᵀQ2 + Q1ᵀQ3 + Q3ᵀQ1 > 0 violated: smallest eigenvalue {eig_S.min():.4g}")
    S2 = np.linalg.cholesky(0.5 * (S + S.T)).T
    Y = np.block([[S2.T @ Q1, Q1.T @ Q3], [Q3.T @ Q1, S2.T @ Q3]])
    if not np.allclose(Y, Y.T, rtol=1e-10, atol=1e-12):
        raise ValueError("condition Y = [[S2ᵀQ1, Q1ᵀQ3], [Q3ᵀQ1, S2ᵀQ3]] symmetric violated: S2ᵀQ1 and S2ᵀQ3 must be "
                         "symmetric (true for weights that are multiples of the identity)")
    eig_Y = np.linalg.eigvalsh(0.5 * (Y + Y.T))
    if eig_Y.min() <= 0:
        raise ValueError(f"condition Y > 0 violated: Y = [[S2ᵀQ1, Q1ᵀQ3], [Q3ᵀQ1, S2ᵀQ3]] has smallest eigenvalue "
                         f"{eig_Y.min():.4g}")
    R1 = _r1(gamma, R)
    Z, eye = np.zeros((n, n)), np.eye(n)
    T0 = np.block([[R1.T @ Q1, R1.T @ S2, R1.T @ Q3], [Z, eye, Z], [Z, Z, eye]])
    return T0, Y
