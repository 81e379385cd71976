"""Lin & Brandt's robust control by an optimal-control (LQR) approach.

With x = [q; q̇] (tracking: errors) and the control u = M_o⁻¹(τ − N_o), the arm is
ẋ = Ax + B(u + h(x)u) + Bf(x), A = [[0, I], [0, 0]], B = [0; I], h = M⁻¹M_o − I ≥ 0. If
f(x)ᵀf(x) ≤ xᵀPx on the feasible region, the LQR law for ẋ = Ax + Bu with cost
∫ xᵀ(P + I)x + uᵀu dt is robust: u = −BᵀSx with AᵀS + SA + P + I − SBBᵀS = 0.
:func:`uncertainty_bound` computes P from the model for any environment.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_continuous_are

# Section V: the quadratic bound of the SCARA's uncertainty over its feasible region.
PAPER_P = np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 218, 24], [0, 0, 24, 7]], dtype=float)


def lin_brandt_design(P, W=None) -> np.ndarray:
    """Gain G of Lin & Brandt's robust law u = −G x, x = [q; q̇].

    Solves AᵀS + SA + P + W − SBBᵀS = 0 (LQR for ẋ = Ax + Bu with cost ∫ xᵀ(P + W)x + uᵀu) and
    returns G = BᵀS. The paper takes W = I. Its Lyapunov argument holds for any W > 0: with
    2xᵀSBf ≤ |BᵀSx|² + fᵀf ≤ |BᵀSx|² + xᵀPx and h ≥ 0, V = xᵀSx has V̇ ≤ −xᵀWx. A larger W makes
    the loop faster (for a double integrator and P = 0, W = diag(ω⁴I, 2ω²I) gives q̈ = −ω²q − 2ωq̇).

    Parameters
    ----------
    P : array_like, shape (2n, 2n)
        Symmetric positive semi-definite bound, f(x)ᵀf(x) ≤ xᵀPx.
    W : array_like, shape (2n, 2n), optional
        Symmetric positive definite state weight; default the identity (the paper's).

    Returns
    -------
    G : ndarray, shape (n, 2n)
    """
    P = _symmetric("P", P)
    if P.shape[0] % 2:
        raise ValueError(f"P: expected a (2n, 2n) matrix but found shape {P.shape}")
    n = P.shape[0] // 2
    W = np.eye(2 * n) if W is None else _symmetric("W", W)
    if W.shape != P.shape:
        raise ValueError(f"W: expected {P.shape} but found {W.shape}")
    if np.linalg.eigvalsh(P).min() < -1e-9 * max(1.0, np.abs(P).max()):
        raise ValueError(f"P must be positive semi-definite (smallest eigenvalue {np.linalg.eigvalsh(P).min():.4g})")
    if np.linalg.eigvalsh(W).min() <= 0:
        raise ValueError(f"W must be positive definite (smallest eigenvalue {np.linalg.eigvalsh(W).min():.4g})")
    A = np.block([[np.zeros((n, n)), np.eye(n)], [np.zeros((n, n)), np.zeros((n, n))]])
    B = np.vstack([np.zeros((n, n)), np.eye(n)])
    S = solve_continuous_are(A, B, P + W, np.eye(n))
    return B.T @ S


def state_weight(n: int, omega: float) -> np.ndarray:
    """W = diag(ω⁴ I, 2ω² I): with P = 0 the loop is q̈ = −ω²q̃ − 2ωq̃̇ (critically damped at ω rad/s)."""
    if not (np.isfinite(omega) and omega > 0):
        raise ValueError(f"omega must be a finite number > 0, found {omega!r}")
    return np.diag(np.r_[np.full(n, omega**4), np.full(n, 2 * omega**2)])


def _symmetric(name: str, X) -> np.ndarray:
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.ndim != 2 or X.shape[0] != X.shape[1]:
        raise ValueError(f"{name}: expected a (2n, 2n) matrix but found shape {X.shape}")
    if not np.all(np.isfinite(X)) or not np.allclose(X, X.T, atol=1e-12 * max(1.0, np.abs(X).max())):
        raise ValueError(f"{name} must be finite and symmetric")
    return X


def uncertainty(robot, structure, q, qd, load: float, design_load: float = 1.0, plane: str = "horizontal"):
    """Lin & Brandt's f(x): the controlled joints' acceleration of the true plant under u = 0.

    τ is the acceleration → torque map of the design model (load ``design_load``) for q̈_c = 0, applied
    to the plant with load ``load``; for a fully actuated arm f = M⁻¹(N_o − N). Batched: ``q``, ``qd``
    of shape (B, n) give (B, n_c). Gravity is taken out on a vertical arm (see :func:`uncertainty_bound`).
    """
    from robustarms.envs.nominal import NominalModel

    from .underactuated import active_torques

    design = NominalModel(robot.plant(float(design_load), plane=plane))
    true = NominalModel(robot.plant(float(load), plane=plane))
    q, qd = np.atleast_2d(q).astype(float), np.atleast_2d(qd).astype(float)
    free, c = structure.free, list(structure.controlled)
    tau = active_torques(design, structure, q, qd, np.zeros((len(q), len(c))))
    M, _, b = true.dynamics(q, qd, free)
    if plane == "vertical":  # the gravity mismatch is not a quadratic form in x
        b = b - true.G(q, free) + design.G(q, free)
    qdd = np.linalg.solve(M, (tau[:, free] - b)[..., None])[..., 0]
    return qdd[:, [free.index(j) for j in c]]


def uncertainty_bound(robot, structure, design_load: float = 1.0, loads=(0.0, 1.0), speed: float = 2.0,
                      angles=(-np.pi, np.pi), n_samples: int = 4000, plane: str = "horizontal",
                      seed: int = 0) -> np.ndarray:
    """Quadratic bound P of Lin & Brandt's uncertainty f(x), computed from the model by sampling.

    f(x) is :func:`uncertainty`, sampled over ε on an 11-point grid of ``loads``, joint angles
    uniform in the ``angles`` box (the paper's [−π, π] by default) and controlled-joint speeds uniform
    in [−``speed``, ``speed``] rad/s; the other free joints are at rest (their motion is the task's,
    not the uncertainty's). As in the paper's P, the bound is on the velocity block: f vanishes at
    rest on a horizontal arm and grows with q̇ (Coriolis and centripetal terms of the load).
    P_v = c·S with the shape S = mean_i(|f_i|² v_i v_iᵀ / |v_i|⁴) + 1e-9·I and
    c = max_i |f_i|² / v_iᵀ S v_i, so that f_iᵀf_i ≤ x_iᵀ P x_i holds on every sample (a sampled
    bound, not a proof between samples). Gravity is left out: on a vertical arm (G_o − G)(q) does
    not vanish at rest, so no bound of this form exists.

    Parameters
    ----------
    robot : Robot
        ``UARM2`` or ``SCARA`` (``robustarms.envs.params``).
    structure : PhaseStructure
        The phase's joint sets (``PhaseStructure(n, active, controlled, locked)``).
    design_load, loads, speed, angles, n_samples, plane, seed
        Load of M_o and N_o; the (low, high) load range; the speed box (rad/s); the (low, high) angle
        box (rad, scalars or per joint); sampled states per load; the arm's plane; the sampling seed.
        In an underactuated phase f passes through M_ur⁻¹, which is singular where the coupling of
        the passive joint changes sign, so there the box must be the task's workspace, not [−π, π].

    Returns
    -------
    P : ndarray, shape (2 n_c, 2 n_c)
        Zero position block, velocity block P_v, for x = [q̃_c; q̃̇_c].

    Notes
    -----
    On the SCARA with a 1.4 rad/s box this gives P_v ≈ [[211, 25], [25, 77]] against the paper's
    [[218, 24], [24, 7]]: the same size in the first joint; the paper does not say how it bounded the second.
    """
    lo, hi = (float(v) for v in loads)
    if not (np.isfinite(speed) and speed > 0) or not (0 <= lo <= hi) or int(n_samples) < 1:
        raise ValueError(f"need speed > 0, 0 <= loads[0] <= loads[1] and n_samples >= 1; found {speed}, {loads}, {n_samples}")
    a_lo, a_hi = (np.broadcast_to(np.asarray(a, float), (structure.n,)) for a in angles)
    if not np.all(a_lo <= a_hi):
        raise ValueError(f"angles: expected low <= high on every joint, found {angles!r}")
    rng = np.random.default_rng(seed)
    c = list(structure.controlled)
    F, V = [], []
    for eps in np.linspace(lo, hi, 11):
        q = rng.uniform(a_lo, a_hi, (int(n_samples), structure.n))
        qd = np.zeros_like(q)
        qd[:, c] = rng.uniform(-speed, speed, (int(n_samples), len(c)))
        F.append(uncertainty(robot, structure, q, qd, eps, design_load, plane))
        V.append(qd[:, c])
    F, V = np.concatenate(F), np.concatenate(V)
    f2, v2 = np.sum(F**2, axis=1), np.sum(V**2, axis=1)
    S = np.einsum("i,ij,ik->jk", f2 / np.maximum(v2, 1e-12) ** 2, V, V) / len(F) + 1e-9 * np.eye(len(c))
    scale = np.max(f2 / np.einsum("ij,jk,ik->i", V, S, V))
    m = len(c)
    P = np.zeros((2 * m, 2 * m))
    P[m:, m:] = scale * S
    return 0.5 * (P + P.T)
