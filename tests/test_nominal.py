"""The nominal model against MuJoCo, against Appendix A, and its structural identities."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs as E
from robustarms.envs.nominal import NominalModel

RNG = np.random.default_rng(2024)


def appendix_a(q, p=E.UARM2.params, g=0.0):
    """M(q) and G(q) of Siqueira & Terra, Appendix A, transcribed."""
    (m1, m2, m3), (I1, I2, I3) = p.masses, p.inertias
    (l1, l2, _), (lc1, lc2, lc3) = p.lengths, p.coms
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    M11 = (m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2)
           + m3 * (l1**2 + l2**2 + lc3**2 + 2 * l1 * l2 * c2 + 2 * l1 * lc3 * c23 + 2 * l2 * lc3 * c3) + I1 + I2 + I3)
    M12 = m2 * (lc2**2 + l1 * lc2 * c2) + m3 * (l2**2 + lc3**2 + l1 * l2 * c2 + l1 * lc3 * c23 + 2 * l2 * lc3 * c3) + I2 + I3
    M13 = m3 * (lc3**2 + l1 * lc3 * c23 + l2 * lc3 * c3) + I3
    M22 = m2 * lc2**2 + m3 * (l2**2 + lc3**2 + 2 * l2 * lc3 * c3) + I2 + I3
    M23 = m3 * (lc3**2 + l2 * lc3 * c3) + I3
    M33 = m3 * lc3**2 + I3
    C1, C12, C123 = np.cos(q[0]), np.cos(q[0] + q[1]), np.cos(q.sum())
    G = np.array([m1 * g * lc1 * C1 + m2 * g * (l1 * C1 + lc2 * C12) + m3 * g * (l1 * C1 + l2 * C12 + lc3 * C123),
                  m2 * g * lc2 * C12 + m3 * g * (l2 * C12 + lc3 * C123),
                  m3 * g * lc3 * C123])
    return np.array([[M11, M12, M13], [M12, M22, M23], [M13, M23, M33]]), G


@pytest.mark.parametrize("env_id", ["robustarms/UArmII-AAA-v0", "robustarms/SCARA-v0"])
@pytest.mark.parametrize("plane", ["horizontal", "vertical"])
def test_nominal_equals_mujoco_when_nominal_is_the_plant(env_id, plane):
    for load in RNG.uniform(0, 1, 3):
        env = gym.make(env_id, plane=plane, load=float(load), nominal_load=float(load), disturbance="none").unwrapped
        env.reset(seed=0)
        nominal = env.nominal
        for _ in range(5):
            q, qd = RNG.uniform(-np.pi, np.pi, env.n), RNG.uniform(-5, 5, env.n)
            env.data.qpos[:], env.data.qvel[:] = q, qd
            env.physics.forward()
            M = env.physics.mass_matrix()
            np.testing.assert_allclose(nominal.M(q), M, rtol=1e-9, atol=1e-9 * np.abs(M).max())
            bias = env.physics.bias_force()
            ours = nominal.C(q, qd) @ qd + nominal.G(q)
            np.testing.assert_allclose(ours, bias, rtol=1e-9, atol=1e-9 * np.abs(bias).max())
            np.testing.assert_allclose(nominal.F(qd), -env.data.qfrc_passive, rtol=1e-12)


def test_nominal_follows_scaled_plant_parameters():
    env = gym.make("robustarms/UArmII-APA-v0", mass_scale=[1.2, 0.8, 1.1], inertia_scale=0.9, friction_scale=1.25,
                   load=0.6, plane="vertical").unwrapped
    env.reset(seed=0)
    truth = NominalModel(env.plant_params)  # a diagnostic: policies see env.nominal only
    q, qd = RNG.uniform(-2, 2, 3), RNG.uniform(-2, 2, 3)
    env.data.qpos[:], env.data.qvel[:] = q, qd
    env.physics.forward()
    np.testing.assert_allclose(truth.M(q), env.physics.mass_matrix(), rtol=1e-9)
    np.testing.assert_allclose(truth.bias(q, qd), env.physics.bias_force() - env.data.qfrc_passive, rtol=1e-9)
    assert not np.allclose(env.nominal.M(q), env.physics.mass_matrix())  # the nominal model does not know


def test_nominal_does_not_see_the_drawn_load():
    env = gym.make("robustarms/UArmII-AAA-v0").unwrapped
    q = np.array([0.1, 0.2, 0.3])
    before = env.nominal.M(q)
    env.reset(seed=0, options={"load": 1.0})
    assert env.load == 1.0 and np.array_equal(env.nominal.M(q), before)


def test_M0_equals_appendix_a():
    nominal = E.NominalModel(E.UARM2.plant(0.0))
    vertical = E.NominalModel(E.UARM2.plant(0.0, plane="vertical"))
    for _ in range(20):
        q = RNG.uniform(-np.pi, np.pi, 3)
        M, G = appendix_a(q, g=9.81)
        np.testing.assert_allclose(nominal.M(q), M, rtol=1e-13, atol=1e-16)
        np.testing.assert_allclose(vertical.G(q), G, rtol=1e-12, atol=1e-14)
        assert np.array_equal(nominal.G(q), np.zeros(3))


@pytest.mark.parametrize("robot", [E.UARM2, E.SCARA])
def test_Mdot_minus_2C_is_skew_symmetric(robot):
    nominal = E.NominalModel(robot.plant(0.8))
    q, qd = RNG.uniform(-3, 3, (50, robot.params.n)), RNG.uniform(-4, 4, (50, robot.params.n))
    Mdot = np.einsum("bcij,bc->bij", nominal.dM(q), qd)
    N = Mdot - 2 * nominal.C(q, qd)
    scale = np.abs(Mdot).max()
    np.testing.assert_allclose(N + np.swapaxes(N, 1, 2), 0.0, atol=1e-13 * scale)
    assert np.abs(N).max() > 1e-3 * scale  # not trivially zero


def test_dM_matches_finite_differences():
    nominal = E.NominalModel(E.UARM2.plant(0.5))
    q, h = RNG.uniform(-3, 3, 3), 1e-6
    for c in range(3):
        dq = np.zeros(3)
        dq[c] = h
        fd = (nominal.M(q + dq) - nominal.M(q - dq)) / (2 * h)
        np.testing.assert_allclose(nominal.dM(q)[c], fd, atol=1e-9)


def test_batch_equals_one_at_a_time_and_subsets_are_blocks():
    nominal = E.NominalModel(E.UARM2.plant(0.3, plane="vertical"))
    q, qd = RNG.uniform(-3, 3, (7, 3)), RNG.uniform(-3, 3, (7, 3))
    Mb, Cb, bb = nominal.M(q), nominal.C(q, qd), nominal.bias(q, qd)
    for i in range(7):
        np.testing.assert_allclose(Mb[i], nominal.M(q[i]), rtol=0, atol=0)
        np.testing.assert_allclose(Cb[i], nominal.C(q[i], qd[i]), rtol=1e-15, atol=1e-17)
        np.testing.assert_allclose(bb[i], nominal.bias(q[i], qd[i]), rtol=1e-14, atol=1e-15)
    free = (0, 2)  # joint 1 locked: its velocity must not enter the dynamics of the others
    qd_locked = qd.copy()
    qd_locked[:, 1] = 0.0
    np.testing.assert_array_equal(nominal.M(q, free), Mb[:, [0, 2]][:, :, [0, 2]])
    np.testing.assert_allclose(nominal.C(q, qd, free), nominal.C(q, qd_locked)[:, [0, 2]][:, :, [0, 2]])
    np.testing.assert_allclose(nominal.bias(q, qd, free), nominal.bias(q, qd_locked)[:, [0, 2]])
    for joints in (None, free, (1,)):  # the one-pass (M, C, b) the controllers use is the same model
        M, C, b = nominal.dynamics(q, qd, joints)
        np.testing.assert_allclose(M, nominal.M(q, joints), rtol=1e-14, atol=1e-16)
        np.testing.assert_allclose(C, nominal.C(q, qd, joints), rtol=1e-14, atol=1e-16)
        np.testing.assert_allclose(b, nominal.bias(q, qd, joints), rtol=1e-14, atol=1e-15)


def test_shape_errors_say_what_was_expected():
    nominal = E.NominalModel(E.UARM2.params)
    with pytest.raises(ValueError, match=r"expected shape \(3,\) or \(B, 3\) but found \(2,\)"):
        nominal.M(np.zeros(2))
    with pytest.raises(ValueError, match="joints"):
        nominal.M(np.zeros(3), joints=(0, 3))
