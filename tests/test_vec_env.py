"""The SB3 VecEnv over the batched env gives DummyVecEnv's transitions, and SB3 trains on it."""

import gymnasium as gym
import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from stable_baselines3.common.env_checker import check_env  # noqa: E402
from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

from robustarms.train.config import RunConfig  # noqa: E402
from robustarms.train.train import make_train_env  # noqa: E402
from robustarms.train.vec_env import BatchedVecEnv  # noqa: E402

SHORT = {"plan": [{"controlled": (0, 1, 2), "duration": 0.2}], "hold_time": 0.05}  # 50-step episodes: autoresets


def _lockstep(env_id, n, steps, residual=None, scale=1.0, env_kwargs=None, seed=3, nominal_fraction=0.0, loads=None):
    """Steps the batched and the dummy training env side by side; the loads of the dummy's episodes go
    into ``loads`` (their first step's info)."""
    kw = {"env_kwargs": env_kwargs, "nominal_fraction": nominal_fraction}
    config = RunConfig("ppo", env_id, seed=seed, n_envs=n, residual=residual, scale=scale, **kw)
    batched, dummy = make_train_env(config, vec_env="batched"), make_train_env(config, vec_env="dummy")
    ob, od = batched.reset(), dummy.reset()
    np.testing.assert_allclose(ob, od, rtol=0, atol=1e-12)
    rng = np.random.default_rng(0)
    ends, first = 0, np.ones(n, bool)
    for _ in range(steps):
        a = rng.uniform(-1, 1, (n,) + batched.action_space.shape).astype(np.float32)
        ob, rb, db, ib = batched.step(a)
        od, rd, dd, id_ = dummy.step(a)
        np.testing.assert_array_equal(db, dd)
        np.testing.assert_allclose(ob, od, rtol=0, atol=1e-9)
        np.testing.assert_allclose(rb, rd, rtol=1e-6)
        for i in np.flatnonzero(dd):
            np.testing.assert_allclose(ib[i]["terminal_observation"], id_[i]["terminal_observation"], rtol=0, atol=1e-9)
            assert ib[i]["TimeLimit.truncated"] == id_[i]["TimeLimit.truncated"]
            assert ib[i]["episode"]["l"] == id_[i]["episode"]["l"]
            assert ib[i]["episode"]["r"] == pytest.approx(id_[i]["episode"]["r"], rel=1e-5)
        if loads is not None:
            loads += [id_[i]["load"] for i in np.flatnonzero(first)]
        first = dd
        ends += int(dd.sum())
    return ends


@pytest.mark.parametrize("residual, scale", [(None, 1.0), (None, 0.1), ("hinf", 0.02)])
def test_same_transitions_as_dummy_vec_env_through_autoreset(residual, scale):
    ends = _lockstep("robustarms/UArmII-AAA-v1", 3, 130, residual, scale, SHORT)
    assert ends == 6  # each of 3 instances ended twice: terminal observations compared


def test_same_transitions_on_an_underactuated_env_with_brakes():
    plan = [{"controlled": (1, 2), "duration": 0.1}, {"controlled": (0, 2), "duration": 0.1, "locked": (1,)}]
    assert _lockstep("robustarms/UArmII-APA-v1", 2, 90, env_kwargs={"plan": plan, "hold_time": 0.0}) == 4


def test_nominal_episodes_are_the_same_on_the_batched_env_as_on_single_envs():
    """nominal_fraction 0.5: about half the episodes at load 0 (the rest drawn on [0, 1]), the same
    instances' episodes on both (the transitions are compared: a load or a disturbance apart shows)."""
    loads = []
    assert _lockstep("robustarms/UArmII-AAA-v1", 4, 300, env_kwargs=SHORT, nominal_fraction=0.5, loads=loads) == 24
    nominal = sum(load == 0.0 for load in loads)
    assert len(loads) == 24 and 6 <= nominal <= 18  # binomial(24, 0.5): 12 ± 2.4


ROBUST = {"probability": 0.5, "adversary_fraction": 0.25}


@pytest.mark.parametrize("kwargs, message", [
    ({"vec_env": "subproc"}, r"vec_env must be auto, dummy or batched, found 'subproc'"),
    ({"vec_env": "batched", "action_repeat": 2}, r"action_repeat 2 needs single envs .*found vec_env='batched'"),
    ({"robust": ROBUST, "nominal_fraction": 0.25}, r"nominal_fraction 0.25 cannot be used with robust randomization"),
    ({"stagger": True}, r"stagger needs the batched env: .*n_envs=1"),
    ({"stagger": True, "robust": ROBUST, "n_envs": 2}, r"stagger needs the batched env: .*robust=True"),
])
def test_make_train_env_refuses_what_its_envs_cannot_do(kwargs, message):
    """Called directly (as the tests and scripts do, not through ``plan``): each refusal names the setting."""
    kwargs = dict(kwargs)
    vec_env = kwargs.pop("vec_env", "auto")
    with pytest.raises(ValueError, match=message):
        make_train_env(RunConfig("ppo", "robustarms/UArmII-AAA-v1", env_kwargs=SHORT, **kwargs), vec_env=vec_env)


def test_divergence_ends_like_dummy_vec_env():
    kw = {"max_speed": 3.0, "disturbance": "none"}
    assert _lockstep("robustarms/SCARA-v1", 2, 120, env_kwargs=kw) >= 2


def test_full_infos_carry_the_envs_info_per_instance():
    venv = BatchedVecEnv("robustarms/UArmII-AAA-v1", 2, env_kwargs={**SHORT, "load": 0.4}, full_infos=True)
    venv.reset()
    _, _, _, infos = venv.step(np.zeros((2, 3), np.float32))
    assert [i["load"] for i in infos] == [0.4, 0.4] and infos[1]["torque"].shape == (3,) and infos[0]["phase"] == 0


def test_passes_sb3_checks_and_trains_ppo_and_sac():
    venv = BatchedVecEnv("robustarms/UArmII-AAA-v1", 4, env_kwargs=SHORT)
    assert venv.get_attr("dt") == [0.005] * 4 and venv.env_method("initial_reference")[0][0].shape == (3,)
    check_env(gym.make("robustarms/UArmII-AAA-v1", **SHORT), warn=False)  # the single env each instance is
    venv = make_train_env(RunConfig("ppo", "robustarms/UArmII-AAA-v1", n_envs=8, scale=0.1, normalize_reward=True,
                                    env_kwargs=SHORT))
    assert isinstance(venv, VecNormalize)
    ppo = sb3.PPO("MlpPolicy", venv, n_steps=16, batch_size=32, n_epochs=1, device="cpu", seed=0)
    ppo.learn(512)  # 64 steps per instance: every one ends a 50-step episode
    assert ppo.num_timesteps == 512 and len(ppo.ep_info_buffer) >= 8  # VecMonitor reported episodes
    sac = sb3.SAC("MlpPolicy", make_train_env(RunConfig("sac", "robustarms/UArmII-AAA-v1", n_envs=4, scale=0.1,
                                                        env_kwargs=SHORT)),
                  learning_starts=32, batch_size=16, device="cpu", seed=0)
    sac.learn(128)
    assert sac.num_timesteps == 128 and sac.replay_buffer.size() > 0


def test_stagger_cuts_each_first_episode_so_the_instances_spread_over_the_episode():
    n = 4
    stag = BatchedVecEnv("robustarms/UArmII-AAA-v1", n, scale=0.1, env_kwargs=SHORT, stagger=True)
    plain = BatchedVecEnv("robustarms/UArmII-AAA-v1", n, scale=0.1, env_kwargs=SHORT)
    T = stag.venv.task_spec.episode_steps
    for v in (stag, plain):
        v.seed(5)
    os_, op = stag.reset(), plain.reset()
    lengths, count = [[] for _ in range(n)], np.zeros(n, int)
    for t in range(2 * T):
        a = np.full((n, 3), 0.01, np.float32)
        os_, _, ds, infos = stag.step(a)
        op, _, dp, _ = plain.step(a)
        count += 1
        if t < T - (n - 1) * T // n - 1:  # before the first cut both step the same
            np.testing.assert_array_equal(os_, op)
        for i in np.flatnonzero(ds):
            assert infos[i]["TimeLimit.truncated"] and "terminal_observation" in infos[i]
            lengths[i].append(int(count[i]))
            count[i] = 0
    assert [l[0] for l in lengths] == [T - i * T // n for i in range(n)]  # instance 0 runs its whole episode
    assert all(set(l[1:]) == {T} for l in lengths)  # then every episode its whole length
    assert (count == np.array([0, T // 4, T // 2, 3 * T // 4])).all()  # evenly spaced from then on
