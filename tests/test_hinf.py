"""Chen's H∞ design against the paper's numbers, its refusals, and the closed loop on the UArm II."""

import gymnasium as gym
import numpy as np
import pytest
from certificate import hinf_certificate
from helpers import run_episode, tracking_summary

import robustarms.envs  # noqa: F401
from robustarms.baselines import HInfPolicy, hinf_design, make_policy
from robustarms.envs import Phase

# (gamma, Q1, Q2, R, n) -> (T11, T12) printed in Siqueira & Terra, Section 5
PAPER_T0 = [
    ((3.0, 1.0, 2.0, 5.0, 3), (3.35, 6.71)),  # AAA
    ((4.0, 1.0, 4.0, 5.0, 2), (2.6968, 10.7872)),  # APA case 1, phase 1
    ((4.5, 1.0, 4.0, 5.0, 2), (2.5767, 10.3068)),  # APA phase 2
    ((4.0, 1.0, 4.0, 5.0, 1), (2.6968, 10.7872)),  # APA case 2, phase 1
    ((5.0, 0.8, 1.5, 5.0, 1), (2.0, 3.75)),  # PAP phase 1
    ((5.0, 0.5, 3.0, 5.0, 1), (1.25, 7.5)),  # PAP phase 2
    ((3.0, 1.0, 2.2, 5.0, 1), (3.35, 7.38)),  # PAP phase 3
]


@pytest.mark.parametrize("weights, expected", PAPER_T0)
def test_T0_reproduces_the_paper(weights, expected):
    g, q1, q2, r, n = weights
    eye = np.eye(n)
    T0, K = hinf_design(g, q1 * eye, q2 * eye, r * eye)
    digits = len(str(expected[0]).split(".")[1])  # the paper's printed precision
    np.testing.assert_allclose(np.diag(T0[:n, :n]), expected[0], atol=0.6 * 10.0**-digits)
    np.testing.assert_allclose(np.diag(T0[:n, n:]), expected[1], atol=0.6 * 10.0 ** -len(str(expected[1]).split(".")[1]))
    np.testing.assert_array_equal(T0[n:, :n], 0.0)
    np.testing.assert_array_equal(T0[n:, n:], eye)
    np.testing.assert_allclose(K, q1 * q2 * eye)


def test_T0_aaa_to_four_significant_digits():
    T0, _ = hinf_design(3.0, np.eye(3), 2 * np.eye(3), 5 * np.eye(3))
    assert T0[0, 0] == pytest.approx(3.354, abs=5e-4) and T0[0, 3] == pytest.approx(6.708, abs=5e-4)


def test_infeasible_designs_name_the_condition():
    with pytest.raises(ValueError, match="R < γ²I"):
        hinf_design(2.0, np.eye(2), np.eye(2), 5 * np.eye(2))
    with pytest.raises(ValueError, match="K > 0"):
        hinf_design(3.0, np.eye(2), np.eye(2), np.eye(2), Q12=2 * np.eye(2))
    with pytest.raises(ValueError, match=r"Q2: expected \(2, 2\) but found \(3, 3\)"):
        hinf_design(3.0, np.eye(2), np.eye(3), np.eye(2))
    with pytest.raises(ValueError, match="R must be symmetric"):
        hinf_design(3.0, np.eye(2), np.eye(2), [[1.0, 0.5], [0.0, 1.0]])


def test_hinf_tracks_aaa_nominally():
    env = gym.make("robustarms/UArmII-AAA-v0", load=0.0, disturbance="none")
    s = tracking_summary(run_episode(env, HInfPolicy.from_env(env), seed=0))
    assert s["max_error_deg"] < 0.05 and s["final_error_deg"] < 0.01


@pytest.mark.parametrize("config, plan", [("APA", "default"), ("APA", "redundant"), ("PAP", "default"),
                                          ("AAP", "default"), ("PAA", "default"), ("APP", "default"),
                                          ("PPA", "default")])
def test_hinf_brings_underactuated_arms_to_the_setpoint(config, plan):
    env = gym.make(f"robustarms/UArmII-{config}-v0", load=0.0, disturbance="none", plan=plan)
    s = tracking_summary(run_episode(env, make_policy("hinf", env), seed=0))
    assert s["final_error_deg"] < 0.5 and not s["diverged"]


@pytest.mark.parametrize("load", [0.0, 1.0])
def test_hinf_regulates_the_scara(load):
    env = gym.make("robustarms/SCARA-v0", load=load, disturbance="none")
    ep = run_episode(env, make_policy("hinf", env), seed=0)
    assert tracking_summary(ep)["final_error_deg"] < 0.1
    # measured 0.01° at 20 s for both loads; the paper's Lin–Brandt law still has ~1° left at 60 s
    assert np.rad2deg(np.abs(ep["q"][np.searchsorted(ep["time"], 20.0)])).max() < 0.2


def test_unknown_policy_lists_valid_names():
    with pytest.raises(ValueError, match="valid: hinf, lin-brandt, pd"):
        make_policy("lqr", gym.make("robustarms/SCARA-v0"))


def _certificate_env(config, **kwargs):
    return gym.make(f"robustarms/UArmII-{config}-v0", load=0.0, frame_skip=1, disturbance="random",
                    max_episode_steps=10**6, **kwargs)


@pytest.mark.parametrize("seed", [0, 1])
def test_hinf_certificate_on_aaa(seed):
    env = _certificate_env("AAA")
    r = hinf_certificate(env, HInfPolicy.from_env(env), seed)
    assert r["disturbance"] > 1e-3 and r["steps"] == 5000
    assert r["ratio"] <= r["gamma"]  # measured 1.9–2.2 against γ = 3


def test_hinf_certificate_on_an_underactuated_phase():
    # APA's first phase: the passive joint 1 with joint 2, joint 0 free (possibility 2), paper weights
    env = _certificate_env("APA", plan=[Phase((1, 2), 1.0)], hold_time=0.0)
    policy = HInfPolicy(env, weights=[(4.0, 1.0, 4.0, 5.0)])
    ratios = [hinf_certificate(env, policy, seed)["ratio"] for seed in range(3)]
    assert max(ratios) <= 4.0  # measured 0.65–1.6 against γ = 4


def test_certificate_sees_the_applied_disturbance():
    # Fully actuated and nominal: δ = M0 q̈ + C0 q̇ + F0 + G0 − τ is the applied torque w, so the
    # measured ∫dᵀd must equal ∫|M T11 M⁻¹ w|² — a check that d is observed, not assumed.
    env = _certificate_env("AAA")
    policy = HInfPolicy.from_env(env)
    r = hinf_certificate(env, policy, seed=0)
    ep = run_episode(env, policy, seed=0)
    u = env.unwrapped
    M = u.nominal.M(ep["q"])  # w is held over each 1 ms step; M changes little within it
    T11 = policy.designs[0]["T11"]
    d = np.einsum("bij,jk,bk->bi", M, T11, np.linalg.solve(M, ep["disturbance"][..., None])[..., 0])
    expected = float(np.sum(d**2) * u.dt)
    assert r["disturbance"] == pytest.approx(expected, rel=0.05)
