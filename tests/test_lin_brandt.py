"""Lin & Brandt's robust LQR: the paper's gain, and the SCARA regulation of Figs. 2–4."""

import gymnasium as gym
import numpy as np
import pytest
from helpers import run_episode, tracking_summary

import robustarms.envs  # noqa: F401
from robustarms.baselines import PAPER_P, lin_brandt_design, make_policy
from robustarms.baselines.lin_brandt import state_weight, uncertainty, uncertainty_bound
from robustarms.baselines.underactuated import PhaseStructure
from robustarms.envs import SCARA


def test_paper_gain_from_paper_P():
    G = lin_brandt_design(PAPER_P)
    np.testing.assert_allclose(G[:, :2], np.eye(2), atol=1e-9)  # u = −x1 − …
    np.testing.assert_allclose(G[:, 2:], [[14.8038, 1.3591], [1.3591, 2.8553]], atol=5e-5)


def test_bad_P():
    with pytest.raises(ValueError, match=r"expected a \(2n, 2n\) matrix"):
        lin_brandt_design(np.eye(3))
    with pytest.raises(ValueError, match="positive semi-definite"):
        lin_brandt_design(-np.eye(4))


def test_scara_regulation_is_robust_to_the_load():
    trajectories = {}
    for eps in (0.0, 0.5, 1.0):
        env = gym.make("robustarms/SCARA-v0", load=eps, disturbance="none")
        ep = run_episode(env, make_policy("lin-brandt", env), seed=0)
        assert tracking_summary(ep)["final_error_deg"] < 1.0, eps
        trajectories[eps] = np.rad2deg(ep["q"])
        t = ep["time"]
    # The paper's point: the response barely depends on the load. Measured: the three responses stay
    # within 0.95° of each other over the whole 80 s (2 % of the 60° travel); at the end within 0.002°.
    spread = max(np.abs(trajectories[a] - trajectories[b]).max() for a in trajectories for b in trajectories)
    assert spread < 1.2
    assert max(np.abs(trajectories[a][-1] - trajectories[b][-1]).max() for a in trajectories for b in trajectories) < 0.01
    q1_60s = trajectories[1.0][np.searchsorted(t, 60.0), 0]
    assert 0.5 < q1_60s < 1.5  # slow, as the paper's Fig. 2–4 and docs/design.md §3 say (≈1° left after 60 s)


def _paper_scara_f(q, qd, eps):
    """Lin & Brandt's f(x) = M⁻¹(N_o − N) for M_o, N_o at ε = 1, in the paper's oz·in² (units cancel).

    M12 has the m_L l1 l2 cos q2 = 480ε cos q2 term the paper omits, and the Coriolis torque on joint 1
    is −h(2q̇1q̇2 + q̇2²) sin q2 (the paper prints it with a + sign).
    """
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    m11 = 846 + 60 * eps**2 + 1000 * eps + (172 + 960 * eps) * c2
    m12 = 51 + 60 * eps**2 + 360 * eps + (86 + 480 * eps) * c2
    m22 = 51 + 60 * eps**2 + 360 * eps
    dN = 480 * (1 - eps) * s2 * np.array([-(qd[1] ** 2 + 2 * qd[0] * qd[1]), qd[0] ** 2])
    return np.linalg.solve([[m11, m12], [m12, m22]], dN)


def test_uncertainty_is_the_papers_f_on_the_scara():
    rng = np.random.default_rng(3)
    ps = PhaseStructure(2, (True, True), (0, 1), ())
    for eps in (0.0, 0.3, 1.0):
        q, qd = rng.uniform(-np.pi, np.pi, (20, 2)), rng.uniform(-2, 2, (20, 2))
        f = uncertainty(SCARA, ps, q, qd, load=eps, design_load=1.0)
        expected = np.array([_paper_scara_f(a, b, eps) for a, b in zip(q, qd, strict=True)])
        # the paper's coefficients are rounded to integers (oz·in²): agreement to about 1 %
        np.testing.assert_allclose(f, expected, rtol=0.02, atol=0.02 * np.abs(expected).max())
    assert np.abs(uncertainty(SCARA, ps, q, qd, load=1.0, design_load=1.0)).max() < 1e-9  # no uncertainty at ε = ε_o


def test_computed_bound_holds_on_fresh_samples_and_is_the_papers_size():
    ps = PhaseStructure(2, (True, True), (0, 1), ())
    P = uncertainty_bound(SCARA, ps, design_load=1.0, loads=(0.0, 1.0), speed=1.4, seed=0)
    assert np.all(P[:2, :] == 0) and np.linalg.eigvalsh(P[2:, 2:]).min() > 0
    assert 150 < P[2, 2] < 300  # the paper's 218 for the first joint (its feasible speed region is not given)
    rng = np.random.default_rng(99)  # not the fitting seed
    q, qd = rng.uniform(-np.pi, np.pi, (20000, 2)), rng.uniform(-1.4, 1.4, (20000, 2))
    eps = rng.uniform(0, 1, 20000)
    f = np.concatenate([uncertainty(SCARA, ps, q[i::10], qd[i::10], load=float(eps[i]), design_load=1.0) for i in range(10)])
    v = np.concatenate([qd[i::10] for i in range(10)])
    ratio = np.sum(f**2, 1) / np.einsum("ij,jk,ik->i", v, P[2:, 2:], v)
    assert np.mean(ratio > 1.0) < 0.01 and ratio.max() < 1.2


def test_state_weight_gives_the_designed_bandwidth():
    G = lin_brandt_design(np.zeros((6, 6)), W=state_weight(3, 10.0))  # P = 0: q̈ = −ω²q − 2ωq̇
    np.testing.assert_allclose(G, np.hstack([100 * np.eye(3), 20 * np.eye(3)]), atol=1e-8)
    with pytest.raises(ValueError, match="W must be positive definite"):
        lin_brandt_design(np.zeros((4, 4)), W=np.zeros((4, 4)))
    with pytest.raises(ValueError, match=r"W: expected \(4, 4\) but found \(2, 2\)"):
        lin_brandt_design(np.zeros((4, 4)), W=np.eye(2))


@pytest.mark.parametrize("config", ["AAA", "AAP", "APA", "PAA", "APP", "PAP", "PPA"])
def test_lin_brandt_brings_every_uarm_configuration_to_the_setpoint(config):
    env = gym.make(f"robustarms/UArmII-{config}-v0", load=0.0, disturbance="none")
    s = tracking_summary(run_episode(env, make_policy("lin-brandt", env), seed=0))
    assert s["final_error_deg"] < 0.5 and not s["diverged"]  # measured: at most 0.30° (APP)
