"""The batched vector env matches N single environments trajectory for trajectory."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs  # noqa: F401
from robustarms.baselines import make_policy
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.disturbances import PiecewiseConstant


def _lockstep(env_id, steps, n=3, seed=11, **kwargs):
    batched = BatchedArmEnv(env_id, n, **kwargs)
    single = gym.vector.SyncVectorEnv([lambda: gym.make(env_id, **kwargs) for _ in range(n)])
    policy = make_policy("hinf", gym.make(env_id, **kwargs))
    ob, _ = batched.reset(seed=seed)
    os_, _ = single.reset(seed=seed)
    np.testing.assert_array_equal(ob, os_)
    worst, ends, phases = 0.0, 0, set()
    for _ in range(steps):
        a, _ = policy.predict(os_)
        ob, rb, tb, trb, ib = batched.step(a)
        os_, rs, ts, trs, _ = single.step(a)
        np.testing.assert_array_equal(tb, ts)
        np.testing.assert_array_equal(trb, trs)
        np.testing.assert_allclose(rb, rs, rtol=1e-9, atol=1e-12)
        worst = max(worst, float(np.abs(ob - os_).max()))
        ends += int(np.sum(tb | trb))
        phases |= set(ib["phase"].tolist())
    return worst, ends, phases


def test_matches_single_envs_through_brakes_and_autoreset():
    env_id = "robustarms/UArmII-PAP-v0"  # four phases, brakes engage and release; random load and disturbance
    steps = gym.spec(env_id).max_episode_steps + 40
    worst, ends, phases = _lockstep(env_id, steps)
    assert ends == 3 and phases == {0, 1, 2, 3}  # every instance truncated once, then autoreset
    assert worst < 1e-9  # measured 9e-16


def test_matches_single_envs_on_the_scara_with_a_paper_disturbance():
    worst, _, _ = _lockstep("robustarms/SCARA-v0", 300, n=2, disturbance="paper")
    assert worst < 1e-9


def test_per_instance_disturbances_loads_and_partial_reset():
    venv = BatchedArmEnv("robustarms/UArmII-AAA-v0", 2, disturbance="none")
    values = [np.full((3, 4), 0.05), np.full((3, 4), -0.05)]
    venv.reset(seed=0, options={"load": [0.0, 1.0], "disturbance": [PiecewiseConstant(v, 5.0) for v in values]})
    _, _, _, _, info = venv.step(np.zeros((2, 3), np.float32))
    np.testing.assert_allclose(info["disturbance"], [[0.05] * 3, [-0.05] * 3])
    np.testing.assert_array_equal(info["load"], [0.0, 1.0])
    for _ in range(20):
        venv.step(np.full((2, 3), 0.3, np.float32))
    q_before = venv.q.copy()
    venv.reset(options={"reset_mask": np.array([True, False])})
    np.testing.assert_array_equal(venv.q[0], 0.0)
    np.testing.assert_array_equal(venv.q[1], q_before[1])


def test_bad_input():
    with pytest.raises(ValueError, match="num_envs must be an integer >= 1"):
        BatchedArmEnv("robustarms/UArmII-AAA-v0", 0)
    venv = BatchedArmEnv("robustarms/UArmII-AAA-v0", 2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions: expected shape \(2, 3\) but found \(3,\)"):
        venv.step(np.zeros(3))
    with pytest.raises(ValueError, match="unknown reset options"):
        venv.reset(options={"mass": 1})
