"""Chen's nonlinear H∞ design for robot tracking (Siqueira & Terra, Section 4; misprints corrected).

Given γ, Q = [[Q1ᵀQ1, Q12], [Q12ᵀ, Q2ᵀQ2]] and R, the design returns

    T0 = [[R1ᵀQ1, R1ᵀQ2], [0, I]],   R1ᵀR1 = (R⁻¹ − γ⁻²I)⁻¹ (Cholesky),
    K  = ½(Q1ᵀQ2 + Q2ᵀQ1) − ½(Q12ᵀ + Q12)

(the seed prints a minus inside the first bracket, which gives K = 0 for its own weights), and
refuses unless R < γ²I and K > 0.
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
    if not (np.isfinite(gamma) and gamma > 0):
        raise ValueError(f"gamma must be a finite number > 0, found {gamma!r}")
    R = _square("R", R)
    n = R.shape[0]
    Q1, Q2 = _square("Q1", Q1, n), _square("Q2", Q2, n)
    Q12 = np.zeros((n, n)) if Q12 is None else _square("Q12", Q12, n)
    if not np.allclose(R, R.T, rtol=1e-12, atol=1e-12):
        raise ValueError("R must be symmetric")
    eig_R = np.linalg.eigvalsh(R)
    if eig_R.min() <= 0:
        raise ValueError(f"R must be positive definite (smallest eigenvalue {eig_R.min():.4g})")
    if eig_R.max() >= gamma**2:
        raise ValueError(f"condition R < γ²I violated: largest eigenvalue of R is {eig_R.max():.4g} "
                         f">= γ² = {gamma**2:.4g}")
    K = 0.5 * (Q1.T @ Q2 + Q2.T @ Q1) - 0.5 * (Q12.T + Q12)
    eig_K = np.linalg.eigvalsh(0.5 * (K + K.T))
    if not np.allclose(K, K.T) or eig_K.min() <= 0:
        raise ValueError(f"condition K > 0 violated: K = ½(Q1ᵀQ2 + Q2ᵀQ1) − ½(Q12ᵀ + Q12) has smallest "
                         f"eigenvalue {eig_K.min():.4g}")
    X = np.linalg.inv(np.linalg.inv(R) - np.eye(n) / gamma**2)
    R1 = np.linalg.cholesky(0.5 * (X + X.T)).T  # upper triangular, R1ᵀR1 = X
    T0 = np.block([[R1.T @ Q1, R1.T @ Q2], [np.zeros((n, n)), np.eye(n)]])
    return T0, K
