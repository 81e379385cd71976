"""The robustness wrappers change what a policy sees or applies as specified, and are seeded."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs  # noqa: F401
from robustarms.baselines import make_policy
from robustarms.envs.batched import BatchedArmEnv
from robustarms.eval.perturbations import (
    ActuatorLag,
    BatchedPerturbations,
    ObservationDelay,
    RandomTorquePulses,
    TorqueNoise,
    VelocityNoise,
    perturb,
)
from robustarms.eval.robustness import CATEGORY_COLUMNS, robustness_suite

AAA = "robustarms/UArmII-AAA-v0"


def _quiet(**kw):
    return gym.make(AAA, load=0.0, disturbance="none", **kw)


def _run(env, actions, seed):
    obs = [env.reset(seed=seed)[0]]
    infos = []
    for a in actions:
        o, _, _, _, info = env.step(a)
        obs.append(o)
        infos.append(info)
    return np.array(obs), infos


def test_velocity_noise_touches_only_velocities_with_the_given_std_and_is_seeded():
    env = VelocityNoise(_quiet(), std=0.05)
    sl = env.unwrapped.obs_slices["qd"]
    actions = np.zeros((400, 3), np.float32)
    noisy, _ = _run(env, actions, seed=3)
    clean, _ = _run(_quiet(), actions, seed=3)
    diff = noisy - clean
    others = np.ones(diff.shape[1], bool)
    others[sl] = False
    assert np.all(diff[:, others] == 0)
    assert np.std(diff[:, sl]) == pytest.approx(0.05, rel=0.1)
    again, _ = _run(env, actions, seed=3)
    other, _ = _run(env, actions, seed=4)
    np.testing.assert_array_equal(noisy, again)
    assert not np.allclose(noisy, other)


def test_torque_noise_is_added_to_the_command_in_units_of_the_limit():
    env = TorqueNoise(_quiet(), std=0.1)
    a = np.full((300, 3), 0.2, np.float32)
    _, infos = _run(env, a, seed=0)
    applied = np.array([i["torque"] for i in infos]) / env.unwrapped.torque_limits
    assert np.mean(applied) == pytest.approx(0.2, abs=0.02) and np.std(applied) == pytest.approx(0.1, rel=0.15)
    _, again = _run(env, a, seed=0)
    np.testing.assert_array_equal(applied, np.array([i["torque"] for i in again]) / env.unwrapped.torque_limits)


def test_actuator_lag_is_a_first_order_step_response():
    env = ActuatorLag(_quiet(), tau=0.02)
    _, infos = _run(env, np.ones((10, 3), np.float32), seed=0)
    applied = np.array([i["torque"][0] for i in infos]) / env.unwrapped.torque_limits[0]
    alpha = 1 - np.exp(-0.005 / 0.02)
    np.testing.assert_allclose(applied, 1 - (1 - alpha) ** np.arange(1, 11), rtol=1e-6)


def test_observation_delay_returns_the_observation_of_k_steps_ago():
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, (50, 3)).astype(np.float32)
    delayed, _ = _run(ObservationDelay(_quiet(), delay=0.015), actions, seed=0)
    clean, _ = _run(_quiet(), actions, seed=0)
    np.testing.assert_array_equal(delayed[3:], clean[:-3])  # 15 ms = 3 control steps
    np.testing.assert_array_equal(delayed[:3], np.repeat(clean[:1], 3, axis=0))


def test_torque_pulses_are_bounded_pulses_on_top_of_the_disturbance_and_seeded():
    env = RandomTorquePulses(_quiet(), amplitude=0.3, rate=4.0)
    actions = np.zeros((1000, 3), np.float32)  # 5 s
    _, infos = _run(env, actions, seed=1)
    w = np.array([i["disturbance"] for i in infos])
    # rectangular ±0.3 N·m pulses on a zero base; two may overlap on one joint
    assert np.all(np.isin(np.round(np.abs(w), 9), [0.0, 0.3, 0.6])) and np.abs(w).max() >= 0.3
    assert 5 <= np.count_nonzero(np.diff((np.abs(w) > 0).any(axis=1).astype(int)) == 1) <= 40  # ≈ 20 pulses
    _, again = _run(env, actions, seed=1)
    np.testing.assert_array_equal(w, [i["disturbance"] for i in again])
    _, other = _run(env, actions, seed=2)
    assert not np.array_equal(w, [i["disturbance"] for i in other])


def test_bad_wrapper_levels_are_refused():
    with pytest.raises(ValueError, match="std must be a finite number >= 0"):
        VelocityNoise(_quiet(), std=-1)
    with pytest.raises(ValueError, match="delay must be a finite number >= 0"):
        ObservationDelay(_quiet(), delay=float("nan"))


def test_the_suite_s_batch_gives_what_single_perturbed_envs_give_setting_by_setting():
    """Every setting of every category, run as its own single env under perturb() with the suite's
    seed and base keywords: the same success, and the same median final error, as the one batch."""
    from helpers import run_episode, tracking_summary

    from robustarms.eval.robustness import CATEGORIES

    env = gym.make(AAA)
    policy = make_policy("pd", env)
    r = robustness_suite(AAA, policy, repetitions=1, seed=3)
    base = {"load": env.unwrapped.nominal_load, "disturbance": "none"}
    finals, mixed = [], set()
    for cat in CATEGORIES:
        for kw, spec, label in cat.settings(env.unwrapped.robot):
            single = perturb(gym.make(AAA, **{**base, **kw}), spec)
            s = tracking_summary(run_episode(single, policy, seed=3))
            ok = s["final_error_deg"] <= 1.0 and not s["diverged"]
            assert r["robustness_detail"][cat.name][label] == float(ok), (cat.name, label, s)
            finals.append(np.inf if s["diverged"] else s["final_error_deg"])
            mixed.add(ok)
    assert mixed == {True, False}  # the check sees both outcomes (PD fails 0.1 of the limit of torque noise)
    assert r["robustness_error_deg"] == pytest.approx(float(np.median(finals)), rel=1e-6)
    assert r["robustness_score"] == pytest.approx(np.mean([r[c] for c in CATEGORY_COLUMNS]))


def _perturbed_lockstep(env_id, specs, steps, seed=5, instance_kwargs=None, **kwargs):
    """Largest |obs| difference between BatchedPerturbations and single perturbed envs, and the episode ends."""
    instance_kwargs = instance_kwargs or [{}] * len(specs)
    batched = BatchedPerturbations(BatchedArmEnv(env_id, len(specs), instance_kwargs=instance_kwargs, **kwargs), specs)
    single = gym.vector.SyncVectorEnv([lambda s=s, ik=ik: perturb(gym.make(env_id, **{**kwargs, **ik}), s)
                                       for s, ik in zip(specs, instance_kwargs, strict=True)])
    policy = make_policy("hinf", gym.make(env_id, **kwargs))
    ob, _ = batched.reset(seed=seed)
    os_, _ = single.reset(seed=seed)
    worst, ends = float(np.abs(ob - os_).max()), 0
    restarting = np.zeros(len(specs), bool)
    for _ in range(steps):
        a, _ = policy.predict(os_)
        ob, rb, tb, trb, ib = batched.step(a)
        os_, rs, ts, trs, is_ = single.step(a)
        np.testing.assert_array_equal(tb | trb, ts | trs)
        ran = ~restarting  # on an autoreset step the infos are the reset's
        np.testing.assert_allclose(ib["torque"][ran], is_["torque"][ran], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(ib["disturbance"][ran], is_["disturbance"][ran], rtol=1e-9, atol=1e-12)
        restarting = tb | trb
        worst = max(worst, float(np.abs(ob - os_).max()))
        ends += int(np.sum(tb | trb))
    return worst, ends


@pytest.mark.parametrize("env_id", [AAA, "robustarms/UArmII-APA-v0"])  # APA: two active joints of three
def test_batched_perturbations_match_single_wrappers_through_autoreset(env_id):
    specs = [{"velocity_std": 0.03}, {"torque_std": 0.05, "lag_tau": 0.01}, {"delay": 0.015, "velocity_std": 0.01},
             {"pulses": 0.3}, {}]
    steps = gym.make(env_id).unwrapped.episode_steps + 30  # every instance truncates once, then autoresets
    worst, ends = _perturbed_lockstep(env_id, specs, steps, disturbance="none")
    assert ends == len(specs)
    assert worst < 1e-9


def test_batched_instances_take_their_own_plant():
    kwargs = [{"mass_scale": 0.75}, {"friction_scale": 1.25}, {"load": 1.0}]
    worst, _ = _perturbed_lockstep(AAA, [{}] * 3, 300, instance_kwargs=kwargs, disturbance="none")
    assert worst < 1e-9
    with pytest.raises(ValueError, match="instance_kwargs may set only"):
        BatchedArmEnv(AAA, 1, instance_kwargs=[{"frame_skip": 2}])
    with pytest.raises(ValueError, match="expected 2 dicts"):
        BatchedArmEnv(AAA, 2, instance_kwargs=[{}])


def test_unknown_perturbation_is_refused():
    allowed = "pulses, lag_tau, velocity_std, torque_std, delay"
    with pytest.raises(ValueError, match=rf"unknown perturbations \['noise'\]; allowed: {allowed}"):
        perturb(_quiet(), {"noise": 0.1})


def test_unseeded_resets_derive_the_batched_streams_from_the_envs_generator_as_the_single_wrappers_do():
    """reset(seed=None): the single wrappers derive their streams from the env's generator; the batched
    wrapper derives each instance's from that instance's generator, by the same rule. With the env's
    generators in the same state, the streams and so the whole perturbed episode agree."""
    spec = {"velocity_std": 0.03, "torque_std": 0.05, "pulses": 0.3}
    from gymnasium.utils import seeding

    single = perturb(gym.make(AAA, disturbance="none"), spec)
    single.unwrapped.np_random = seeding.np_random(21)[0]  # the env's generator, not the wrappers'
    batched = BatchedPerturbations(BatchedArmEnv(AAA, 1, disturbance="none"), [spec])
    batched.env.set_instance_np_random(0, seeding.np_random(21)[0])
    policy = make_policy("pd", gym.make(AAA))
    os_, _ = single.reset()
    ob, _ = batched.reset()
    np.testing.assert_allclose(ob[0], os_, rtol=0, atol=1e-12)
    for _ in range(400):
        a, _ = policy.predict(os_)
        os_, _, _, _, info_s = single.step(a)
        ob, _, _, _, info_b = batched.step(a[None])
        np.testing.assert_allclose(ob[0], os_, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(info_b["disturbance"][0], info_s["disturbance"], rtol=0, atol=1e-12)
    other = BatchedPerturbations(BatchedArmEnv(AAA, 2, disturbance="none"), [spec, spec])
    o2, _ = other.reset()  # fresh generators: two instances, two streams
    assert not np.array_equal(o2[0, 3:6] - o2[0, 3:6].mean(), o2[1, 3:6] - o2[1, 3:6].mean())


def test_torque_pulses_add_to_a_non_zero_base_disturbance_without_changing_it():
    """On the paper's disturbance, the pulsed episode's w minus the plain episode's w (same seed) is
    pulses only: values in {0, ±a, ±2a}, some of them non-zero; the base signal is untouched."""
    kw = dict(load=0.0, disturbance="paper")
    actions = np.zeros((600, 3), np.float32)
    _, plain = _run(gym.make(AAA, **kw), actions, seed=4)
    _, pulsed = _run(RandomTorquePulses(gym.make(AAA, **kw), amplitude=0.3, rate=4.0), actions, seed=4)
    base = np.array([i["disturbance"] for i in plain])
    extra = np.array([i["disturbance"] for i in pulsed]) - base
    assert np.abs(base).max() > 0.1  # a real base signal
    assert np.all(np.isin(np.round(np.abs(extra), 9), [0.0, 0.3, 0.6])) and np.count_nonzero(extra) > 0
    assert np.count_nonzero(extra) < extra.size / 2  # pulses, not a shift of the whole signal


@pytest.mark.parametrize("policy_name", ["pd", "pid"])  # pid: a stateful law, restarted per instance
def test_an_unseeded_category_run_once_gives_the_suite_of_every_repetition(policy_name):
    """The model, lag and delay categories are deterministic on the nominal load without w, so their
    repetitions are one episode; running it once must give every number the full suite gives."""
    from robustarms.eval.robustness import CATEGORIES

    env_id = "robustarms/UArmII-PAP-v1"
    policy = make_policy(policy_name, gym.make(env_id))
    once = robustness_suite(env_id, policy, repetitions=2, seed=11)
    full = robustness_suite(env_id, policy, repetitions=2, seed=11, once_unseeded=False)
    assert {c.name for c in CATEGORIES if not c.seeded} == {"model", "actuator_lag", "delay"}
    for k in ("robustness_score", "robustness_error_deg", "robustness_detail", *CATEGORY_COLUMNS):
        assert once[k] == full[k], k
    np.testing.assert_array_equal(once["episodes"]["final_error_deg"], full["episodes"]["final_error_deg"])
    assert once["intervals"] == full["intervals"]
