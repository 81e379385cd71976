"""Every analytic policy on every environment: SB3's call shape, the action space, and blindness to the plant."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs as E
from robustarms.baselines import make_policy, policy_entry, policy_names

# a tuned law is its law at another gain (tests/test_classical.py checks it): the per-id sweeps run the laws once
LAWS = [n for n in policy_names() if policy_entry(n).defined_on is None]


@pytest.mark.parametrize("policy_name", policy_names())
@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_policy_runs_on_every_environment(env_id, policy_name):
    env = gym.make(env_id)
    policy = make_policy(policy_name, env)
    obs, _ = env.reset(seed=0)
    actions = []
    for _ in range(20):
        action, state = policy.predict(obs, state=None, episode_start=None, deterministic=True)
        assert state is None and action.shape == env.action_space.shape and action.dtype == np.float32
        actions.append(action)
        obs, *_ = env.step(action)
    assert np.abs(actions).max() > 1e-6  # it acts
    batch = np.stack([obs, obs])
    np.testing.assert_array_equal(policy.predict(batch)[0], np.stack([policy.predict(obs)[0]] * 2))


def test_pd_acts_with_the_hand_computed_computed_torque_law():
    """On the fully actuated AAA, off the reference: τ = M0(q)(q̈_ref − Kd ė − Kp e) + C0(q, q̇)q̇ + F0(q̇)
    (+ G0, zero in the horizontal plane), divided by the limits and clipped."""
    env = gym.make("robustarms/UArmII-AAA-v1", disturbance="none")
    obs, _ = env.reset(seed=2)
    for _ in range(40):
        obs, *_ = env.step(np.array([0.02, -0.03, 0.01], np.float32))  # pushed off the reference
    u, sl = env.unwrapped, env.unwrapped.obs_slices
    q, qd, q_ref, qd_ref, qdd_ref = (obs[sl[k]] for k in ("q", "qd", "q_ref", "qd_ref", "qdd_ref"))
    e, ed = q - q_ref, qd - qd_ref
    assert np.abs(e).max() > 1e-3
    M, C, F, G = u.nominal.M(q[None])[0], u.nominal.C(q[None], qd[None])[0], u.nominal.F(qd[None])[0], u.nominal.G(q[None])[0]
    tau = M @ (qdd_ref - 20.0 * ed - 100.0 * e) + C @ qd + F + G
    expected = np.clip(tau / u.torque_limits, -1, 1)
    np.testing.assert_allclose(make_policy("pd", env).predict(obs)[0], expected, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("policy_name", policy_names())
def test_policy_never_sees_the_true_plant(policy_name):
    # Same observation and declared load range; plants with a different drawn load, masses and
    # disturbance: same action.
    light = gym.make("robustarms/UArmII-APA-v1", disturbance="none")
    heavy = gym.make("robustarms/UArmII-APA-v1", mass_scale=1.2, friction_scale=0.8, disturbance="paper")
    heavy.reset(seed=5, options={"load": 1.0})
    obs, _ = light.reset(seed=0, options={"load": 0.0})
    for _ in range(30):
        obs, *_ = light.step(light.action_space.sample())
    a = make_policy(policy_name, light).predict(obs)[0]
    b = make_policy(policy_name, heavy).predict(obs)[0]
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("policy_name", LAWS)
@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_compiled_single_observation_path_equals_the_batched_numpy_path(env_id, policy_name):
    # states along a closed-loop episode (every phase, brakes engaged and released) and off it
    env = gym.make(env_id)
    policy = make_policy(policy_name, env)
    if policy.kernel_law() is None:
        pytest.skip(f"{policy_name} has no compiled path (its predict is the numpy path)")
    obs, _ = env.reset(seed=1)
    states, done = [obs], False
    while not done:
        obs, _, term, trunc, _ = env.step(policy.predict(obs)[0])
        states.append(obs)
        done = term or trunc
    states = np.array(states[::13])
    shaken = states.copy()
    sl = env.unwrapped.obs_slices
    shaken[:, sl["q"]] += np.random.default_rng(0).uniform(-0.3, 0.3, shaken[:, sl["q"]].shape)
    shaken[:, sl["qd"]] += np.random.default_rng(1).uniform(-2, 2, shaken[:, sl["qd"]].shape)
    for batch in (states, shaken):
        numpy = policy.torques(batch)
        one_at_a_time = np.array([policy._compiled(x) for x in batch])
        np.testing.assert_allclose(one_at_a_time, numpy, rtol=1e-10, atol=1e-12)
        # the compiled batch (rows in several phases, and rows all in one phase) gives the same
        np.testing.assert_allclose(policy._compiled(batch), numpy, rtol=1e-10, atol=1e-12)
        last = batch[batch[:, sl["phase"]][:, 0] == batch[-1, sl["phase"]][0]]
        np.testing.assert_allclose(policy._compiled(last), policy.torques(last), rtol=1e-10, atol=1e-12)
    assert len(np.unique(states[:, sl["phase"]])) == len(env.unwrapped.plan)


@pytest.mark.parametrize("policy_name", ["hinf", "pd"])
@pytest.mark.parametrize("kwargs, damping", [
    ({"plan": "redundant"}, 10.0),  # the actuation-redundant phase: pseudo-inverse plus the damped null space
    ({"plan": "redundant"}, 0.0),   # the paper's z = 0
    ({"plane": "vertical"}, 10.0),  # gravity in the model
])
def test_compiled_path_equals_numpy_on_redundant_and_vertical_arms(policy_name, kwargs, damping):
    env = gym.make("robustarms/UArmII-APA-v1", disturbance="paper", **kwargs)
    policy = make_policy(policy_name, env, null_space_damping=damping)
    obs, _ = env.reset(seed=2)
    states = [obs]
    for _ in range(300):  # through the phase change at 1 s
        obs, *_ = env.step(policy.predict(obs)[0])
        states.append(obs)
    states = np.array(states[::7])
    sl = env.unwrapped.obs_slices
    states[:, sl["qd"]] += np.random.default_rng(3).uniform(-2, 2, states[:, sl["qd"]].shape)  # null-space motion
    compiled = np.array([policy._compiled(x) for x in states])
    np.testing.assert_allclose(compiled, policy.torques(states), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(policy._compiled(states), policy.torques(states), rtol=1e-10, atol=1e-12)
    assert len(np.unique(states[:, sl["phase"]])) == 2
    if kwargs.get("plan") == "redundant":  # the damping acts: the torques differ from z = 0's in the first phase
        other = make_policy(policy_name, env, null_space_damping=10.0 - damping)
        first = states[states[:, sl["phase"]][:, 0] == 0]
        assert np.abs(other.torques(first) - policy.torques(first)).max() > 1e-3
