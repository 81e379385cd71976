"""What a learned agent sees (features, normalisation) and the training reward: the same in training
and evaluation, and each quantity equal to its definition."""

import gymnasium as gym
import numpy as np
import pytest

import robustarms  # noqa: F401
from robustarms.baselines import sb3_predict
from robustarms.baselines.agent_inputs import AgentInputs, AgentPolicy
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.observation import ObsLayout

pytest.importorskip("stable_baselines3")

from robustarms.train.shaping import TrainingReward, check_reward  # noqa: E402

AAA = "robustarms/UArmII-AAA-v1"
PAP = "robustarms/UArmII-PAP-v1"


def _obs_after(env_id, steps, seed=3, torque=0.05):
    env = BatchedArmEnv(env_id, 2)
    obs, _ = env.reset(seed=[seed, seed + 1])
    out = [obs]
    for _ in range(steps):
        obs, *_ = env.step(np.full(env.action_space.shape, torque, np.float32))
        out.append(obs)
    return env, out


def test_error_features_are_the_controlled_joints_errors():
    env, seq = _obs_after(PAP, 30)  # PAP's first phase controls joints 1 and 3 only
    obs = seq[-1]
    x = AgentInputs(3, "error").transform(obs)
    n = 3
    ctrl = obs[:, 5 * n:6 * n] > 0.5
    assert not ctrl.all() and ctrl.any()
    np.testing.assert_array_equal(x[:, :7 * n + 2], obs)
    np.testing.assert_allclose(x[:, 7 * n + 2:8 * n + 2], np.where(ctrl, obs[:, :n] - obs[:, 2 * n:3 * n], 0), rtol=0, atol=0)
    np.testing.assert_allclose(x[:, 8 * n + 2:], np.where(ctrl, obs[:, n:2 * n] - obs[:, 3 * n:4 * n], 0), rtol=0, atol=0)


def test_the_error_integral_sums_e_dt_and_restarts_at_an_episodes_first_observation():
    env, seq = _obs_after(AAA, 40)
    inputs = AgentInputs(3, "error_integral", dt=env.dt)
    for obs in seq:
        x = inputs.transform(obs)
    errors = [AgentInputs(3, "error").errors(o)[0] for o in seq]
    np.testing.assert_allclose(x[:, 9 * 3 + 2:], np.sum(errors, axis=0) * env.dt, rtol=1e-12)
    assert np.abs(x[:, 9 * 3 + 2:]).max() > 0
    first = inputs.transform(seq[0])  # a first observation again: the integral restarts
    np.testing.assert_allclose(first[:, 9 * 3 + 2:], errors[0] * env.dt, rtol=1e-12)


@pytest.mark.parametrize("features", ["raw", "error_integral"])
def test_without_the_progress_input_only_the_progress_entry_is_zero_and_the_integral_still_restarts(features):
    env, seq = _obs_after(AAA, 40)
    with_p, without = AgentInputs(3, features, dt=env.dt), AgentInputs(3, features, dt=env.dt, progress=False)
    p = ObsLayout(3).slices["progress"].start
    for obs in seq + [seq[0]]:  # ends on a first observation: the integral restarts in both
        before = obs.copy()
        x, y = with_p.transform(obs), without.transform(obs)
        np.testing.assert_array_equal(obs, before)  # the caller's observation is left as it was
        assert np.all(y[:, p] == 0) and np.array_equal(np.delete(x, p, axis=1), np.delete(y, p, axis=1))
    assert np.all(seq[-1][:, p] > 0)
    assert AgentInputs.from_dict(without.to_dict()).progress is False and "progress" not in with_p.to_dict()
    with pytest.raises(ValueError, match="progress must be true or false, found 'no'"):
        AgentInputs(3, features, progress="no")


def test_normalisation_is_vecnormalize_s_formula_and_shapes_are_checked():
    inputs = AgentInputs(2, "raw", mean=np.arange(16.0), var=np.full(16, 4.0), clip=3.0)
    x = np.full((1, 16), 7.0)
    np.testing.assert_allclose(inputs.normalize(x)[0], np.clip((7.0 - np.arange(16.0)) / np.sqrt(4.0 + 1e-8), -3, 3))
    with pytest.raises(ValueError, match=r"inputs mean: expected \(16,\) but found \(3,\)"):
        AgentInputs(2, "raw", mean=np.zeros(3), var=np.ones(3))
    with pytest.raises(ValueError, match="features must be one of raw, error, error_integral, error_fine, found 'errors'"):
        AgentInputs(2, "errors")
    with pytest.raises(ValueError, match=r"observation: expected \(B, 16\) but found \(1, 23\)"):
        AgentInputs(2, "error").transform(np.zeros((1, 23)))


def test_training_reward_terms_equal_their_definition():
    n = 3
    obs = np.zeros((1, 7 * n + 2))
    obs[0, 5 * n:6 * n] = [1, 1, 0]  # joints 1, 2 controlled
    obs[0, :n] = np.radians([1.0, -2.0, 30.0])  # q; q_ref = 0; the uncontrolled joint's 30° counts for nothing
    spec = check_reward({"bonus_weight": 0.5, "abs_weight": 0.01, "bonus_width_deg": 2.0})
    extra = TrainingReward.extra(type("R", (), {"spec": spec, "inputs": AgentInputs(n, "error")})(), obs)
    np.testing.assert_allclose(extra, 0.5 * (np.exp(-0.25) + np.exp(-1.0)) - 0.01 * 3.0, rtol=1e-12)
    # locked_weight charges a braked joint's distance from its (held) reference, and nothing else
    obs[0, 6 * n:7 * n] = [0, 0, 1]  # joint 2 locked 30° from its reference
    obs[0, 2 * n + 1] = np.radians(5.0)  # q_ref of controlled joint 1: its error is now -7°
    spec = check_reward({"locked_weight": 0.1, "abs_weight": 0.01})
    extra = TrainingReward.extra(type("R", (), {"spec": spec, "inputs": AgentInputs(n, "error")})(), obs)
    np.testing.assert_allclose(extra, -0.1 * 30.0 - 0.01 * (1.0 + 7.0), rtol=1e-12)
    for bad, msg in (({"bonus": 1}, r"reward: unknown keys \['bonus'\]"), ({"abs_weight": -1}, "abs_weight must be a finite"),
                     ({"bonus_width_deg": 0}, "bonus_width_deg must be > 0"), ([1], "reward must be a mapping")):
        with pytest.raises(ValueError, match=msg):
            check_reward(bad)


@pytest.mark.parametrize("progress_input", [True, False])
def test_an_agent_with_features_and_normalised_observations_acts_alike_in_training_and_through_load_policy(
        tmp_path, progress_input):
    """The model acts on VecNormalize(FeatureVecEnv(...)) observations in training; load_policy must
    rebuild the same inputs from the run folder and give the same action on the raw observation."""
    from stable_baselines3.common.vec_env import VecNormalize

    from robustarms.baselines.residual import compose
    from robustarms.eval.load_policy import load_policy
    from robustarms.train.config import RunConfig
    from robustarms.train.train import make_train_env, train

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_envs: 2, n_steps: 64, batch_size: 64, n_epochs: 1, action_scale: 0.1,\n"
                  "  normalize_reward: true, normalize_obs: true, features: error_integral, reward: {bonus_weight: 0.1},\n"
                  f"  progress_input: {str(progress_input).lower()}}}\n")
    run = train("ppo", AAA, timesteps=256, out=str(tmp_path / "runs"), hyperparams=str(hp), progress=False, eval_freq=0,
                eval_episodes=1)
    loaded = load_policy(str(run), gym.make(AAA))
    assert isinstance(loaded.policy.model, AgentPolicy) and loaded.policy.model.inputs.mean is not None
    assert loaded.policy.model.inputs.progress is progress_input
    venv = make_train_env(RunConfig("ppo", AAA, seed=7, n_envs=2, scale=0.1, normalize_reward=True, env_kwargs={},
                                    features="error_integral", normalize_obs=True, reward={"bonus_weight": 0.1},
                                    progress_input=progress_input))
    venv = VecNormalize.load(str(run / "vecnormalize.pkl"), venv.venv)
    venv.training = False
    model = loaded.policy.model.model
    seen = venv.reset()
    raw_env = venv.venv  # VecNormalize → FeatureVecEnv → TrainingReward → VecMonitor → BatchedVecEnv
    while not hasattr(raw_env, "_obs"):
        raw_env = raw_env.venv
    for _ in range(20):
        raw = raw_env._obs.copy()
        # the same inputs give bitwise the same float64 action; SB3's float32 one to its rounding
        a_train = compose(None, raw, sb3_predict.predict(model, seen, True)[0], 0.1)
        a_eval, _ = loaded.predict(raw)
        np.testing.assert_array_equal(a_eval, a_train)
        np.testing.assert_allclose(a_eval, compose(None, raw, model.predict(seen, deterministic=True)[0], 0.1),
                                   rtol=1e-5, atol=1e-6)
        seen, *_ = venv.step(model.predict(seen, deterministic=True)[0])


def test_predict_refuses_a_nan_observation():
    class Model:
        action_space = gym.spaces.Box(-1, 1, (3,))
        observation_space = gym.spaces.Box(-np.inf, np.inf, (29,))

        def predict(self, x, deterministic=True):
            return np.zeros((len(x), 3)), None

    obs = np.zeros((1, 23))
    obs[0, 4] = np.nan
    with pytest.raises(ValueError, match="non-finite value at index"):
        AgentPolicy(Model(), AgentInputs(3, "error")).predict(obs)


def _sb3_model(algo):
    import stable_baselines3 as sb3

    env = gym.make("robustarms/UArmII-APA-v1")
    kw = {"n_steps": 64} if algo == "PPO" else {"buffer_size": 100}
    model = getattr(sb3, algo)("MlpPolicy", env, seed=0, device="cpu", policy_kwargs={"net_arch": [8]}, **kw)
    return model, np.random.default_rng(0).normal(0, 3, (5, env.observation_space.shape[0]))


@pytest.mark.parametrize("algo", ["PPO", "SAC", "TD3"])
def test_the_fast_predict_is_sb3_s_predict(algo):
    """Stochastic actions bitwise SB3's; deterministic ones SB3's to float32's rounding (they are computed
    in float64: the next test)."""
    import torch

    model, obs = _sb3_model(algo)
    for deterministic in (True, False):
        model.policy.set_training_mode(True)  # as during training: the fast path sets eval mode itself
        for x in (obs, obs[0]):
            torch.manual_seed(1)
            want, _ = model.predict(x, deterministic=deterministic)
            torch.manual_seed(1)
            got, _ = sb3_predict.predict(model, x, deterministic)
            assert got.shape == want.shape and got.dtype == want.dtype
            if deterministic:
                np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)
            else:
                np.testing.assert_array_equal(got, want)
    with pytest.raises(ValueError, match="observation"):  # a mis-shaped observation gets SB3's own error
        sb3_predict.predict(model, obs[:, :5])


def _numpy_mlp(layers, x):
    """A Sequential of Linear and ReLU/Tanh layers (or one Linear), in numpy float64."""
    from torch import nn

    for m in (layers if isinstance(layers, nn.Sequential) else [layers]):
        if isinstance(m, nn.Linear):
            x = x @ m.weight.detach().numpy().astype(np.float64).T + m.bias.detach().numpy().astype(np.float64)
        else:
            x = np.tanh(x) if isinstance(m, nn.Tanh) else np.maximum(x, 0.0)
    return x


@pytest.mark.parametrize("algo", ["PPO", "SAC", "TD3"])
def test_deterministic_actions_are_the_network_in_float64(algo):
    """The deterministic action is the network evaluated in float64 (numpy's, to 1e-12), and predict
    returns it rounded to float32: what makes a seeded episode score the same on CPUs whose float32
    kernels round differently (sb3_predict.deterministic_action_float64)."""
    import torch

    model, obs = _sb3_model(algo)
    p = model.policy
    x = obs.astype(np.float32)
    if algo == "PPO":
        want = _numpy_mlp(p.action_net, _numpy_mlp(p.mlp_extractor.policy_net, x.astype(np.float64)))
    elif algo == "SAC":
        want = np.tanh(_numpy_mlp(p.actor.mu, _numpy_mlp(p.actor.latent_pi, x.astype(np.float64))))
    else:
        want = _numpy_mlp(p.actor.mu, x.astype(np.float64))
    with torch.no_grad():
        f64 = sb3_predict.deterministic_action_float64(p, torch.as_tensor(x)).numpy()
        f32 = p._predict(torch.as_tensor(x), deterministic=True).numpy()
    assert f64.dtype == np.float64
    np.testing.assert_allclose(f64, want, rtol=1e-12, atol=1e-14)  # float32 arithmetic is off by ~1e-7
    assert np.abs(f32 - want).max() > 1e-12  # which this test tells apart
    a = f64.astype(np.float32)
    a = p.unscale_action(a) if p.squash_output else np.clip(a, p.action_space.low, p.action_space.high)
    np.testing.assert_array_equal(sb3_predict.predict(model, x, True)[0], a)


def test_fine_error_features_are_tanh_of_the_error_over_half_a_degree():
    env, seq = _obs_after(PAP, 30)
    obs = seq[-1]
    x = AgentInputs(3, "error_fine").transform(obs)
    e, _ = AgentInputs(3, "error").errors(obs)
    np.testing.assert_array_equal(x[:, :9 * 3 + 2], AgentInputs(3, "error").transform(obs))
    np.testing.assert_allclose(x[:, 9 * 3 + 2:], np.tanh(np.degrees(e) / 0.5), rtol=1e-12)
    assert 0 < np.abs(x[:, 9 * 3 + 2:]).max() < 1


def test_an_agent_deciding_every_k_steps_acts_alike_in_training_and_through_load_policy(tmp_path):
    """action_repeat 3: training plays each decision for 3 control steps (ActionRepeat on single envs);
    load_policy must hold the same action for those 3 steps of a plain env and arrive at the same state."""
    from stable_baselines3.common.vec_env import VecNormalize

    from robustarms.baselines.residual import compose
    from robustarms.eval.load_policy import load_policy
    from robustarms.train.config import RunConfig
    from robustarms.train.train import make_train_env, train

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_envs: 2, n_steps: 32, batch_size: 64, n_epochs: 1, action_scale: 0.1,\n"
                  "  normalize_reward: true, normalize_obs: true, features: error_integral, action_repeat: 3}\n")
    run = train("ppo", AAA, timesteps=128, out=str(tmp_path / "runs"), hyperparams=str(hp), progress=False, eval_freq=0,
                eval_episodes=1)
    loaded = load_policy(str(run), gym.make(AAA))
    assert loaded.policy.model.inputs.action_repeat == 3
    venv = make_train_env(RunConfig("ppo", AAA, seed=7, n_envs=2, scale=0.1, normalize_reward=True, env_kwargs={},
                                    features="error_integral", normalize_obs=True, action_repeat=3))
    venv = VecNormalize.load(str(run / "vecnormalize.pkl"), venv.venv)
    venv.training = False
    model, env = loaded.policy.model.model, gym.make(AAA)
    seen = venv.reset()
    obs, _ = env.reset(seed=7)  # the training env's instance 0
    for _ in range(12):
        np.testing.assert_array_equal(venv.get_original_obs()[0, :len(obs)], obs.astype(np.float32))
        decided = sb3_predict.predict(model, seen[:1], True)[0]  # a batch of one, as the plain env's: BLAS
        for _ in range(3):                                       # rounds by the batch's size
            a_eval, _ = loaded.predict(obs)
            np.testing.assert_array_equal(a_eval, compose(None, obs, decided[0], 0.1))
            obs, *_ = env.step(a_eval)
        seen, *_ = venv.step(np.repeat(decided, 2, axis=0))


def test_a_held_action_is_decided_at_every_episodes_first_observation_and_every_k_steps_after():
    class Model:  # the action is the first feature, so each decision is visible in it
        observation_space = gym.spaces.Box(-np.inf, np.inf, (7 * 2 + 2,), np.float32)
        action_space = gym.spaces.Box(-1, 1, (2,), np.float32)

        def predict(self, x, deterministic=True):
            return np.repeat(np.asarray(x)[..., :1], 2, axis=-1), None

    policy = AgentPolicy(Model(), AgentInputs(2, "raw", action_repeat=3))
    obs = np.zeros((9, 16))
    obs[:, 0] = np.arange(9) + 1.0  # q0 marks the step
    obs[:, 15] = np.r_[0.0, np.full(4, 0.1), 0.0, np.full(3, 0.1)]  # progress 0 again at step 5: a new episode
    acted = [policy.predict(o)[0][0] for o in obs]
    assert acted == [1, 1, 1, 4, 4, 6, 6, 6, 9]


def test_action_repeat_plays_k_control_steps_and_sums_their_rewards_up_to_the_episode_end():
    from robustarms.train.shaping import ActionRepeat

    SCARA = "robustarms/SCARA-v1"
    repeated, plain = ActionRepeat(gym.make(SCARA, duration=0.05), 3), gym.make(SCARA, duration=0.05)  # 5 steps
    repeated.reset(seed=1)
    plain.reset(seed=1)
    a = np.array([0.3, -0.2], np.float32)
    steps = [plain.step(a) for _ in range(5)]
    rewards = [s[1] for s in steps]
    obs, r, term, trunc, _ = repeated.step(a)
    assert r == pytest.approx(sum(rewards[:3]), rel=1e-12) and not (term or trunc)
    np.testing.assert_array_equal(obs, steps[2][0])
    obs, r, term, trunc, _ = repeated.step(a)  # the episode ends after 2 of the 3 steps
    assert r == pytest.approx(sum(rewards[3:]), rel=1e-12) and trunc and steps[4][3]
    np.testing.assert_array_equal(obs, steps[4][0])
    with pytest.raises(ValueError, match="action_repeat must be an integer >= 1, found 0"):
        ActionRepeat(gym.make(SCARA), 0)


def test_nominal_episodes_run_a_fraction_of_the_episodes_with_no_load_and_no_disturbance():
    from robustarms.train.shaping import NominalEpisodes

    env = NominalEpisodes(gym.make("robustarms/UArmII-AAA-v1"), 0.25)
    env.reset(seed=4)
    draws = []
    for _ in range(400):
        _, info = env.reset()
        _, _, _, _, info = env.step(np.zeros(3, np.float32))
        draws.append((info["load"], float(np.abs(info["disturbance"]).max())))
    nominal = [d for load, d in draws if load == 0.0]
    assert 70 <= len(nominal) <= 130 and max(nominal) == 0.0  # binomial(400, 0.25): 100 ± 8.7, undisturbed
    assert min(d for load, d in draws if load != 0.0) > 0.0  # the others: the env's random disturbance
    env.reset(seed=4)
    again = []
    for _ in range(400):
        env.reset()
        again.append(env.unwrapped.load)
    assert again == [load for load, _ in draws]  # seeded by the reset seed
    for _ in range(20):
        env.reset(options={"load": 0.7})
        assert env.unwrapped.load == 0.7  # the caller's options win over the draw
    with pytest.raises(ValueError, match=r"nominal_fraction must be a number in \[0, 1\], found -0.1"):
        NominalEpisodes(gym.make("robustarms/UArmII-AAA-v1"), -0.1)


def test_with_action_repeat_the_training_reward_sums_the_env_s_k_rewards_and_charges_the_terms_k_times():
    from robustarms.baselines.residual import compose
    from robustarms.train.config import RunConfig
    from robustarms.train.train import make_train_env

    venv = make_train_env(RunConfig("ppo", AAA, seed=5, scale=0.1, reward={"abs_weight": 0.01}, action_repeat=3))
    env = gym.make(AAA)
    venv.reset()
    obs, _ = env.reset(seed=5)
    a = np.array([[0.4, -0.3, 0.2]], np.float32)
    for _ in range(4):
        total = 0.0
        for _ in range(3):
            obs, r, *_ = env.step(compose(None, obs, a[0], 0.1))
            total += r
        e = np.degrees(np.abs(obs[:3] - obs[6:9]))  # every joint of AAA is controlled
        _, got, *_ = venv.step(a)
        assert got[0] == pytest.approx(total - 3 * 0.01 * e.sum(), rel=1e-6)
