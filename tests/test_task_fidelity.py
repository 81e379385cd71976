"""What the v1 ids measure: references that start where the arm is, the paper's disturbance on the
active joints, a damped redundant phase, limits that do not lie, a robustness measure without a floor."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs as E
from robustarms.baselines import make_policy
from robustarms.envs.batched import BatchedArmEnv
from robustarms.eval.metrics import episode_metrics
from robustarms.eval.robustness import robustness_suite
from robustarms.eval.rollout import rollout_batched

UARM_V1 = E.UARM_IDS


@pytest.mark.parametrize("env_id", UARM_V1)
def test_each_phase_starts_on_the_measured_position_and_velocity(env_id):
    env = gym.make(env_id, disturbance="random")
    u = env.unwrapped
    policy = make_policy("hinf", env)
    obs, _ = env.reset(seed=4)
    changes, phase, fastest = 0, 0, 0.0
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        done = term or trunc
        if info["phase"] != phase:  # entered a new phase this step: its reference starts at the state
            phase, changes = info["phase"], changes + 1
            s = u.layout.split(obs)
            c = list(u.plan[phase].controlled)
            np.testing.assert_allclose(s["q_ref"][c], s["q"][c], rtol=0, atol=1e-15)
            np.testing.assert_allclose(s["qd_ref"][c], s["qd"][c], rtol=0, atol=1e-12)
            fastest = max(fastest, float(np.abs(s["qd"][c]).max()))
    assert changes == len(u.plan) - 1 and not info["diverged"]
    assert fastest > 1e-2 or len(u.plan) == 1  # some joint did arrive moving: the test has something to check


def test_rest_references_are_v0s_and_start_at_rest():
    env = gym.make("robustarms/UArmII-PAP-v0", disturbance="none")
    u, policy = env.unwrapped, make_policy("hinf", env)
    assert u.reference_mode == "rest"
    obs, _ = env.reset(seed=0)
    while u.phase < 1:
        obs, *_ = env.step(policy.predict(obs)[0])
    s = u.layout.split(obs)
    assert s["qd_ref"][1] == 0.0 and abs(s["qd"][1]) > 1e-2  # the reference starts at rest, the joint does not


@pytest.mark.parametrize("policy_name", ["hinf", "pd"])
def test_without_disturbance_every_config_tracks_within_one_degree(policy_name):
    """Nominal load, no disturbance: max tracking error ≤ 1° on all seven configurations (v0's rest
    starts left 13.9° on AAP and 43° on APP and PAP). Measured max 0.63° (H∞, AAP), 0.63° (PD, PPA)."""
    for env_id in UARM_V1:
        venv = BatchedArmEnv(env_id, 1, load=0.0, disturbance="none")
        m = episode_metrics(rollout_batched(venv, make_policy(policy_name, gym.make(env_id)), [0]))
        assert m["max_error_deg"][0] <= 1.0, env_id
        assert m["final_error_deg"][0] <= 0.3 and not m["diverged"][0], env_id  # v0's finals: at most 0.30°


@pytest.mark.parametrize("env_id", UARM_V1)
def test_the_papers_disturbance_acts_on_active_joints_only(env_id):
    env = gym.make(env_id, disturbance="paper", load=0.0)
    u = env.unwrapped
    env.reset(seed=0)
    w = np.array([env.step(np.zeros(env.action_space.shape))[4]["disturbance"] for _ in range(200)])
    assert np.all(w[:, ~u.active] == 0.0)
    first = np.flatnonzero(u.active)[0]
    t = np.arange(200) * u.dt
    s = np.maximum(t - 0.3, 0.0)
    np.testing.assert_allclose(w[:, first], np.where(t >= 0.3, -0.5 * np.exp(-4 * s) * np.sin(4 * np.pi * s), 0.0),
                               atol=1e-15)
    if u.active.sum() > 1:  # w3 on the last active joint
        last = np.flatnonzero(u.active)[-1]
        np.testing.assert_allclose(w[:, last], np.where(t >= 0.3, 0.5 * np.exp(-6 * s) * np.sin(4 * np.pi * s), 0.0),
                                   atol=1e-15)
    else:  # one active joint: w1 alone
        assert np.count_nonzero(np.abs(w).sum(axis=0)) == 1


def test_v0_keeps_the_papers_disturbance_on_the_first_and_last_joint():
    u = gym.make("robustarms/UArmII-PAP-v0").unwrapped
    assert u.paper_joints == (0, 2) and not u.active[0] and not u.active[2]


@pytest.mark.parametrize("policy_name", ["hinf", "pd"])
def test_the_redundant_apa_plan_ends_on_target_under_the_papers_disturbance(policy_name):
    """Case 2: with z damping the redundant joints, ends within 0.5° and no joint travels 90° from its
    start (z = 0: joint 3 swings 514° and H∞ ends 6.96° off). Measured H∞ 0.037°/59°, PD 0.012°/59°."""
    def run(damping):
        env = gym.make("robustarms/UArmII-APA-v1", plan="redundant", disturbance="paper", load=0.0)
        policy = make_policy(policy_name, env, null_space_damping=damping)
        obs, _ = env.reset(seed=0)
        u, travel, done = env.unwrapped, 0.0, False
        while not done:
            obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
            done = term or trunc
            travel = max(travel, float(np.abs(u.physics.q - u.q0).max()))
        return np.rad2deg(np.abs(u.physics.q - u.final_targets).max()), np.rad2deg(travel)

    final, travel = run(10.0)
    assert final <= 0.5 and travel <= 90.0
    assert run(0.0)[1] > 180.0  # the paper's z = 0 leaves the null space undamped


@pytest.mark.parametrize("limits", [[12.0, 8.0, 4.0], [3.0, 2.0, 1.0]])
def test_reported_torque_is_the_applied_torque(limits):
    env = gym.make("robustarms/UArmII-AAA-v1", torque_limits=limits, disturbance="none")
    env.reset(seed=0)
    for a in ([1.0, -1.0, 1.0], [0.5, 0.25, -0.75]):
        info = env.step(np.array(a, np.float32))[4]
        np.testing.assert_allclose(info["torque"], np.array(a) * limits, rtol=1e-7)
        np.testing.assert_array_equal(info["torque"], env.unwrapped.data.actuator_force)


@pytest.mark.parametrize("kwargs, steps", [
    ({"frame_skip": 1, "physics_timestep": 0.001}, 5000),  # 1 ms control: 5000 steps of AAA's 5 s
    ({"plan": [{"controlled": (0, 1, 2), "duration": 19.0}]}, 4000),  # a 20 s custom plan
    ({"hold_time": 3.0}, 1400),
])
def test_lengthened_episodes_run_to_their_end_through_gym_make(kwargs, steps):
    env = gym.make("robustarms/UArmII-AAA-v1", disturbance="none", **kwargs)
    env.reset(seed=0)
    n, done = 0, False
    while not done:
        _, _, term, trunc, info = env.step(np.zeros(3, np.float32))
        n, done = n + 1, term or trunc
    assert n == steps == env.unwrapped.episode_steps and trunc and not term
    assert info["time"] == pytest.approx(env.unwrapped.duration)


def test_physics_at_the_control_period_and_the_1ms_option():
    v1 = gym.make("robustarms/UArmII-APA-v1").unwrapped
    fine = gym.make("robustarms/UArmII-APA-v1", physics_timestep=0.001).unwrapped
    assert (v1.physics.timestep, v1.frame_skip, v1.dt) == (0.005, 1, 0.005)
    assert (fine.physics.timestep, fine.frame_skip, fine.dt) == (0.001, 5, 0.005)
    assert gym.make("robustarms/SCARA-v1").unwrapped.physics.timestep == 0.01
    with pytest.raises(ValueError, match="does not divide the control period"):
        gym.make("robustarms/UArmII-APA-v1", physics_timestep=0.003)


def test_physics_timestep_0001_reproduces_v0():
    """v1 with v0's keywords is v0, step for step."""
    kw = dict(reference="rest", paper_joints="ends", physics_timestep=0.001)
    a, b = gym.make("robustarms/UArmII-PAP-v1", **kw), gym.make("robustarms/UArmII-PAP-v0")
    pa, pb = make_policy("hinf", a), make_policy("hinf", b)
    oa, _ = a.reset(seed=2)
    ob, _ = b.reset(seed=2)
    for _ in range(600):
        oa, ra, *_ = a.step(pa.predict(oa)[0])
        ob, rb, *_ = b.step(pb.predict(ob)[0])
    np.testing.assert_array_equal(oa, ob)


def test_robustness_error_is_finite_for_a_finisher_and_infinite_for_a_diverger():
    class FullTorque:
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return np.ones(np.shape(obs)[:-1] + (3,), np.float32), state

    aaa = "robustarms/UArmII-AAA-v1"
    bad = robustness_suite(aaa, FullTorque(), {"max_speed": 5.0}, repetitions=1)
    assert bad["robustness_error_deg"] == np.inf and bad["robustness_score"] == 0.0
    good = robustness_suite(aaa, make_policy("pd", gym.make(aaa)), repetitions=1)
    assert 0.0 < good["robustness_error_deg"] < 1.0  # PD mostly ends inside the band
