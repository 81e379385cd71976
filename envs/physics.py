"""The MuJoCo side of an arm: load its MJCF, write parameters into it, switch brakes, step it.

Kept apart from the task logic (phases, references, rewards) in the way of dm_control's Physics:
this module knows bodies, joints and constraints, nothing about what the arm should do.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from .params import ArmParams

ASSETS = Path(__file__).with_name("assets")

_BAD_STATE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                       mujoco.mjtWarning.mjWARN_BADQACC)
_BAD_IDX = tuple(int(w) for w in _BAD_STATE_WARNINGS)


class ArmPhysics:
    """A planar arm in MuJoCo, with a motor and a brake on every joint.

    Parameters
    ----------
    asset : str
        File name of the MJCF model in ``envs/assets``. It must name its joints ``joint1..n``,
        links ``link1..n``, the tip body ``payload``, and joint equalities ``brake1..n``.
    params : ArmParams
        The true plant's parameters, written into the model.
    timestep : float, optional
        Physics step (s); default the MJCF's (1 ms).
    torque_limits : array_like, optional
        Motor torque bounds (N·m) written into the actuators' ``ctrlrange``, so that the torque the
        environment reports is the torque MuJoCo applies; default the MJCF's.

    Notes
    -----
    The brakes are soft joint equalities whose time constant MuJoCo clamps to at least two steps;
    it is set here to max(2 ms, 2 · timestep) on purpose (2 ms at 1 ms, 10 ms at 5 ms), since the
    inelastic impulse at engagement, not the constraint, stops a moving joint. Held at full torque
    on the other joints, a brake stays within 1e-5 rad at both timesteps (tests/test_envs.py).
    """

    BRAKE_TIMECONST = 0.002  # s, at the 1 ms step

    def __init__(self, asset: str, params: ArmParams, timestep: float | None = None, torque_limits=None):
        self.model = mujoco.MjModel.from_xml_path(str(ASSETS / asset))
        n = self.model.nq
        if n != params.n:
            raise ValueError(f"{asset}: model has {n} joints but the parameters describe {params.n}")
        self.n = n
        if timestep is not None:
            self.model.opt.timestep = float(timestep)
        self.model.eq_solref[:, 0] = max(self.BRAKE_TIMECONST, 2 * self.model.opt.timestep)
        if torque_limits is not None:
            lim = np.asarray(torque_limits, float)
            self.model.actuator_ctrlrange[:] = np.column_stack([-lim, lim])
        self.data = mujoco.MjData(self.model)
        self._bad_seen = 0  # bad-state warnings counted so far (see step)
        name = lambda kind, s: mujoco.mj_name2id(self.model, kind, s)  # noqa: E731
        self._links = np.array([name(mujoco.mjtObj.mjOBJ_BODY, f"link{i + 1}") for i in range(n)])
        self._payload = name(mujoco.mjtObj.mjOBJ_BODY, "payload")
        self._brakes = np.array([name(mujoco.mjtObj.mjOBJ_EQUALITY, f"brake{i + 1}") for i in range(n)])
        self.set_params(params)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def set_params(self, p: ArmParams) -> None:
        """Write masses, centres of mass, inertias, friction, payload and gravity into the model."""
        m = self.model
        m.body_mass[self._links] = p.masses
        m.body_ipos[self._links] = np.column_stack([p.coms, np.zeros(self.n), np.zeros(self.n)])
        # Only the z inertia acts (joints turn about z); x and y are set equal to stay physical.
        m.body_inertia[self._links] = np.repeat(np.asarray(p.inertias)[:, None], 3, axis=1)
        m.body_mass[self._payload] = p.load_mass
        m.body_inertia[self._payload] = p.load_inertia
        m.dof_damping[:] = p.friction
        m.opt.gravity[:] = (0.0, -p.gravity, 0.0) if p.gravity else (0.0, 0.0, -9.81)
        mujoco.mj_setConst(m, self.data)
        self.params = p

    # --- state ------------------------------------------------------------------------------
    def reset(self, q, qd=None) -> None:
        mujoco.mj_resetData(self.model, self.data)  # zeroes the warning counters too
        self._bad_seen = 0
        self.data.qpos[:] = q
        self.data.qvel[:] = 0.0 if qd is None else qd
        self.data.eq_active[self._brakes] = False
        mujoco.mj_forward(self.model, self.data)

    @property
    def q(self) -> np.ndarray:
        return self.data.qpos.copy()

    @property
    def qd(self) -> np.ndarray:
        return self.data.qvel.copy()

    @property
    def time(self) -> float:
        return float(self.data.time)

    # --- brakes -----------------------------------------------------------------------------
    @property
    def locked(self) -> np.ndarray:
        return self.data.eq_active[self._brakes].astype(bool)

    def set_brakes(self, locked: np.ndarray) -> None:
        """Engage the brakes of ``locked`` joints where they are now; release the others."""
        locked = np.asarray(locked, bool)
        newly = locked & ~self.locked
        if newly.any():
            self._brake_impulse(locked)
        # A joint equality with one joint holds q_j − qpos0_j = polycoef[0].
        self.model.eq_data[self._brakes[newly], 0] = self.data.qpos[newly] - self.model.qpos0[newly]
        self.data.eq_active[self._brakes] = locked
        mujoco.mj_forward(self.model, self.data)

    def _brake_impulse(self, locked: np.ndarray) -> None:
        """Stop the locked joints at once, as an inelastic impact: q̇ ← q̇ − M⁻¹Sᵀ(S M⁻¹ Sᵀ)⁻¹ S q̇.

        A soft equality constraint left to stop a moving joint would let it slip by ~1e-3 rad; the
        impulse conserves the momentum that the brake does not absorb.
        """
        mujoco.mj_forward(self.model, self.data)
        Minv = np.linalg.inv(self.mass_matrix())
        S = np.flatnonzero(locked)
        lam = np.linalg.solve(Minv[np.ix_(S, S)], self.data.qvel[S])
        self.data.qvel[:] -= Minv[:, S] @ lam
        self.data.qvel[S] = 0.0  # exact zero instead of round-off

    # --- stepping ---------------------------------------------------------------------------
    def _bad_state_count(self) -> int:
        count = self.data.warning.number  # scalar reads: a fancy index and sum took 1.5 µs of a 10 µs step
        return int(count[_BAD_IDX[0]]) + int(count[_BAD_IDX[1]]) + int(count[_BAD_IDX[2]])

    def step(self, torque: np.ndarray, disturbance: np.ndarray, nstep: int) -> bool:
        """Hold motor torques and exogenous joint torques for ``nstep`` physics steps.

        Returns False when MuJoCo found the state unstable (it then resets the data itself).
        """
        self.data.ctrl[:] = torque
        self.data.qfrc_applied[:] = disturbance
        mujoco.mj_step(self.model, self.data, nstep=nstep)
        # only mj_step raises these counters (and mj_resetData zeroes them): the count after the last
        # step stands for the count before this one
        seen, self._bad_seen = self._bad_seen, self._bad_state_count()
        return self._bad_seen == seen

    # --- quantities for tests and diagnostics -----------------------------------------------
    def forward(self) -> None:
        """Recompute position- and velocity-dependent quantities for the current state."""
        mujoco.mj_forward(self.model, self.data)

    def mass_matrix(self) -> np.ndarray:
        M = np.zeros((self.n, self.n))
        mujoco.mj_fullM(self.model, self.data, M)  # mujoco 4.x signature
        return M

    def bias_force(self) -> np.ndarray:
        """MuJoCo's ``qfrc_bias``: Coriolis, centripetal and gravity torques, C q̇ + G."""
        return self.data.qfrc_bias.copy()

    def kinetic_energy(self) -> float:
        return float(0.5 * self.data.qvel @ self.mass_matrix() @ self.data.qvel)
