"""The classical laws with integral action and adaptation: PID, H∞ with integral action, Slotine–Li.

Each test fails with its feature removed: the integral (a steady offset stays), the anti-windup (the
SCARA's saturated step diverges), the per-instance state (a batch and single envs disagree), the
integral design (the dissipation inequality), the projection and the adaptation law.
"""

import gymnasium as gym
import numpy as np
import pytest
from certificate import hinf_certificate

import robustarms.envs as E
from robustarms.baselines import HInfIntegralPolicy, hinf_integral_design, make_policy
from robustarms.baselines.adaptive import AdaptivePolicy
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.disturbances import PiecewiseConstant
from robustarms.envs.task_spec import TaskSpec
from robustarms.seeds import VALIDATION

STATEFUL = ("pid", "hinf-i", "adaptive")


def _constant_offset_episode(env_id, name, **kwargs):
    """Final |q̃| (°) of ``name`` under a constant torque of 5 % of the limits, nominal load, no other disturbance."""
    env = gym.make(env_id, disturbance="none", reset_noise_scale=0.0, **kwargs)
    u = env.unwrapped
    w = PiecewiseConstant((0.05 * np.asarray(u.torque_limits))[:, None], u.episode_steps * u.dt)
    policy = make_policy(name, env)
    obs, _ = env.reset(seed=0, options={"disturbance": w, "load": u.nominal_load})
    done = False
    while not done:
        obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
        done = term or trunc
    return float(np.degrees(np.abs(obs[:u.n] - obs[2 * u.n:3 * u.n])).max())


@pytest.mark.parametrize("env_id, kwargs", [("robustarms/UArmII-AAA-v1", {"hold_time": 3.0}),
                                            ("robustarms/SCARA-v1", {"duration": 20.0})])
@pytest.mark.parametrize("law, memoryless", [("pid", "pd"), ("hinf-i", "hinf")])
def test_integral_action_leaves_no_steady_error_under_a_constant_offset(env_id, kwargs, law, memoryless):
    # at rest M0 K_i ∫q̃ (PID) or T13 ∫q̃ = R d (H∞) carries the offset with q̃ = 0: measured ≤ 7e-9°
    assert _constant_offset_episode(env_id, law, **kwargs) < 1e-6
    # the same law without its integral keeps the offset: measured 1.1–43°
    assert _constant_offset_episode(env_id, memoryless, **kwargs) > 0.5


def _scara_finals(name, seeds=range(4)):
    env = gym.make("robustarms/SCARA-v1", duration=30.0)
    policy = make_policy(name, env)
    finals = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
            done = term or trunc
        finals.append(np.inf if term else float(np.degrees(np.abs(obs[:2]).max())))
    return finals


def test_anti_windup_brings_the_saturated_scara_step_inside_the_band(monkeypatch):
    # from 60°, −30° off the torques saturate for about a second: with conditional integration the PID
    # ends within 0.01° (measured ≤ 0.002°)
    assert max(_scara_finals("pid")) < 0.01
    # integrating through the saturation winds the integral up: the arm leaves the band or diverges
    monkeypatch.setattr("robustarms.baselines.policies.saturated", lambda tau, active, limits: np.zeros(len(tau), bool))
    assert max(_scara_finals("pid")) > 1.0


@pytest.mark.parametrize("name", STATEFUL)
@pytest.mark.parametrize("env_id", ["robustarms/UArmII-APA-v1", "robustarms/SCARA-v1"])
def test_stateful_laws_act_alike_in_a_batch_and_in_single_envs_across_autoreset(env_id, name):
    # one policy on the batch against one policy object per single env (each its own state), through the
    # phase change and two autoresets (SyncVectorEnv's, which the batched env matches step for step)
    kwargs = {"duration": 3.0} if "SCARA" in env_id else {}
    n, seed = 3, 5
    batched = BatchedArmEnv(env_id, n, **kwargs)
    singles = gym.vector.SyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in range(n)])
    b_policy = make_policy(name, gym.make(env_id, **kwargs))
    s_policies = [make_policy(name, gym.make(env_id, **kwargs)) for _ in range(n)]
    ob, _ = batched.reset(seed=seed)
    os_, _ = singles.reset(seed=seed)
    steps = gym.make(env_id, **kwargs).unwrapped.episode_steps
    ends, phases, used = 0, set(), 0.0
    for _ in range(2 * steps + 10):  # two whole episodes and into a third
        a_b, _ = b_policy.predict(ob)
        used = max(used, float(np.abs(b_policy.theta - b_policy.prior).max() if name == "adaptive"
                               else np.abs(b_policy.last_integral).max()))
        a_s = np.stack([p.predict(o)[0] for p, o in zip(s_policies, os_, strict=True)])
        np.testing.assert_allclose(a_b, a_s, rtol=1e-6, atol=1e-6)
        ob, _, term, trunc, info = batched.step(a_b)
        os_, _, *_ = singles.step(a_s)
        np.testing.assert_allclose(ob, os_, rtol=1e-9, atol=1e-9)
        ends += int(np.sum(term | trunc))
        phases |= set(info["phase"].tolist())
    assert ends == 2 * n and len(phases) == len(gym.make(env_id, **kwargs).unwrapped.plan)
    # the state was used (APA's first phase is underactuated: the estimate is held there)
    assert used > 0


def test_the_integral_restarts_at_each_phase_entry_and_episode_start():
    env = gym.make("robustarms/UArmII-APA-v1")
    u = env.unwrapped
    policy = make_policy("pid", env)
    obs, _ = env.reset(seed=0)
    phase, at_entry, done = None, [], False
    while not done:
        action, _ = policy.predict(obs)
        k = int(obs[u.obs_slices["phase"]][0])
        if k != phase:
            at_entry.append(np.abs(policy.last_integral).max())
            before = np.abs(policy.integral.value).max()
            phase = k
        obs, _, term, trunc, _ = env.step(action)
        done = term or trunc
    # at each entry the integral is one step of an error that is zero there (the quintic starts on the arm)
    assert len(at_entry) == len(u.plan) and max(at_entry) < 1e-6
    assert np.abs(policy.integral.value).max() > 1e3 * max(at_entry) and before >= 0
    # a new episode's first observation restarts it
    policy.predict(env.reset(seed=1)[0])
    assert np.abs(policy.last_integral).max() < 1e-6


def test_integral_design_reduces_to_the_papers_and_names_its_conditions():
    # with Q3 → 0 the integral design's storage is the paper's K and its T0 the paper's (γ, Q1, Q2, R) block
    from robustarms.baselines import hinf_design

    eye = np.eye(2)
    T0, K = hinf_design(4.0, eye, 4 * eye, 5 * eye)
    T0i, Y = hinf_integral_design(4.0, eye, 4 * eye, 1e-12 * eye, 5 * eye)
    np.testing.assert_allclose(T0i[:2, :4], T0[:2], atol=1e-9)
    np.testing.assert_allclose(Y[:2, :2], K, atol=1e-9)
    # the Lyapunov matrix of (Q1, Q2, Q3) = (1, √2 ω, ω²) scalars: [[s2, ω²], [ω², s2 ω²]] with s2 = 2ω
    w = 20.0
    one = np.eye(1)
    _, Y = hinf_integral_design(2.0, one, np.sqrt(2) * w * one, w**2 * one, one)
    np.testing.assert_allclose(Y, [[2 * w, w**2], [w**2, 2 * w**3]])
    with pytest.raises(ValueError, match="R < γ²I"):
        hinf_integral_design(1.0, eye, eye, eye, 5 * eye)
    with pytest.raises(ValueError, match="Y > 0"):
        hinf_integral_design(3.0, eye, 0.1 * eye, -0.004 * eye, eye)
    with pytest.raises(ValueError, match="symmetric"):
        hinf_integral_design(3.0, [[1.0, 0.5], [0.0, 1.0]], eye, eye, eye)


def _certificate_env(env_id, **kwargs):
    return gym.make(env_id, frame_skip=1, disturbance="random", **kwargs) if "UArm" in env_id else \
        gym.make(env_id, disturbance="random", duration=5.0, **kwargs)


@pytest.mark.parametrize("env_id", E.UARM_IDS + (E.SCARA_ID,))
def test_hinf_i_dissipation_inequality_holds_on_every_configuration(env_id):
    # ∫x̃ᵀQx̃ + uᵀRu ≤ γ²∫dᵀd from x̃(0) = 0 on the nominal plant, x̃ = [q̃̇; q̃; ∫q̃], over the first phase
    # (the SCARA started on its target, as the L2 gain is)
    env = _certificate_env(env_id, load=0.5 if "SCARA" in env_id else 0.0)
    u = env.unwrapped
    options = {"q0": u.setpoint} if "SCARA" in env_id else None
    policy = HInfIntegralPolicy.from_env(env)
    r = hinf_certificate(env, policy, seed=0, options=options)
    assert r["disturbance"] > 0 and r["steps"] >= 80
    assert r["ratio"] <= r["gamma"], r


def _exciting_scara(eps, project=True, **kwargs):
    rng = np.random.default_rng(0)
    plan = [{"controlled": (0, 1), "duration": 1.5, "target": tuple(rng.uniform(-1.0, 1.0, 2))} for _ in range(12)]
    env = gym.make("robustarms/SCARA-v1", plan=plan, disturbance="none", **kwargs)
    policy = AdaptivePolicy.from_env(env)
    if not project:
        policy.low, policy.high = np.full(2, -np.inf), np.full(2, np.inf)
    obs, _ = env.reset(seed=0, options={"load": eps})
    done, estimates = False, []
    while not done:
        obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
        estimates.append(policy.theta[0].copy())
        done = term or trunc
    return policy, np.array(estimates)


@pytest.mark.parametrize("eps", [0.0, 0.5, 1.0])
def test_adaptive_estimate_converges_on_a_persistently_exciting_episode(eps):
    policy, _ = _exciting_scara(eps)
    # measured 0.000, 0.496, 0.997 from the prior ε = 0.5 after 18 s of point-to-point moves
    assert abs(policy.load_estimate[0] - eps) < 0.05


@pytest.mark.parametrize("eps", [0.0, 0.5, 1.0])
def test_adaptive_regulates_the_scara_without_disturbance(eps):
    env = gym.make("robustarms/SCARA-v1", disturbance="none", load=eps)
    policy = make_policy("adaptive", env)
    obs, _ = env.reset(seed=0)
    done = False
    while not done:
        obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
        done = term or trunc
    assert np.degrees(np.abs(obs[:2])).max() < 0.01  # measured < 1e-5°


def test_adaptive_estimate_is_projected_on_the_admissible_box():
    # a load range of [0.2, 0.4] and a true load of 1: the gradient pushes m̂ up, the projection stops it at 0.4
    policy, est = _exciting_scara(1.0, load=(0.2, 0.4))
    lo, hi = policy.low, policy.high
    assert np.all(est >= lo - 1e-15) and np.all(est <= hi + 1e-15)
    assert (est[:, 0] == hi[0]).mean() > 0.2  # on the bound for much of the episode
    # without the projection the same episode leaves the box
    _, free = _exciting_scara(1.0, project=False, load=(0.2, 0.4))
    assert free[:, 0].max() > hi[0] * 1.1


def test_adaptation_is_what_moves_the_estimate():
    policy, est = _exciting_scara(1.0)
    assert np.abs(est[-1] - est[0]).max() > 0.05
    env = gym.make("robustarms/SCARA-v1", disturbance="none")
    frozen = AdaptivePolicy(env, rate=(0.0, 0.0))
    obs, _ = env.reset(seed=0, options={"load": 1.0})
    frozen.predict(obs)
    np.testing.assert_array_equal(frozen.theta[0], frozen.prior)


def test_adaptive_holds_its_estimate_in_underactuated_phases():
    env = gym.make("robustarms/UArmII-APA-v1")
    policy = make_policy("adaptive", env)
    # phase 0 moves the passive joint 1; phase 1 brakes it and moves the active joints 0 and 2
    assert policy.adapts == [False, True]
    obs, _ = env.reset(seed=0, options={"load": 1.0})
    for _ in range(150):  # within phase 0 (1 s)
        obs, *_ = env.step(policy.predict(obs)[0])
    np.testing.assert_array_equal(policy.theta[0], policy.prior)


def test_tune_spends_its_budget_on_training_seeds_and_its_result_is_a_policy(tmp_path, monkeypatch):
    import json

    from robustarms.cli import main
    from robustarms.eval import tune as tune_module

    seen = []
    real = tune_module.episode_return

    def spy(task, law, value, seeds):
        seen.append((value, tuple(seeds)))
        return real(task, law, value, seeds)

    monkeypatch.setattr(tune_module, "episode_return", spy)
    out = tmp_path / "tuned.json"
    env_id = "robustarms/UArmII-AAA-v1"
    assert main(["tune", "--env", env_id, "--policy", "pid", "--budget", "13", "--population", "3",
                 "--search-episodes", "2", "--out", str(out), "--quiet"]) == 0
    # 13 episodes buy two iterations of 3 candidates × 2 episodes: 12 spent, every one on the first validation seeds
    assert len(seen) == 6 and all(s == (VALIDATION.start, VALIDATION.start + 1) for _, s in seen)
    assert seen[0][0] == 20.0  # the default ω is the first candidate: the result is never worse on these seeds
    entry = json.loads(out.read_text())["pid-tuned"][env_id]
    assert entry["budget_episodes"] == 12 and entry["key"] == "omega" and 2.0 <= entry["value"] <= 80.0
    best = max(seen, key=lambda v: real(TaskSpec.make(env_id), "pid", v[0], list(v[1])))[0]
    assert entry["value"] == pytest.approx(best)
    # a file given with --out is not the package's: the registered pid-tuned is unchanged by it
    from robustarms.baselines.tuning import TUNED

    assert TUNED.get("pid-tuned", {}).get(env_id, {}).get("created_at") != entry["created_at"]


@pytest.mark.parametrize("law", ["pid", "hinf-i", "adaptive"])
def test_a_tuned_row_is_its_law_at_the_stored_gain(law):
    from robustarms.baselines.tuning import TUNED

    for env_id, entry in TUNED[f"{law}-tuned"].items():
        policy = make_policy(f"{law}-tuned", gym.make(env_id))
        assert policy.omega == entry["value"] and type(policy) is type(make_policy(law, gym.make(env_id)))
    with pytest.raises(ValueError, match=f"{law}-tuned: no tuned gains for 'robustarms/UArmII-AAA-v0'"):
        make_policy(f"{law}-tuned", gym.make("robustarms/UArmII-AAA-v0"))


def test_adaptive_regressor_is_the_model_built_with_that_payload():
    # τ₀ + Y θ must be the Slotine–Li torque of the nominal model built with the payload θ = (m_L, J_L)
    from dataclasses import replace

    from robustarms.envs import NominalModel

    env = gym.make("robustarms/UArmII-AAA-v1")
    policy = AdaptivePolicy.from_env(env)
    rng = np.random.default_rng(0)
    q, qd = rng.uniform(-1, 1, (4, 3)), rng.uniform(-2, 2, (4, 3))
    theta = np.array([[0.1, 2e-4], [0.25, 1e-3], [0.0, 0.0], [0.2, 0.0]])
    free = [0, 1, 2]
    (M, C, b), _ = policy._dynamics(q, qd, free, theta)
    for i, (m, j) in enumerate(theta):
        exact = NominalModel(replace(policy.nominal.params, load_mass=m, load_inertia=j)).dynamics(q[i:i + 1], qd[i:i + 1])
        for got, want in zip((M[i], C[i], b[i]), (exact[0][0], exact[1][0], exact[2][0]), strict=True):
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("free", [[0, 1, 2], [1, 2], [0, 2], [2]])
def test_compiled_dynamics_rows_equal_the_nominal_model(free):
    from robustarms.baselines.single_obs_kernel import dynamics_rows

    nominal = gym.make("robustarms/UArmII-AAA-v1", plane="vertical").unwrapped.nominal  # gravity included
    rng = np.random.default_rng(1)
    q, qd = rng.uniform(-2, 2, (6, 3)), rng.uniform(-3, 3, (6, 3))
    for got, want in zip(dynamics_rows(nominal, q, qd, free), nominal.dynamics(q, qd, free), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name", ["pid", "adaptive"])
def test_stateful_laws_act_alike_under_delay_and_lag_in_a_batch_and_in_single_wrapped_envs(name):
    # the robustness suite's wrappers in front of the law: a delayed (repeated) first observation and a lagged
    # actuator; one batched policy against one policy per single wrapped env, through an autoreset
    from robustarms.eval.perturbations import BatchedPerturbations, perturb

    env_id, kwargs = "robustarms/SCARA-v1", {"duration": 2.0}
    specs = [{"delay": 0.02}, {"lag_tau": 0.01}, {"velocity_std": 0.01, "delay": 0.01}]
    batched = BatchedPerturbations(BatchedArmEnv(env_id, len(specs), **kwargs), specs)
    singles = gym.vector.SyncVectorEnv([lambda s=s: perturb(gym.make(env_id, **kwargs), s) for s in specs])
    b_policy = make_policy(name, gym.make(env_id, **kwargs))
    s_policies = [make_policy(name, gym.make(env_id, **kwargs)) for _ in specs]
    ob, _ = batched.reset(seed=3)
    os_, _ = singles.reset(seed=3)
    ends = 0
    for _ in range(gym.make(env_id, **kwargs).unwrapped.episode_steps + 30):
        a_b, _ = b_policy.predict(ob)
        a_s = np.stack([p.predict(o)[0] for p, o in zip(s_policies, os_, strict=True)])
        np.testing.assert_allclose(a_b, a_s, rtol=1e-6, atol=1e-6)
        ob, _, term, trunc, _ = batched.step(a_b)
        os_, *_ = singles.step(a_s)
        np.testing.assert_allclose(ob, os_, rtol=1e-9, atol=1e-9)
        ends += int(np.sum(term | trunc))
    assert ends == len(specs)
