"""The robust kind: randomization within the declared ranges (seeded), the adversarial loop."""

import json

import gymnasium as gym
import numpy as np
import pytest

import robustarms  # noqa: F401

pytest.importorskip("stable_baselines3")

from robustarms.train.robust import RANGES, RandomizedEnv, check_robust, draw_perturbation  # noqa: E402

AAA = "robustarms/UArmII-AAA-v1"


def test_draws_fall_in_their_declared_ranges_with_the_given_probability_and_are_seeded():
    rng = np.random.default_rng(0)
    draws = [draw_perturbation(rng, 0.5, 0.1) for _ in range(2000)]
    for name, (low, high, what) in RANGES.items():
        values = [d[0 if what == "plant" else 1].get(name) for d in draws]
        chosen = np.array([v for v in values if v is not None])
        scale = 0.1 if name == "pulses" else 1.0
        assert 0.45 < len(chosen) / len(draws) < 0.55, name  # each drawn with probability 0.5
        assert chosen.min() >= low * scale and chosen.max() <= high * scale, name
        assert chosen.max() - chosen.min() > 0.9 * (high - low) * scale, name  # the whole range is used
    again = np.random.default_rng(0)
    assert [draw_perturbation(again, 0.5, 0.1) for _ in range(2000)] == draws
    assert draw_perturbation(np.random.default_rng(1), 0.0, 0.1) == ({}, {})


def test_the_training_ranges_are_the_robustness_suite_s_levels_spanned():
    """RANGES is read from the suite's categories (one definition): every level the suite scores lies in
    the range the robust kind trains on, whose top is the largest level; the draw order stays as shipped."""
    from robustarms.envs import UARM2
    from robustarms.eval.robustness import CATEGORIES

    assert list(RANGES) == ["mass_scale", "inertia_scale", "friction_scale", "velocity_std", "torque_std", "lag_tau",
                            "delay", "pulses"]  # the order of the draws the shipped robust agents trained with
    for c in CATEGORIES:
        for plant, spec, _ in c.settings(UARM2):
            for key, level in {**plant, **spec}.items():
                if key == "load":  # the env's own randomization covers the load
                    continue
                low, high, _ = RANGES[key]
                scale = UARM2.random_amplitude if c.per_robot else 1.0
                assert low * scale <= level <= high * scale, (c.name, key, level)
        levels = [v for _, spec, _ in c.settings(UARM2) for v in spec.values()]
        if levels:
            key = next(iter(c.ranges))
            assert RANGES[key][1] * (UARM2.random_amplitude if c.per_robot else 1.0) == pytest.approx(max(levels))


def test_a_randomized_episode_is_seeded_and_runs_on_the_drawn_plant_and_perturbations():
    env = RandomizedEnv(AAA, probability=1.0)  # everything drawn
    obs, info = env.reset(seed=3)
    drawn = info["perturbation"]
    assert set(drawn) == set(RANGES) | {"adversary"}
    nominal = gym.make(AAA).unwrapped.plant_params
    np.testing.assert_allclose(np.array(env.env.unwrapped.plant_params.masses),
                               np.array(nominal.masses) * drawn["mass_scale"])
    wrappers = []
    w = env.env
    while isinstance(w, gym.Wrapper):
        wrappers.append(type(w).__name__)
        w = w.env
    assert {"VelocityNoise", "TorqueNoise", "ActuatorLag", "ObservationDelay", "RandomTorquePulses"} <= set(wrappers)
    steps = [env.step(np.zeros(3))[0] for _ in range(50)]
    obs2, info2 = env.reset(seed=3)
    np.testing.assert_array_equal(obs, obs2)
    assert info2["perturbation"] == drawn
    np.testing.assert_array_equal(steps, [env.step(np.zeros(3))[0] for _ in range(50)])
    assert env.reset(seed=4)[1]["perturbation"] != drawn


def test_an_adversary_replaces_the_disturbance_of_its_share_of_episodes():
    from robustarms.envs.disturbances import PiecewiseConstant

    env = RandomizedEnv(AAA, probability=0.0, adversary_fraction=1.0)
    u = env.env.unwrapped
    signal = PiecewiseConstant(np.full((3, 4), 0.07), u.episode_steps * u.dt)
    env.set_adversary(signal)
    _, info = env.reset(seed=0)
    assert info["perturbation"] == {"adversary": True}
    _, _, _, _, step = env.step(np.zeros(3))
    np.testing.assert_allclose(step["disturbance"], 0.07)


def test_the_adversarial_loop_runs_on_a_tiny_budget(tmp_path):
    from robustarms.eval.load_policy import load_policy
    from robustarms.train.train import train

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_envs: 2, n_steps: 64, batch_size: 64, n_epochs: 1, action_scale: 0.1,\n"
                  "  policy_kwargs: {net_arch: [8]},\n"
                  "  robust: {probability: 0.5, adversary_every: 128, adversary_fraction: 0.5, population: 2, iterations: 1}}\n")
    run = train("ppo", AAA, timesteps=384, out=str(tmp_path / "runs"), hyperparams=str(hp), progress=False, eval_freq=0,
                eval_episodes=1, robust=True)
    assert run.name == "UArmII-AAA-v1_0" and run.parent.name == "robust-ppo"
    searches = json.loads((run / "adversary.json").read_text())
    assert [s["steps"] for s in searches] == [128, 256, 384] and all(s["gain"] > 0 for s in searches)
    loaded = load_policy(str(run), gym.make(AAA))
    assert loaded.kind == "robust" and loaded.name == "robust-ppo@UArmII-AAA-v1_0"


@pytest.mark.parametrize("spec, message", [
    ({"probabilty": 0.5}, r"robust: unknown keys \['probabilty'\]"),
    ({"probability": 1.5}, r"robust: probability must be a number in \[0, 1\], found 1.5"),
    ({"population": 1}, r"robust: population must be an integer >= 2, found 1"),
    ([1], r"robust must be a mapping"),
])
def test_bad_robust_settings_are_refused(spec, message):
    with pytest.raises(ValueError, match=message):
        check_robust(spec)
