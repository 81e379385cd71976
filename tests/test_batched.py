"""The batched vector env matches N single environments trajectory for trajectory."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs as E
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


# a SCARA episode is 80 s (8000 steps); 3 s reach its autoreset as well
SHORT = {"robustarms/SCARA-v0": {"duration": 3.0}, "robustarms/SCARA-v1": {"duration": 3.0}}


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_matches_single_envs_through_brakes_and_autoreset(env_id):
    kwargs = SHORT.get(env_id, {})
    steps = gym.make(env_id, **kwargs).unwrapped.episode_steps + 40
    worst, ends, phases = _lockstep(env_id, steps, n=2, **kwargs)
    assert ends == 2 and phases == set(range(len(gym.make(env_id, **kwargs).unwrapped.plan)))  # every phase, then autoreset
    assert worst < 1e-9  # measured ≤ 2.5e-14 (PPA): the single env's reference is computed on Python floats


def test_matches_single_envs_on_the_scara_with_a_paper_disturbance():
    worst, _, _ = _lockstep("robustarms/SCARA-v0", 300, n=2, disturbance="paper")
    assert worst < 1e-9


@pytest.mark.parametrize("env_id", ["robustarms/UArmII-PAP-v0", "robustarms/SCARA-v0"])
def test_an_unstable_state_diverges_alike_on_single_and_batched_envs(env_id):
    """MuJoCo resets a state it finds unstable (|q̇| > 1e10) to q = 0 — on the SCARA that is the target.
    Both envs must end the episode as diverged, with the penalty, not carry on from the reset."""
    kwargs = dict(max_speed=1e4, disturbance="none")  # the speed bound (its largest value) cannot catch it: only MuJoCo's flag
    single = gym.make(env_id, **kwargs)
    single.reset(seed=0)
    single.unwrapped.data.qvel[:] = 1e160
    batched = BatchedArmEnv(env_id, 2, **kwargs)
    batched.reset(seed=0)
    batched.qd[0] = 1e160  # instance 1 runs on undisturbed
    a = np.zeros(single.action_space.shape, np.float32)
    obs_s, r_s, term_s, trunc_s, info_s = single.step(a)
    obs_b, r_b, term_b, trunc_b, info_b = batched.step(np.stack([a, a]))
    assert term_s and info_s["diverged"] and info_s["reward_divergence"] == -100.0 and not trunc_s
    np.testing.assert_array_equal(term_b, [True, False])
    np.testing.assert_array_equal(info_b["diverged"], [True, False])
    np.testing.assert_array_equal(info_b["reward_divergence"], [-100.0, 0.0])
    assert r_b[0] == pytest.approx(r_s, rel=1e-12) and r_b[0] <= -100.0
    np.testing.assert_allclose(obs_b[0], obs_s, rtol=1e-12, atol=0)  # both report the state MuJoCo reset to
    # and the speed bound alike: 60 rad/s against max_speed 50
    single = gym.make(env_id, disturbance="none")
    single.reset(seed=0)
    single.unwrapped.data.qvel[:] = 60.0
    batched = BatchedArmEnv(env_id, 1, disturbance="none")
    batched.reset(seed=0)
    batched.qd[0] = 60.0
    _, r_s, term_s, _, info_s = single.step(a)
    _, r_b, term_b, _, info_b = batched.step(a[None])
    assert term_s and term_b[0] and info_s["diverged"] and info_b["diverged"][0]
    assert r_b[0] == pytest.approx(r_s, rel=1e-12)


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
    with pytest.raises(ValueError, match="num_envs must be an integer in \\[1, 65536\\]"):
        BatchedArmEnv("robustarms/UArmII-AAA-v0", 0)
    venv = BatchedArmEnv("robustarms/UArmII-AAA-v0", 2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions: expected shape \(2, 3\) but found \(3,\)"):
        venv.step(np.zeros(3))
    with pytest.raises(ValueError, match="unknown reset options"):
        venv.reset(options={"mass": 1})


def test_start_noise_and_info_fields_equal_the_single_envs():
    kw = dict(reset_noise_scale=0.05, disturbance="random")
    env_id = "robustarms/UArmII-APA-v1"
    batched = BatchedArmEnv(env_id, 2, **kw)
    singles = [gym.make(env_id, **kw) for _ in range(2)]
    ob, ib = batched.reset(seed=7)
    os_ = np.stack([s.reset(seed=7 + i)[0] for i, s in enumerate(singles)])
    np.testing.assert_array_equal(ob, os_)
    assert np.abs(ob[:, :3]).max() > 1e-3  # the start noise is there
    a = np.array([[0.3, -0.2], [-0.1, 0.4]], np.float32)
    for _ in range(210):  # through APA's phase change at 1 s
        ob, _, _, _, ib = batched.step(a)
        infos = [s.step(a[i])[4] for i, s in enumerate(singles)]
    for k in ("time", "phase", "load", "tracking_error", "controlled", "locked", "torque", "disturbance"):
        np.testing.assert_allclose(ib[k], np.stack([i[k] for i in infos]), rtol=0, atol=1e-9, err_msg=k)
    assert list(ib["phase"]) == [1, 1]


def test_per_instance_starts_in_one_reset_equal_separate_resets():
    """q0 may be one start or one per instance (an (N, n) array, or a list with None for the env's own)."""
    env_id = "robustarms/SCARA-v1"
    target = gym.make(env_id).unwrapped.final_targets
    both = BatchedArmEnv(env_id, 2)
    obs, _ = both.reset(seed=[3, 3], options={"q0": [None, target]})
    own = BatchedArmEnv(env_id, 1)
    np.testing.assert_array_equal(obs[0], own.reset(seed=[3])[0][0])
    np.testing.assert_array_equal(obs[1], own.reset(seed=[3], options={"q0": target})[0][0])
    obs2, _ = both.reset(seed=[3, 3], options={"q0": np.stack([target, target])})
    np.testing.assert_array_equal(obs2[0], obs2[1])
    with pytest.raises(ValueError, match=r"q0: expected \(2,\) or \(2, 2\) but found \(3, 2\)"):
        both.reset(options={"q0": np.zeros((3, 2))})


@pytest.mark.parametrize("env_id, kwargs", [("robustarms/UArmII-PAP-v1", {}), ("robustarms/SCARA-v1", {"duration": 5.0})])
def test_tracking_and_both_l2_passes_in_one_batch_equal_three_batches(env_id, kwargs):
    from robustarms.eval.evaluate import l2_gain_nominal, tracking_and_l2
    from robustarms.eval.metrics import episode_metrics
    from robustarms.eval.rollout import rollout_batched

    policy = make_policy("hinf", gym.make(env_id, **kwargs))
    seeds = [5, 6]  # more than one: the analytic laws take the numpy path in both (one observation: the kernel, 1e-16 apart)
    rec, gain = tracking_and_l2(env_id, policy, seeds, kwargs)
    venv = BatchedArmEnv(env_id, 2, **kwargs)
    alone = rollout_batched(venv, policy, seeds)
    assert gain == l2_gain_nominal(venv, policy, seeds) and gain > 0  # bitwise: each instance is its own
    for k, v in episode_metrics(rec).items():
        np.testing.assert_array_equal(v, episode_metrics(alone)[k], err_msg=k)


@pytest.mark.parametrize("env_id", E.ALL_IDS)
def test_an_undisturbed_episode_on_the_nominal_load_does_not_depend_on_its_seed(env_id):
    """What lets one undisturbed episode stand for every seed's in the L2 gain (eval/evaluate.py
    tracking_batch): the seed draws only the load, the disturbance and the start, all fixed here."""
    from robustarms.eval.rollout import rollout_batched
    from robustarms.eval.worst_case import on_reference_start

    kwargs = {"duration": 5.0} if "SCARA" in env_id else {}
    venv = BatchedArmEnv(env_id, 3, **kwargs)
    policy = make_policy("pd", gym.make(env_id, **kwargs))
    options = {**on_reference_start(venv.task_spec), "load": venv.task_spec.nominal_load, "disturbance": "none"}
    rec = rollout_batched(venv, policy, [0, 1_000_003, 2_000_000], options)
    for k in ("q", "qd", "torque"):
        np.testing.assert_array_equal(rec[k][0], rec[k][1], err_msg=k)
        np.testing.assert_array_equal(rec[k][0], rec[k][2], err_msg=k)
    assert rec["valid"].all()  # whole episodes (the SCARA holds its set-point: q stays where it starts)
