"""Analytic policies with stable-baselines3's call shape, batched over observations.

A policy reads only the observation and what the task declares (its :class:`~robustarms.envs.task_spec.TaskSpec`,
given as the spec or an env: the nominal
model, the phase plan's joint sets, which joints are active, the torque limits) — never the true
plant, the drawn load or the disturbance. Each computes a control acceleration of the controlled
joints, which :func:`active_torques` turns into torques of the active joints.
"""

from __future__ import annotations

import numpy as np

from robustarms.envs.task_spec import task_of

from .hinf_design import hinf_design, hinf_integral_design
from .integral import ErrorIntegral, saturated
from .registry import refuse_non_finite
from .single_obs_kernel import HINF, LINEAR, SingleObsKernel
from .tuning import hinf_i_omega, hinf_i_weights, hinf_weights, lin_brandt_tuning, pid_omega
from .underactuated import PhaseStructure, active_torques

# s⁻¹: z = −k q̇_r in actuation-redundant phases (APA's plan="redundant"). With the paper's z = 0 and its
# disturbance, APA's joint 3 swings to 235° and the plan ends 6.97° off; k = 10 s⁻¹ (the PD's bandwidth)
# keeps every joint within 90° of its start and ends within 0.5° (tests/test_hinf.py).
NULL_SPACE_DAMPING = 10.0


class PhasePolicy:
    """Base: split the observation, group a batch by phase, acceleration → torque → action.

    ``null_space_damping`` (s⁻¹, ≥ 0): the damping of the redundant joints' null-space motion in an
    actuation-redundant phase (0: the paper's z = 0); see :func:`active_torques`.

    A law with ``integral_action = True`` keeps ∫q̃ dt per instance (:class:`~.integral.ErrorIntegral`:
    restarted at episode starts and phase entries, frozen on a row whose torques saturate); ``predict``
    advances it, ``torques(obs, integral)`` takes it explicitly (None: zero), and ``last_integral`` is
    the one the last ``predict`` used.
    """

    integral_action = False

    def __init__(self, env, null_space_damping: float = NULL_SPACE_DAMPING):
        if not (np.isfinite(null_space_damping) and null_space_damping >= 0):
            raise ValueError(f"null_space_damping must be a finite number >= 0 (1/s), found {null_space_damping!r}")
        self.null_space_damping = float(null_space_damping)
        self.task = u = task_of(env)
        self.nominal, self.layout, self.plan = u.nominal, u.layout, u.plan
        self.active, self.torque_limits, self.n = np.asarray(u.active), np.asarray(u.torque_limits), u.n
        self.structures = [PhaseStructure(u.n, tuple(self.active), ph.controlled, ph.locked) for ph in u.plan]
        self._kernel = None
        self.integral = ErrorIntegral(self.layout, u.dt) if self.integral_action else None
        self.last_integral = None

    @classmethod
    def from_env(cls, env, **kwargs):
        return cls(env, **kwargs)

    def acceleration(self, k: int, e, ed, qdd_ref, q, qd, dynamics, ie) -> np.ndarray:
        """Control acceleration (B, n_c) of phase ``k``'s controlled joints; e = q − q_ref on them and
        ``ie`` its integral (zero for a law without integral action).

        ``dynamics`` is ``nominal.dynamics(q, qd, free)``: (M, C, b) on the phase's free joints.
        """
        raise NotImplementedError

    def _split(self, obs):
        """The observation's fields as (B, ·) arrays, each row's phase index (checked) and whether it was one."""
        s = {k: np.atleast_2d(v) for k, v in self.layout.split(obs).items()}
        phase = np.rint(s["phase"][:, 0]).astype(int)
        if np.any((phase < 0) | (phase >= len(self.plan))):
            raise ValueError(f"observation phase index must be in 0..{len(self.plan) - 1}, found {np.unique(phase)}")
        return s, phase, np.ndim(obs) == 1

    def torques(self, obs, integral=None) -> np.ndarray:
        """Joint torques (B, n) or (n,) for observations (B, obs_dim) or (obs_dim,) and error integrals
        of the same leading shape (``integral``, joint-indexed; None: zero)."""
        s, phase, single = self._split(obs)
        integral = np.zeros((len(phase), self.n)) if integral is None else np.atleast_2d(integral)
        tau = np.zeros((len(phase), self.n))
        for k in np.unique(phase):  # a handful of phases, not a loop over the batch
            rows = phase == k
            c = list(self.plan[k].controlled)
            q, qd = s["q"][rows], s["qd"][rows]
            e, ed = q[:, c] - s["q_ref"][rows][:, c], qd[:, c] - s["qd_ref"][rows][:, c]
            dyn = self.nominal.dynamics(q, qd, self.structures[k].free)  # locked joints' q̇ ignored there
            qdd_c = self.acceleration(k, e, ed, s["qdd_ref"][rows][:, c], q, qd, dyn, integral[rows][:, c])
            tau[rows] = active_torques(self.nominal, self.structures[k], q, qd, qdd_c, dynamics=dyn,
                                       null_space_damping=self.null_space_damping)
        return tau[0] if single else tau

    def kernel_law(self):
        """``(laws, mode)`` for :class:`SingleObsKernel` (one tuple of arrays per phase), or None when
        the law has no compiled form (then one observation takes the numpy path too)."""
        return None

    def _compiled(self, observation, integral=None):
        """Torques of one observation or a batch through the compiled kernel, or None where it does not
        apply (then :meth:`torques`, the numpy path, gives them)."""
        if np.ndim(observation) not in (1, 2) or not SingleObsKernel.available:
            return None
        if self._kernel is None:
            law = self.kernel_law()
            if law is None:
                return None
            self._kernel = SingleObsKernel(self, *law)
        obs = np.ascontiguousarray(observation, float)
        if obs.shape[-1:] != (self.layout.size,) or len(obs) == 0:
            return None  # the numpy path raises the shape error
        integral = np.zeros(obs.shape[:-1] + (self.n,)) if integral is None else np.ascontiguousarray(integral, float)
        return self._kernel.torques(obs, integral) if obs.ndim == 1 else self._kernel.torques_batch(obs, integral)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        """SB3's signature: normalized actions of the active joints, clipped to [-1, 1]. A NaN or inf in
        the observation is refused (a law's torques would be NaN, and NaN survives the clip)."""
        refuse_non_finite(observation, f"the {type(self).__name__}")
        integral = None
        if self.integral is not None:
            integral = self.integral.advance(np.atleast_2d(np.asarray(observation, float)))
            integral = integral[0] if np.ndim(observation) == 1 else integral
        tau = self._compiled(observation, integral)
        if tau is None:
            tau = self.torques(observation, integral)
        if self.integral is not None:
            self.integral.commit(saturated(np.atleast_2d(tau), self.active, self.torque_limits))
        self.last_integral = integral
        action = np.clip(tau[..., self.active] / self.torque_limits[self.active], -1.0, 1.0)
        return action.astype(np.float32), state


class PDPolicy(PhasePolicy):
    """Computed-torque PD: q̈_c = q̈_ref − Kd ė − Kp e with the nominal model (ω_n = 10 rad/s, ζ = 1)."""

    def __init__(self, env, kp: float = 100.0, kd: float = 20.0, null_space_damping: float = NULL_SPACE_DAMPING):
        super().__init__(env, null_space_damping)
        self.kp, self.kd = float(kp), float(kd)

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics, ie):
        return qdd_ref - self.kd * ed - self.kp * e

    def kernel_law(self):
        return [(self.kp * np.eye(m), self.kd * np.eye(m), np.zeros((m, m)))
                for m in (len(ph.controlled) for ph in self.plan)], LINEAR


class PIDPolicy(PhasePolicy):
    """Computed-torque PID: q̈_c = q̈_ref − K_d q̃̇ − K_p q̃ − K_i ∫q̃ with the nominal model.

    Gains by pole placement, a triple pole at −ω on every controlled joint: K_d = 3ω, K_p = 3ω²,
    K_i = ω³ (ω per robot and configuration in :mod:`.tuning`). The integral restarts at each phase
    entry and episode start and is frozen while a torque saturates (:mod:`.integral`). On the nominal
    plant a constant torque offset δ leaves no steady error: at rest M0 K_i ∫q̃ balances δ with q̃ = 0.

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    omega : float, optional
        The closed-loop pole (rad/s); default from :mod:`.tuning`.
    kp, kd, ki : float, optional
        Gains that replace the pole-placement ones (s⁻², s⁻¹, s⁻³).
    """

    integral_action = True

    def __init__(self, env, omega=None, kp=None, kd=None, ki=None, null_space_damping: float = NULL_SPACE_DAMPING):
        super().__init__(env, null_space_damping)
        w = pid_omega(self.task) if omega is None else float(omega)
        if not (np.isfinite(w) and w > 0):
            raise ValueError(f"omega must be a finite number > 0 (rad/s), found {omega!r}")
        self.omega = w
        self.kp, self.kd, self.ki = (float(3 * w**2 if kp is None else kp), float(3 * w if kd is None else kd),
                                     float(w**3 if ki is None else ki))
        for name, g in (("kp", self.kp), ("kd", self.kd), ("ki", self.ki)):
            if not (np.isfinite(g) and g >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, found {g!r}")

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics, ie):
        return qdd_ref - self.kd * ed - self.kp * e - self.ki * ie

    def kernel_law(self):
        return [(self.kp * np.eye(m), self.kd * np.eye(m), self.ki * np.eye(m))
                for m in (len(ph.controlled) for ph in self.plan)], LINEAR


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
        One tuple per phase (scalars multiply the identity, or matrices). Default: the robot's and
        configuration's entry of :mod:`.tuning` (the paper's weights on AAA, APA and PAP).
    """

    WEIGHT_NAMES = "(gamma, Q1, Q2, R)"

    def __init__(self, env, weights=None, null_space_damping: float = NULL_SPACE_DAMPING):
        super().__init__(env, null_space_damping)
        if weights is None:
            weights = self.default_weights(self.task)
        if len(weights) != len(self.plan):
            raise ValueError(f"weights: expected one {self.WEIGHT_NAMES} per phase ({len(self.plan)}) but found {len(weights)}")
        self.weights = list(weights)
        self.designs = []
        for k, (ph, w) in enumerate(zip(self.plan, self.weights, strict=True)):
            if len(w) != self.WEIGHT_NAMES.count(",") + 1:
                raise ValueError(f"weights of phase {k}: expected {self.WEIGHT_NAMES} but found {w!r}")
            m = len(ph.controlled)
            g, *mats = w
            mats = [x * np.eye(m) if np.ndim(x) == 0 else np.asarray(x, float) for x in mats]
            self.designs.append(self._design(m, g, *mats))

    def default_weights(self, task) -> list:
        return hinf_weights(task)

    @staticmethod
    def _design(m, g, Q1, Q2, R) -> dict:
        T0, K = hinf_design(g, Q1, Q2, R)
        T11, T12 = T0[:m, :m], T0[:m, m:]
        Q = np.block([[Q1.T @ Q1, np.zeros_like(Q1)], [np.zeros_like(Q2), Q2.T @ Q2]])
        return {"gamma": g, "R": R, "T0": T0, "K": K, "Q": Q, "T11": T11, "T12": T12, "T13": np.zeros((m, m)),
                "T11_inv": np.linalg.inv(T11), "R_inv": np.linalg.inv(R)}

    def design_signals(self, obs, integral=None) -> dict:
        """The design's signals for a batch of observations (B, obs_dim), all in one phase, and their
        error integrals (B, n) (None: zero; the integral form's ``last_integral`` after ``predict``).

        Returns ``phase``, ``e`` and ``ed`` (q̃ and q̃̇ of the controlled joints), ``x`` (the tracking
        state x̃ of the design: [q̃̇; q̃], or [q̃̇; q̃; ∫q̃] in the integral form), ``z1``, ``u`` = −R⁻¹z1,
        ``qdd_c`` (the commanded acceleration), ``M_cc`` and the design's ``T11``, ``Q`` (of x̃), ``R``
        and ``gamma``: what the H∞ certificate and the L2-gain metric need.
        """
        s = {k: np.atleast_2d(v) for k, v in self.layout.split(obs).items()}
        phases = np.unique(np.rint(s["phase"][:, 0]).astype(int))
        if len(phases) != 1:
            raise ValueError(f"design_signals: expected observations of one phase, found phases {phases.tolist()}")
        k = int(phases[0])
        d, c, free = self.designs[k], list(self.plan[k].controlled), self.structures[k].free
        q, qd = s["q"], s["qd"]
        e, ed = q[:, c] - s["q_ref"][:, c], qd[:, c] - s["qd_ref"][:, c]
        ie = np.zeros_like(e) if integral is None else np.atleast_2d(integral)[:, c]
        dyn = self.nominal.dynamics(q, qd, free)
        pos = [free.index(j) for j in c]
        z1 = ed @ d["T11"].T + e @ d["T12"].T + ie @ d["T13"].T
        x = np.concatenate([ed, e, ie] if len(d["Q"]) == 3 * len(c) else [ed, e], axis=1)
        return {"phase": k, "e": e, "ed": ed, "x": x, "z1": z1, "u": -z1 @ d["R_inv"].T,
                "qdd_c": self.acceleration(k, e, ed, s["qdd_ref"][:, c], q, qd, dyn, ie),
                "M_cc": dyn[0][:, pos][:, :, pos], "T11": d["T11"], "Q": d["Q"], "R": d["R"], "gamma": d["gamma"]}

    def kernel_law(self):
        return [(d["T11"], d["T12"], d["T11_inv"], d["R_inv"], d["T11_inv"] @ d["T12"], d["T13"],
                 d["T11_inv"] @ d["T13"]) for d in self.designs], HINF

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics, ie):
        d, c = self.designs[k], list(self.plan[k].controlled)
        free = self.structures[k].free
        pos = [free.index(j) for j in c]
        M = dynamics[0][:, pos][:, :, pos]
        C = dynamics[1][:, pos][:, :, pos]
        z1 = ed @ d["T11"].T + e @ d["T12"].T + ie @ d["T13"].T
        inner = np.linalg.solve(M, (np.einsum("bij,bj->bi", C, z1) + z1 @ d["R_inv"].T)[..., None])[..., 0]
        return qdd_ref - ed @ (d["T11_inv"] @ d["T12"]).T - e @ (d["T11_inv"] @ d["T13"]).T - inner @ d["T11_inv"].T


class HInfIntegralPolicy(HInfPolicy):
    """Chen's H∞ law with integral action: x̃ = [q̃̇; q̃; ∫q̃] (Chen, Lee & Feng's original design).

    z1 = T11 q̃̇ + T12 q̃ + T13 ∫q̃, u = −R⁻¹ z1 and
    q̈_c = q̈_ref − T11⁻¹(T12 q̃̇ + T13 q̃) − T11⁻¹ M_cc⁻¹ (C_cc z1 − u); the closed loop is again
    M_cc ż1 + (C_cc + R⁻¹) z1 = d, and at rest under a constant d, z1 = R d is carried by T13 ∫q̃ with
    q̃ = 0. T0 (3n × 3n) and the conditions: :func:`~.hinf_design.hinf_integral_design`, docs/design.md §5.
    The integral is kept and restarted as the PID's (:mod:`.integral`).

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    weights : list of (gamma, Q1, Q2, Q3, R), optional
        One tuple per phase. Default (:func:`~.tuning.hinf_i_weights`): pole placement at the
        configuration's ω, Q1 = 1, Q2 = √2 ω, Q3 = ω² (a double pole at −ω of the motion on z1 = 0)
        and R = (ω M0)⁻¹ with M0 the nominal M_cc at the start (z1 decays at ω there), γ = 2 √λmax(R).
        On a phase with one controlled joint whose M_cc stays constant it is the PID exactly
        ((s + ω)(s² + 2ωs + ω²) = (s + ω)³).
    """

    WEIGHT_NAMES = "(gamma, Q1, Q2, Q3, R)"
    integral_action = True

    def __init__(self, env, weights=None, omega=None, null_space_damping: float = NULL_SPACE_DAMPING):
        if weights is not None and omega is not None:
            raise ValueError("hinf-i: give weights or omega (which sets the weights), not both")
        if omega is not None and not (np.isfinite(omega) and omega > 0):
            raise ValueError(f"omega must be a finite number > 0 (rad/s), found {omega!r}")
        self.omega = hinf_i_omega(task_of(env)) if omega is None else float(omega)
        super().__init__(env, weights, null_space_damping)

    def default_weights(self, task) -> list:
        return hinf_i_weights(task, self.omega)

    @staticmethod
    def _design(m, g, Q1, Q2, Q3, R) -> dict:
        T0, Y = hinf_integral_design(g, Q1, Q2, Q3, R)
        Z = np.zeros((m, m))
        Q = np.block([[Q1.T @ Q1, Z, Z], [Z, Q2.T @ Q2, Z], [Z, Z, Q3.T @ Q3]])
        return {"gamma": g, "R": R, "T0": T0, "K": Y, "Q": Q, "T11": T0[:m, :m], "T12": T0[:m, m:2 * m],
                "T13": T0[:m, 2 * m:], "T11_inv": np.linalg.inv(T0[:m, :m]), "R_inv": np.linalg.inv(R)}


class LinBrandtPolicy(PhasePolicy):
    """Lin & Brandt's robust LQR: τ = M_o u + N_o with u = q̈_ref − G [q̃; q̃̇] on the controlled joints.

    M_o and N_o are the nominal model at ``design_load`` (the paper's ε = 1, the top of the load's
    domain [0, 1]), so that h = M⁻¹M_o − I ≥ 0 for every load; never the load an episode drew.
    Underactuated phases reach the torques through the same acceleration → torque map as the H∞ law.

    The gain solves AᵀS + SA + P + W − SBBᵀS = 0. Lin & Brandt take W = I; their Lyapunov argument
    holds for any W > 0 (see :func:`lin_brandt_design`). With W = I the position gain is 1 s⁻², far
    too slow for the UArm II's 1–4 s phases (1.7–33° left at the end), so on the UArm II the default
    is W = diag(ω⁴I, 2ω²I) with ω = ``omega`` (10 rad/s, like the PD baseline).

    Parameters
    ----------
    env : gymnasium.Env
        A robustarms environment.
    P : array_like or list of array_like, optional
        Quadratic bound of the uncertainty, one (2n_c, 2n_c) matrix per phase or one for all. Default
        from :mod:`.tuning`: the paper's P on the SCARA; elsewhere :func:`uncertainty_bound` for each
        phase over the environment's load range and a ``speed`` box.
    omega : float, optional
        Bandwidth of the state weight W = diag(ω⁴I, 2ω²I); default from :mod:`.tuning` (the paper's
        W = I on the SCARA, ω = 10 rad/s on the UArm II).
    design_load : float, optional
        Load ε of M_o and N_o; default from :mod:`.tuning` (1.0 on the SCARA, the nominal load on the UArm II).
    speed : float
        Speed box (rad/s) of the computed P (2.0).
    """

    def __init__(self, env, P=None, omega=None, design_load=None, speed: float = 2.0,
                 null_space_damping: float = NULL_SPACE_DAMPING):
        super().__init__(env, null_space_damping)
        from robustarms.envs import NominalModel

        from .lin_brandt import lin_brandt_design, state_weight, uncertainty_bound

        u = self.task
        tuned = lin_brandt_tuning(u)
        self.omega = tuned.omega if omega is None else float(omega)
        design = design_load if design_load is not None else tuned.design_load
        self.design_load = float(design if design is not None else u.nominal_load)
        self.nominal = NominalModel(u.robot.plant(self.design_load, plane=u.plane))
        if P is None:
            P = tuned.P
        if P is None:
            angles = self.workspace(u)
            cache = {}  # phases with the same joint sets share a bound (PPA repeats its strokes)
            for st in self.structures:
                if st not in cache:
                    cache[st] = uncertainty_bound(u.robot, st, self.design_load, u.load_range, speed, angles, plane=u.plane)
            Ps = [cache[st] for st in self.structures]
        else:
            Ps = P if isinstance(P, (list, tuple)) else [P] * len(self.plan)
        if len(Ps) != len(self.plan):
            raise ValueError(f"P: expected one matrix per phase ({len(self.plan)}) but found {len(Ps)}")
        self.P = [np.asarray(Pk, float) for Pk in Ps]
        for k, (ph, Pk) in enumerate(zip(self.plan, self.P, strict=True)):
            m = 2 * len(ph.controlled)
            if Pk.shape != (m, m):
                raise ValueError(f"P of phase {k}: expected ({m}, {m}) but found {Pk.shape}")
        self.gains = [lin_brandt_design(Pk, None if self.omega is None else state_weight(len(Pk) // 2, self.omega))
                      for Pk in self.P]

    @staticmethod
    def workspace(u, margin: float = np.deg2rad(20.0)):
        """Angle box of the task: the span of the start and every target, widened by ``margin`` (rad)."""
        lo, hi = np.minimum(u.q0, u.setpoint), np.maximum(u.q0, u.setpoint)
        for ph in u.plan:
            if ph.target is not None:
                c = list(ph.controlled)
                lo[c], hi[c] = np.minimum(lo[c], ph.target), np.maximum(hi[c], ph.target)
        return lo - margin, hi + margin

    def acceleration(self, k, e, ed, qdd_ref, q, qd, dynamics, ie):
        return qdd_ref - np.concatenate([e, ed], axis=1) @ self.gains[k].T

    def kernel_law(self):
        return [(g[:, :len(g)], g[:, len(g):], np.zeros((len(g), len(g)))) for g in self.gains], LINEAR
