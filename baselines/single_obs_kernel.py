"""Observations → torques of a phase policy, compiled (numba): the ``predict`` path of the analytic laws.

The batched numpy path (:meth:`PhasePolicy.torques`) spends most of a single observation's time in
numpy's per-call overhead (about a hundred small array calls). This kernel computes the same
quantities with scalar loops in one compiled call: the body Jacobians and M, ∂M/∂q, C, b of
:class:`~robustarms.envs.nominal.NominalModel`, the control acceleration of the phase's law, and the
acceleration → torque map of :func:`~robustarms.baselines.underactuated.active_torques`. The laws:
``LINEAR`` (q̈_c = q̈_ref − G_p q̃ − G_d q̃̇ − G_i ∫q̃: PD, PID, Lin–Brandt) and ``HINF`` (Chen's law, with
the integral term T13 ∫q̃ of its integral form; see :class:`~robustarms.baselines.policies.HInfPolicy`). The
error integral is the policy's state, passed in per row (zeros for the memoryless laws). Tests check the
kernel against the numpy path to 1e-12.
"""

from __future__ import annotations

import os

import numpy as np

from robustarms.environment import settle_numba_cache
from robustarms.envs.observation import CONTROLLED, Q_REF, QD, QD_REF, QDD_REF, Q

try:
    from numba import njit
except ImportError:  # pragma: no cover - numba is a dependency; without it predict uses numpy
    njit = None

LINEAR, HINF = 0, 1


def _structure_arrays(st):
    """Index arrays of one phase: free joints, and positions in free order of c, r, u (passive), a (active)."""
    free = st.free
    pos = {j: i for i, j in enumerate(free)}
    idx = lambda js: np.array([pos[j] for j in js], np.int64)  # noqa: E731
    return (np.array(free, np.int64), np.array(st.controlled, np.int64), idx(st.controlled), idx(st.remaining),
            idx(st.passive_free), idx(st.active_free))


def _dynamics(q, qd, free, lever, later, mass, inertia, omega, friction, gravity):
    """(M, C, b) of the whole arm with the joints outside ``free`` at rest (full n × n)."""
    nb, n = lever.shape
    th = np.cumsum(q)
    c, s = np.cos(th), np.sin(th)
    Rc, Rs = np.zeros((nb, n)), np.zeros((nb, n))
    for b in range(nb):
        acc_c = acc_s = 0.0
        for a in range(n - 1, -1, -1):
            acc_c += lever[b, a] * c[a]
            acc_s += lever[b, a] * s[a]
            Rc[b, a], Rs[b, a] = acc_c, acc_s
    M = np.zeros((n, n))
    dM = np.zeros((n, n, n))  # dM[k, i, j] = ∂M_ij/∂q_k
    for b in range(nb):
        for i in range(n):
            for j in range(n):
                M[i, j] += mass[b] * (Rs[b, i] * Rs[b, j] + Rc[b, i] * Rc[b, j]) + inertia[b] * omega[b, i] * omega[b, j]
                for k in range(n):
                    lk = later[k, i]
                    # ∂jv_i/∂q_k = −(Rc, Rs)[later[k, i]], jv_j = (−Rs_j, Rc_j)
                    h = mass[b] * (Rc[b, lk] * Rs[b, j] - Rs[b, lk] * Rc[b, j])
                    dM[k, i, j] += h
                    dM[k, j, i] += h
    v = np.zeros(n)
    for j in free:
        v[j] = qd[j]
    C = np.zeros((n, n))
    for k in range(n):
        for j in range(n):
            acc = 0.0
            for i in range(n):
                acc += (dM[i, k, j] + dM[j, k, i] - dM[k, i, j]) * v[i]
            C[k, j] = 0.5 * acc
    bias = C @ v + v * friction
    if gravity != 0.0:
        for b in range(nb):
            for j in range(n):
                bias[j] += gravity * mass[b] * Rc[b, j]
    return M, C, bias


def _free_dynamics(q, qd, model, free):
    """(M, C, b) on the ``free`` joints, rows and columns in ``free`` order."""
    lever, later, mass, inertia, omega, friction, gravity = model
    M, C, bias = _dynamics(q, qd, free, lever, later, mass, inertia, omega, friction, gravity)
    nf = len(free)
    Mf, Cf, bf = np.empty((nf, nf)), np.empty((nf, nf)), np.empty(nf)
    for i in range(nf):
        bf[i] = bias[free[i]]
        for j in range(nf):
            Mf[i, j], Cf[i, j] = M[free[i], free[j]], C[free[i], free[j]]
    return Mf, Cf, bf


def _errors(q, qd, q_ref, qd_ref, qdd_ref, integral, ctrl):
    m = len(ctrl)
    e, ed, ref, ie = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    for i in range(m):
        e[i], ed[i], ref[i] = q[ctrl[i]] - q_ref[ctrl[i]], qd[ctrl[i]] - qd_ref[ctrl[i]], qdd_ref[ctrl[i]]
        ie[i] = integral[ctrl[i]]
    return e, ed, ref, ie


def _torques_from(n, Mf, bf, structure, qdd_c, qd, damping):
    """:func:`active_torques` for one state: passive rows fix q̈_r, active rows give τ."""
    free, ctrl, c, r, u, a = structure
    nf, m = len(free), len(ctrl)
    qdd = np.zeros(nf)
    for i in range(m):
        qdd[c[i]] = qdd_c[i]
    if len(r) > 0 and len(u) > 0:
        rhs = np.empty(len(u))
        Mur = np.empty((len(u), len(r)))
        for i in range(len(u)):
            acc = bf[u[i]]
            for j in range(m):
                acc += Mf[u[i], c[j]] * qdd_c[j]
            rhs[i] = -acc
            for j in range(len(r)):
                Mur[i, j] = Mf[u[i], r[j]]
        if len(u) == len(r):
            sol = np.linalg.solve(Mur, rhs)
        else:  # actuation-redundant: minimum norm plus the damped null-space motion z = −k q̇_r
            pinv = np.linalg.pinv(Mur)
            sol = pinv @ rhs
            if damping != 0.0:
                z = np.empty(len(r))
                for j in range(len(r)):
                    z[j] = -damping * qd[free[r[j]]]
                sol = sol + z - pinv @ (Mur @ z)
        for j in range(len(r)):
            qdd[r[j]] = sol[j]
    tau = np.zeros(n)
    for i in range(len(a)):
        acc = bf[a[i]]
        for j in range(nf):
            acc += Mf[a[i], j] * qdd[j]
        tau[free[a[i]]] = acc
    return tau


def _hinf_torques(q, qd, q_ref, qd_ref, qdd_ref, integral, model, structure, damping, T11, T12, T11_inv, R_inv,
                  T11_inv_T12, T13, T11_inv_T13):
    free, ctrl, c = structure[0], structure[1], structure[2]
    Mf, Cf, bf = _free_dynamics(q, qd, model, free)
    e, ed, ref, ie = _errors(q, qd, q_ref, qd_ref, qdd_ref, integral, ctrl)
    m = len(ctrl)
    z1 = T11 @ ed + T12 @ e + T13 @ ie
    Mcc, Ccc = np.empty((m, m)), np.empty((m, m))
    for i in range(m):
        for j in range(m):
            Mcc[i, j], Ccc[i, j] = Mf[c[i], c[j]], Cf[c[i], c[j]]
    inner = np.linalg.solve(Mcc, Ccc @ z1 + R_inv @ z1)
    qdd_c = ref - T11_inv_T12 @ ed - T11_inv_T13 @ e - T11_inv @ inner
    return _torques_from(len(q), Mf, bf, structure, qdd_c, qd, damping)


def _linear_torques(q, qd, q_ref, qd_ref, qdd_ref, integral, model, structure, damping, Gp, Gd, Gi):
    free, ctrl = structure[0], structure[1]
    Mf, _, bf = _free_dynamics(q, qd, model, free)
    e, ed, ref, ie = _errors(q, qd, q_ref, qd_ref, qdd_ref, integral, ctrl)
    return _torques_from(len(q), Mf, bf, structure, ref - Gp @ e - Gd @ ed - Gi @ ie, qd, damping)


def _hinf_rows(obs, integral, n, model, structure, damping, T11, T12, T11_inv, R_inv, T11_inv_T12, T13, T11_inv_T13):
    """:func:`_hinf_torques` of every row of ``obs`` (B, obs_dim; q, q̇, q_ref, q̇_ref, q̈_ref first) and of
    ``integral`` (B, n)."""
    out = np.empty((obs.shape[0], n))
    for b in range(obs.shape[0]):
        x = obs[b]
        out[b] = _hinf_torques(x[Q * n:QD * n], x[QD * n:Q_REF * n], x[Q_REF * n:QD_REF * n], x[QD_REF * n:QDD_REF * n],
                               x[QDD_REF * n:CONTROLLED * n], integral[b], model,
                               structure, damping, T11, T12, T11_inv, R_inv, T11_inv_T12, T13, T11_inv_T13)
    return out


def _linear_rows(obs, integral, n, model, structure, damping, Gp, Gd, Gi):
    """:func:`_linear_torques` of every row of ``obs`` and ``integral``."""
    out = np.empty((obs.shape[0], n))
    for b in range(obs.shape[0]):
        x = obs[b]
        out[b] = _linear_torques(x[Q * n:QD * n], x[QD * n:Q_REF * n], x[Q_REF * n:QD_REF * n],
                                 x[QD_REF * n:QDD_REF * n],
                                 x[QDD_REF * n:CONTROLLED * n], integral[b], model, structure, damping, Gp, Gd, Gi)
    return out


def _dynamics_rows(q, qd, model, free):
    """(M, C, b) on the ``free`` joints of every row of ``q``, ``qd`` (B, n): :meth:`NominalModel.dynamics`."""
    B, nf = q.shape[0], len(free)
    M, C, b = np.empty((B, nf, nf)), np.empty((B, nf, nf)), np.empty((B, nf))
    for i in range(B):
        M[i], C[i], b[i] = _free_dynamics(q[i], qd[i], model, free)
    return M, C, b


if njit is not None:
    settle_numba_cache(os.path.dirname(os.path.abspath(__file__)))
    _dynamics, _free_dynamics, _errors, _torques_from, _hinf_torques, _linear_torques = (
        njit(cache=True)(f) for f in (_dynamics, _free_dynamics, _errors, _torques_from, _hinf_torques, _linear_torques))
    _hinf_rows, _linear_rows, _dynamics_rows = (njit(cache=True)(f) for f in (_hinf_rows, _linear_rows, _dynamics_rows))


def dynamics_rows(nominal, q, qd, free, model=None):
    """``nominal.dynamics(q, qd, free)`` through the compiled kernel (a scalar loop per row; the numpy path
    where numba is missing). ``model``: ``nominal.body_arrays()`` when the caller keeps it."""
    if njit is None:
        return nominal.dynamics(q, qd, free)
    model = nominal.body_arrays() if model is None else model
    return _dynamics_rows(np.ascontiguousarray(q, float), np.ascontiguousarray(qd, float), model,
                          np.asarray(free, np.int64))


class SingleObsKernel:
    """The compiled path of one policy: per-phase arrays prepared once, ``torques(obs)`` per call."""

    available = njit is not None

    def __init__(self, policy, laws, mode: int):
        self.model = policy.nominal.body_arrays()
        self.structures = [_structure_arrays(st) for st in policy.structures]
        self.laws = [tuple(np.ascontiguousarray(x, float) for x in law) for law in laws]
        self.mode, self.sl, self.n_phases = int(mode), policy.layout.slices, len(policy.plan)
        self.damping = float(policy.null_space_damping)

    def torques_batch(self, obs: np.ndarray, integral: np.ndarray) -> np.ndarray:
        """Torques (B, n) of observations (B, obs_dim) and error integrals (B, n): one compiled call per
        phase present."""
        phase = np.rint(obs[:, self.sl["phase"].start]).astype(int)
        if np.any((phase < 0) | (phase >= self.n_phases)):
            raise ValueError(f"observation phase index must be in 0..{self.n_phases - 1}, found {np.unique(phase)}")
        n = self.sl["q"].stop
        rows_of = _hinf_rows if self.mode == HINF else _linear_rows
        if np.all(phase == phase[0]):  # the common case: every instance in the same phase
            return rows_of(obs, integral, n, self.model, self.structures[phase[0]], self.damping, *self.laws[phase[0]])
        tau = np.empty((len(obs), n))
        for k in np.unique(phase):  # a handful of phases, not a loop over the batch
            rows = phase == k
            tau[rows] = rows_of(np.ascontiguousarray(obs[rows]), np.ascontiguousarray(integral[rows]), n, self.model,
                                self.structures[k], self.damping, *self.laws[k])
        return tau

    def torques(self, obs: np.ndarray, integral: np.ndarray) -> np.ndarray:
        s = self.sl
        k = int(round(float(obs[s["phase"]][0])))
        if not 0 <= k < self.n_phases:
            raise ValueError(f"observation phase index must be in 0..{self.n_phases - 1}, found {k}")
        kernel = _hinf_torques if self.mode == HINF else _linear_torques
        return kernel(obs[s["q"]], obs[s["qd"]], obs[s["q_ref"]], obs[s["qd_ref"]], obs[s["qdd_ref"]], integral,
                      self.model, self.structures[k], self.damping, *self.laws[k])
