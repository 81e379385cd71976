"""Slotine–Li adaptive computed torque for the unknown load (the SCARA's ε, the UArm II's payload).

The payload is a point mass m_L with rotational inertia J_L at the tip (:class:`~robustarms.envs.params.LoadModel`:
m_L = ε m_max, J_L = j1 ε + j2 ε²). M, C and G are linear in θ = (m_L, J_L) (J_L is quadratic in ε, so θ,
not ε, is the linear parameter), and the regressor comes from the nominal model itself: the torques of a unit mass
and of a unit inertia at the tip, each alone, are Y's columns, and τ = τ₀ + Y θ with τ₀ the unloaded arm's.

In a phase where every free joint is controlled and active (the SCARA; AAA; any phase whose locked
joints leave only active ones), with s = q̃̇ + Λq̃, q̇_r = q̇_ref − Λq̃, q̈_r = q̈_ref − Λq̃̇:

    τ = M(θ̂) q̈_r + C(θ̂, q, q̇) q̇_r + F q̇ + G(θ̂) − K_D s,    θ̂̇ = −Γ Yᵀ s,  projected on the box Θ

(Slotine & Li 1987), K_D = κ M(θ̂) (positive definite at every θ̂ in Θ). V = ½ sᵀMs + ½ θ̃ᵀΓ⁻¹θ̃ gives
V̇ = −sᵀK_D s ≤ 0 without disturbance (the projection only lowers V̇), so s → 0 and q̃ → 0 for every θ in Θ;
θ̂ → θ when the reference excites both directions of Y (persistent excitation). Θ is the box
[m_L(ε_lo), m_L(ε_hi)] × [J_L(ε_lo), J_L(ε_hi)] of the environment's load range, and the reported
ε̂ = m̂_L / m_max.

In a phase with a passive free joint the estimate is held and the law is the computed-torque PD
q̈_c = q̈_ref − 2ω q̃̇ − ω² q̃ through the model at θ̂ and the acceleration → torque map of
:func:`~.underactuated.active_torques` (the passive rows hold no adaptation law here). The estimate
restarts at each episode's first observation (:mod:`.integral`'s rule; not at a phase entry: the load
is the episode's) and is not advanced on a row whose torques saturate (the law cannot act there).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from robustarms.envs import NominalModel

from .integral import episode_starts, saturated
from .policies import NULL_SPACE_DAMPING, PhasePolicy
from .single_obs_kernel import dynamics_rows
from .tuning import adaptive_tuning
from .underactuated import active_torques


class AdaptivePolicy(PhasePolicy):
    """Slotine–Li adaptive computed torque on the payload (m_L, J_L); see the module docstring.

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    omega : float, optional
        Λ = κ = ω (rad/s): s decays at κ, q̃ at Λ on s = 0; default from :mod:`.tuning`.
    rate : tuple of float, optional
        Γ = diag(rate): the adaptation gains of m_L (kg²/(N·m·rad)) and J_L; default from :mod:`.tuning`.
    """

    def __init__(self, env, omega=None, rate=None, null_space_damping: float = NULL_SPACE_DAMPING):
        super().__init__(env, null_space_damping)
        u = self.task
        tuned = adaptive_tuning(u)
        self.omega = float(tuned.omega if omega is None else omega)
        self.rate = np.asarray(tuned.rate if rate is None else rate, float)
        if not (np.isfinite(self.omega) and self.omega > 0):
            raise ValueError(f"omega must be a finite number > 0 (rad/s), found {omega!r}")
        if self.rate.shape != (2,) or not np.all(np.isfinite(self.rate)) or np.any(self.rate < 0):
            raise ValueError(f"rate must be two finite numbers >= 0 (the gains of m_L and J_L), found {rate!r}")
        p, load = self.nominal.params, u.robot.load
        self.mass_max = load.mass_max
        # the unloaded arm and a unit mass at the tip; a unit inertia J_L turns with every joint, so it adds
        # J_L 11ᵀ to M and nothing to C or G (one dynamics pass fewer per call)
        self.models = [NominalModel(replace(p, load_mass=m, load_inertia=0.0)) for m in (0.0, 1.0)]
        self._arrays = [m.body_arrays() for m in self.models]
        corners = [load.apply(p, e) for e in u.load_range]
        self.low = np.array([corners[0].load_mass, corners[0].load_inertia])
        self.high = np.array([corners[1].load_mass, corners[1].load_inertia])
        self.prior = np.array([p.load_mass, p.load_inertia])  # the nominal load's, the policy's belief
        self.adapts = [not st.passive_free and not st.remaining for st in self.structures]
        self.theta = None  # (B, 2): θ̂ of each instance
        self.integral_dt = float(u.dt)

    @property
    def load_estimate(self) -> np.ndarray:
        """(B,) ε̂ = m̂_L / m_max of each instance after the last ``predict``."""
        return self.theta[:, 0] / self.mass_max

    def kernel_law(self):
        return None  # numpy only: the regressor needs three models per state

    def _dynamics(self, q, qd, free, theta):
        """(M, C, b) of the model at θ̂ per row, and (M, C, b) of the unloaded arm, of a unit mass and of a unit
        inertia at the tip (each alone, the last two without the arm)."""
        (M0, C0, b0), (M1, C1, b1) = (dynamics_rows(m, q, qd, free, arrays)
                                      for m, arrays in zip(self.models, self._arrays, strict=True))
        unit_mass = (M1 - M0, C1 - C0, b1 - b0)
        unit_inertia = (np.ones_like(M0), np.zeros_like(C0), np.zeros_like(b0))
        m, j = theta[:, 0], theta[:, 1]
        combo = (M0 + m[:, None, None] * unit_mass[0] + j[:, None, None] * unit_inertia[0],
                 C0 + m[:, None, None] * unit_mass[1], b0 + m[:, None] * unit_mass[2])
        return combo, ((M0, C0, b0), unit_mass, unit_inertia)

    def _phase_torques(self, k, s, rows, theta):
        """Torques (b, n) of the rows in phase ``k``, and the adaptation step θ̂̇ (b, 2) (zero when held)."""
        st, c = self.structures[k], list(self.plan[k].controlled)
        q, qd = s["q"][rows], s["qd"][rows]
        e, ed = q[:, c] - s["q_ref"][rows][:, c], qd[:, c] - s["qd_ref"][rows][:, c]
        (M, C, b), parts = self._dynamics(q, qd, st.free, theta)
        w = self.omega
        if not self.adapts[k]:
            qdd_c = s["qdd_ref"][rows][:, c] - 2 * w * ed - w**2 * e
            tau = active_torques(self.nominal, st, q, qd, qdd_c, dynamics=(M, C, b),
                                 null_space_damping=self.null_space_damping)
            return tau, np.zeros_like(theta)
        # every free joint controlled and active: the free order is the controlled order
        order = [c.index(j) for j in st.free]
        e, ed = e[:, order], ed[:, order]
        sv = ed + w * e
        qd_f = qd[:, st.free]
        qd_r = s["qd_ref"][rows][:, st.free] - w * e
        qdd_r = s["qdd_ref"][rows][:, st.free] - w * ed

        def slotine_li(Mi, Ci, bi):  # M q̈_r + C q̇_r + F q̇ + G, with F q̇ + G = b − C q̇
            return (np.einsum("bij,bj->bi", Mi, qdd_r) + np.einsum("bij,bj->bi", Ci, qd_r - qd_f) + bi)

        t0, ym, yj = (slotine_li(*p) for p in parts)
        Y = np.stack([ym, yj], axis=2)  # (b, n_f, 2): τ = τ₀ + Y θ
        tau_f = t0 + np.einsum("bik,bk->bi", Y, theta) - w * np.einsum("bij,bj->bi", M, sv)
        tau = np.zeros((len(q), self.n))
        tau[:, st.free] = tau_f
        return tau, -self.rate * np.einsum("bik,bi->bk", Y, sv)

    def torques(self, obs, integral=None, theta=None) -> np.ndarray:
        """Joint torques for observations and estimates ``theta`` (B, 2) (None: the prior); ``integral``
        is not used (PhasePolicy's signature)."""
        return self._step(obs, theta)[0]

    def _step(self, obs, theta):
        s, phase, single = self._split(obs)
        B = len(phase)
        theta = np.repeat(self.prior[None], B, axis=0) if theta is None else np.atleast_2d(theta)
        tau, rate = np.zeros((B, self.n)), np.zeros((B, 2))
        for k in np.unique(phase):  # a handful of phases, not a loop over the batch
            rows = phase == k
            tau[rows], rate[rows] = self._phase_torques(k, s, rows, theta[rows])
        return (tau[0] if single else tau), rate

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        """SB3's signature; advances θ̂ of each instance (restarted at its episode's first observation)."""
        from .registry import refuse_non_finite

        refuse_non_finite(observation, "the AdaptivePolicy")
        obs = np.atleast_2d(np.asarray(observation, float))
        if self.theta is None or len(self.theta) != len(obs):
            self.theta = np.repeat(self.prior[None], len(obs), axis=0)
        self.theta[episode_starts(obs, self.layout.slices)] = self.prior
        tau, rate = self._step(obs, self.theta)
        held = saturated(tau, self.active, self.torque_limits)
        step = np.where(held[:, None], 0.0, rate) * self.integral_dt
        self.theta = np.clip(self.theta + step, self.low, self.high)  # the projection on the box Θ
        action = np.clip(tau[:, self.active] / self.torque_limits[self.active], -1.0, 1.0).astype(np.float32)
        return (action[0] if np.ndim(observation) == 1 else action), state
