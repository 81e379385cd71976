"""Analytic policies with stable-baselines3's call shape, batched over observations.

A policy reads only the observation and what the task declares (``env.unwrapped``: the nominal
model, the phase plan's joint sets, which joints are active, the torque limits) — never the true
plant, the drawn load or the disturbance. Each computes a control acceleration of the controlled
joints, which :func:`active_torques` turns into torques of the active joints.
"""

from __future__ import annotations

import numpy as np

from .hinf_design import hinf_design
from .underactuated import PhaseStructure, active_torques


class PhasePolicy:
    """Base: split the observation, group a batch by phase, acceleration → torque → action."""

    def __init__(self, env):
        u = env.unwrapped
        self.nominal, self.layout, self.plan = u.nominal, u.layout, u.plan
        self.active, self.torque_limits, self.n = np.asarray(u.active), np.asarray(u.torque_limits), u.n
        self.structures = [PhaseStructure(u.n, tuple(self.active), ph.controlled, ph.locked) for ph in u.plan]

    @classmethod
    def from_env(cls, env, **kwargs):
        return cls(env, **kwargs)

    def acceleration(self, k: int, e, ed, qdd_ref, q, qd, dynamics) -> np.ndarray:
        """Control acceleration (B, n_c) of phase ``k``'s controlled joints; e = q − q_ref on them.

        ``dynamics`` is ``nominal.dynamics(q, qd, free)``: (M, C, b) on the phase's free joints.
        """
        raise NotImplementedError

    def torques(self, obs) -> np.ndarray:
        """Joint torques (B, n) or (n,) for observations (B, obs_dim) or (obs_dim,)."""
        s = self.layout.split(obs)
        single = np.ndim(obs) == 1
        s = {k: np.atleast_2d(v) for k, v in s.items()}
        phase = np.rint(s["phase"][:, 0]).astype(int)
        if np.any((phase < 0) | (phase >= len(self.plan))):
            raise ValueError(f"observation phase index must be in 0..{len(self.plan) - 1}, found {np.unique(phase)}")
        tau = np.zeros((len(phase), self.n))
        for k in np.unique(phase):  # a handful of phases, not a loop over the batch
            rows = phase == k
            c = list(self.plan[k].controlled)
            q, qd = s["q"][rows], s["qd"][rows]
            e, ed = q[:, c] - s["q_ref"][rows][:, c], qd[:, c] - s["qd_ref"][rows][:, c]
            dyn = self.nominal.dynamics(q, qd, self.structures[k].free)  # locked joints' q̇ ignored there
            qdd_c = self.acceleration(k, e, ed, s["qdd_ref"][rows][:, c], q, qd, dyn)
            tau[rows] = active_torques(self.nominal, self.structures[k], q, qd, qdd_c, dynamics=dyn)
        return tau[0] if single else tau

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        """SB3's signature: normalized actions of the active joints, clipped to [-1, 1]."""
        tau = self.torques(observation)
        action = np.clip(tau[..., self.active] / self.torque_limits[self.active], -1.0, 1.0)
        return action.astype(np.float32), state


class PDPolicy(PhasePolicy):
    """Computed-torque PD: q̈_c = q̈_ref − Kd ė − Kp e with the nominal model (ω_n = 10 rad/s, ζ = 1)."""

    def __init__(self, env, kp: float = 100.0, kd: float = 20.0):
        super().__init__(env)
        self.kp, self.kd = float(kp), float(kd)

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics):
        return qdd_ref - self.kd * ed - self.kp * e


# (γ, Q1, Q2, R) per phase, each a multiple of the identity (Siqueira & Terra Section 5; DESIGN.md §5).
# PAP's repositioning phase has no weights in the paper; it uses those of the same joint's last phase.
PAPER_WEIGHTS = {
    "AAA": [(3.0, 1.0, 2.0, 5.0)],
    "APA": [(4.0, 1.0, 4.0, 5.0), (4.5, 1.0, 4.0, 5.0)],
    "PAP": [(5.0, 0.8, 1.5, 5.0), (3.0, 1.0, 2.2, 5.0), (5.0, 0.5, 3.0, 5.0), (3.0, 1.0, 2.2, 5.0)],
}
# For configurations the paper does not cover (AAP, PAA, APP, PPA). APA's weights (4, 1, 4, 5) left
# PAA 1.2° and APP 4.3° short of the set-point; with R = 1 and Q2 = 8 they end within 0.07° and 0.26°.
DEFAULT_WEIGHTS = (4.0, 1.0, 8.0, 1.0)


class HInfPolicy(PhasePolicy):
    """Chen's nonlinear H∞ law on the controlled block (Siqueira & Terra, Sections 3–4).

    With x̃ = [q̃̇; q̃] and z1 = T11 q̃̇ + T12 q̃: u = −R⁻¹ z1 and
    q̈_c = q̈_ref − T11⁻¹T12 q̃̇ − T11⁻¹ M_cc⁻¹ (C_cc z1 − u); the closed loop is
    M_cc ż1 + (C_cc + R⁻¹) z1 = d.

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    weights : list of (gamma, Q1, Q2, R), optional
        One tuple per phase (scalars multiply the identity, or matrices). Default: the paper's
        weights where the paper gives them (AAA, APA, PAP), else ``DEFAULT_WEIGHTS``.
    """

    def __init__(self, env, weights=None):
        super().__init__(env)
        u = env.unwrapped
        if weights is None:
            key = getattr(u, "config", None) if u.n == 3 else "AAA"
            paper = PAPER_WEIGHTS.get(key)
            weights = paper if paper is not None and len(paper) == len(self.plan) else [DEFAULT_WEIGHTS] * len(self.plan)
        if len(weights) != len(self.plan):
            raise ValueError(f"weights: expected one (gamma, Q1, Q2, R) per phase ({len(self.plan)}) but found {len(weights)}")
        self.weights = list(weights)
        self.designs = []
        for ph, (g, q1, q2, r) in zip(self.plan, self.weights, strict=True):
            m = len(ph.controlled)
            eye = np.eye(m)
            Q1, Q2, R = (x * eye if np.ndim(x) == 0 else np.asarray(x, float) for x in (q1, q2, r))
            T0, K = hinf_design(g, Q1, Q2, R)
            T11, T12 = T0[:m, :m], T0[:m, m:]
            self.designs.append({"gamma": g, "Q1": Q1, "Q2": Q2, "R": R, "T0": T0, "K": K,
                                 "T11_inv": np.linalg.inv(T11), "T11": T11, "T12": T12, "R_inv": np.linalg.inv(R)})

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics):
        d, c = self.designs[k], list(self.plan[k].controlled)
        free = self.structures[k].free
        pos = [free.index(j) for j in c]
        M = dynamics[0][:, pos][:, :, pos]
        C = dynamics[1][:, pos][:, :, pos]
        z1 = ed @ d["T11"].T + e @ d["T12"].T
        inner = np.linalg.solve(M, (np.einsum("bij,bj->bi", C, z1) + z1 @ d["R_inv"].T)[..., None])[..., 0]
        return qdd_ref - ed @ (d["T11_inv"] @ d["T12"]).T - inner @ d["T11_inv"].T


class LinBrandtPolicy(PhasePolicy):
    """Lin & Brandt's robust LQR: τ = M_o u + N_o with u = q̈_ref − G [q̃; q̃̇] on the controlled joints.

    M_o and N_o are the nominal model at ``design_load`` (the paper's ε = 1, the top of the load's
    domain [0, 1]), so that h = M⁻¹M_o − I ≥ 0 for every load; never the load an episode drew.
    Underactuated phases reach the torques through the same acceleration → torque map as the H∞ law.

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    P : array_like or list of array_like, optional
        Quadratic bound of the uncertainty, one (2n_c, 2n_c) matrix per phase or one for all. Default:
        the paper's P on the SCARA; elsewhere P = 0 (plain LQR) until P is computed from the model.
    design_load : float
        Load ε of M_o and N_o (1.0).
    """

    def __init__(self, env, P=None, design_load: float = 1.0):
        super().__init__(env)
        from robustarms.envs import NominalModel

        from .lin_brandt import PAPER_P, lin_brandt_design

        u = env.unwrapped
        self.nominal = NominalModel(u.robot.plant(float(design_load), plane=u.plane))
        if P is None:
            P = PAPER_P if u.robot.name == "SCARA" else None
        Ps = P if isinstance(P, (list, tuple)) else [P] * len(self.plan)
        if len(Ps) != len(self.plan):
            raise ValueError(f"P: expected one matrix per phase ({len(self.plan)}) but found {len(Ps)}")
        self.gains = []
        for ph, Pk in zip(self.plan, Ps, strict=True):
            m = len(ph.controlled)
            self.gains.append(lin_brandt_design(np.zeros((2 * m, 2 * m)) if Pk is None else Pk))

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics):
        return qdd_ref - np.concatenate([e, ed], axis=1) @ self.gains[k].T
