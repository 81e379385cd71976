"""Physical parameters of the planar arms: one dataclass, two robots, and the load model.

Everything is SI (kg, m, kg·m², N·m·s/rad). The UArm II numbers are Table 1 of Siqueira & Terra;
the SCARA numbers are Lin & Brandt Section V, converted from ounce-mass and inch.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

OUNCE = 0.028349523125  # kg per ounce-mass
INCH = 0.0254  # m per inch
OZ_IN2 = OUNCE * INCH**2  # kg·m² per oz·in²  (also N·m per oz·in²/s², N·m·s per oz·in²/s)
GRAVITY = 9.81


def _vec(name: str, value, n: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float) if not isinstance(value, bool) else None
    except (TypeError, ValueError):
        arr = None
    if arr is None:
        raise ValueError(f"{name}: expected finite non-negative numbers (a scalar or {n} values), found {value!r}")
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name}: expected a scalar or shape ({n},) but found {np.shape(value)}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValueError(f"{name}: expected finite non-negative values but found {arr.tolist()}")
    return arr


@dataclass(frozen=True)
class ArmParams:
    """Rigid-body parameters of an n-link planar revolute arm with a point payload at the tip.

    Link i has mass ``masses[i]`` at distance ``coms[i]`` from its joint along the link, rotational
    inertia ``inertias[i]`` about its centre of mass (axis of rotation) and length ``lengths[i]``.
    The payload sits at the end of the last link with mass ``load_mass`` and rotational inertia
    ``load_inertia``. ``friction`` is viscous (N·m·s/rad); ``gravity`` is the acceleration acting in
    the arm's plane (0 for a horizontal arm).
    """

    masses: tuple
    inertias: tuple
    lengths: tuple
    coms: tuple
    friction: tuple
    load_mass: float = 0.0
    load_inertia: float = 0.0
    gravity: float = 0.0

    @property
    def n(self) -> int:
        return len(self.masses)

    def scaled(self, mass_scale=1.0, inertia_scale=1.0, friction_scale=1.0) -> "ArmParams":
        """Return a copy with per-link masses, inertias and friction multiplied (scalars or (n,))."""
        n = self.n
        ms, js, fs = (_vec(k, v, n) for k, v in
                      (("mass_scale", mass_scale), ("inertia_scale", inertia_scale), ("friction_scale", friction_scale)))
        return replace(self, masses=tuple(np.asarray(self.masses) * ms), inertias=tuple(np.asarray(self.inertias) * js),
                       friction=tuple(np.asarray(self.friction) * fs))


@dataclass(frozen=True)
class LoadModel:
    """Payload as a function of the load ε ∈ [0, 1]: m_L = ε·mass_max, J_L = j1·ε + j2·ε²."""

    mass_max: float
    inertia_linear: float = 0.0
    inertia_quadratic: float = 0.0

    def apply(self, params: ArmParams, load: float) -> ArmParams:
        if not np.isfinite(load) or load < 0:
            raise ValueError(f"load must be a finite number >= 0, found {load!r}")
        return replace(params, load_mass=load * self.mass_max,
                       load_inertia=self.inertia_linear * load + self.inertia_quadratic * load**2)


@dataclass(frozen=True)
class Robot:
    """What a domain module declares about its robot."""

    name: str
    params: ArmParams
    load: LoadModel
    torque_limits: tuple
    paper_amplitude: float  # N·m, peak scale of the "paper" disturbance (0.5 on the UArm II)
    random_amplitude: float  # N·m, bound of the "random" disturbance on each joint
    asset: str
    control_period: float  # s, zero-order hold of torques and disturbance (the papers' sampling)
    joint_names: tuple = field(default=())

    def plant(self, load=0.0, mass_scale=1.0, inertia_scale=1.0, friction_scale=1.0, plane="horizontal") -> ArmParams:
        """The parameters of a plant at a given load, scaling and plane."""
        if plane not in ("horizontal", "vertical"):
            raise ValueError(f"plane must be 'horizontal' or 'vertical', found {plane!r}")
        p = self.params.scaled(mass_scale, inertia_scale, friction_scale)
        p = replace(p, gravity=GRAVITY if plane == "vertical" else 0.0)
        return self.load.apply(p, load)


# Table 1 of Siqueira & Terra. The payload is our choice (the paper leaves it open; docs/design.md §2): a 0.25 kg
# sphere of 2 cm radius at the tip of link 3 at ε = 1, i.e. 40 % of link 3's mass.
UARM2_LOAD_MASS_MAX = 0.25
UARM2_LOAD_RADIUS = 0.02
UARM2 = Robot(
    name="UArmII",
    params=ArmParams(masses=(0.850, 0.850, 0.625), inertias=(0.0075, 0.0075, 0.0060),
                     lengths=(0.203, 0.203, 0.203), coms=(0.096, 0.096, 0.077), friction=(0.45, 0.22, 0.22)),
    load=LoadModel(mass_max=UARM2_LOAD_MASS_MAX, inertia_linear=0.4 * UARM2_LOAD_MASS_MAX * UARM2_LOAD_RADIUS**2),
    torque_limits=(6.0, 4.0, 2.0),
    paper_amplitude=0.5,
    random_amplitude=0.1,
    asset="uarm2.xml",
    control_period=0.005,
    joint_names=("joint1", "joint2", "joint3"),
)

# Lin & Brandt Section V in SI. Load: m_L = 10ε oz, J_L = 60ε² oz·in², at the end of link 2.
SCARA = Robot(
    name="SCARA",
    params=ArmParams(masses=(13.86 * OUNCE, 3.33 * OUNCE), inertias=(62.39 * OZ_IN2, 16.70 * OZ_IN2),
                     lengths=(8 * INCH, 6 * INCH), coms=(6.12 * INCH, 3.22 * INCH), friction=(0.2 * OZ_IN2, 0.5 * OZ_IN2)),
    load=LoadModel(mass_max=10 * OUNCE, inertia_quadratic=60 * OZ_IN2),
    torque_limits=(0.5, 0.2),
    paper_amplitude=0.01,
    random_amplitude=0.002,
    asset="scara.xml",
    control_period=0.010,
    joint_names=("joint1", "joint2"),
)
