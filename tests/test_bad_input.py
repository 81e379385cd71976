"""Every bad input gets a ValueError that names what was wrong; random valid input never breaks."""

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import robustarms.envs as E

AAA = "robustarms/UArmII-AAA-v0"


@pytest.mark.parametrize("config", ["PPP", "AXA", "AA", "aaa", 3])
def test_unknown_configuration_lists_the_valid_ones(config):
    with pytest.raises(ValueError, match="AAA, AAP, APA, PAA, APP, PAP, PPA"):
        gym.make(AAA, config=config)


def test_plan_controlling_too_many_joints_names_the_phase():
    plan = [{"controlled": (1, 2), "duration": 1.0}, {"controlled": (0, 1, 2), "duration": 1.0}]
    with pytest.raises(ValueError, match=r"phase 1 .*controls 3 joints but only 2 free active"):
        gym.make("robustarms/UArmII-APA-v0", plan=plan)
    with pytest.raises(ValueError, match=r"phase 0 .*only 1 free active"):
        gym.make("robustarms/UArmII-APA-v0", plan=[{"controlled": (1, 2), "duration": 1.0, "locked": (0,)}])


@pytest.mark.parametrize("plan, message", [
    ([{"controlled": (0,), "duration": 1.0}], r"phase 0 .*passive joints \[1\] are neither controlled nor locked"),
    ([{"controlled": (1,), "duration": -1.0}], r"phase 0 .*duration must be a finite number > 0"),
    ([{"controlled": (1,), "duration": 1.0, "locked": (1,)}], "both controlled and locked"),
    ([{"controlled": (1, 5), "duration": 1.0}], "integers in 0..2"),
    ([{"controlled": (1,), "duration": 1.0, "target": (0.1, 0.2)}], "target must be 1 finite angles"),
    ([{"controlled": (1,), "duration": 1.0, "profile": "cubic"}], "profile must be one of"),
    ([{"controlled": (1,), "duration": 1.0, "speed": 3}], "unknown phase keys"),
    ([{"duration": 1.0}], "needs the key 'controlled'"),
    ([], "at least one phase"),
    ("fast", "plan must be 'default', 'redundant'"),
])
def test_bad_plans(plan, message):
    with pytest.raises(ValueError, match=message):
        gym.make("robustarms/UArmII-APA-v0", plan=plan)


def test_redundant_plan_only_for_apa():
    with pytest.raises(ValueError, match="APA only"):
        gym.make(AAA, plan="redundant")


@pytest.mark.parametrize("load, message", [
    (-0.1, r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction of the rated payload\), found -0.1"),
    ((0.5, 0.2), r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction of the rated payload\), found \(0.5, 0.2\)"),
    ((-1, 1), r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction of the rated payload\), found \(-1, 1\)"),
    (float("nan"), r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction of the rated payload\), found nan"),
    ((0, 1, 2), r"load must be a number or a \(low, high\) pair, found \(0, 1, 2\)"),
    ("heavy", r"load must be a number or a \(low, high\) pair, found 'heavy'"),
])
def test_bad_load(load, message):
    with pytest.raises(ValueError, match=message):
        gym.make(AAA, load=load)


def test_bad_load_in_reset_options_and_unknown_option():
    env = gym.make(AAA)
    with pytest.raises(ValueError, match=r"load must satisfy 0 <= low <= high <= 1 \(ε, a fraction .*\), found -1.0"):
        env.reset(options={"load": -1.0})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"mass": 1.0})


@pytest.mark.parametrize("kwargs, message", [
    ({"disturbance": "wind"}, "unknown disturbance 'wind'; valid: none, paper, random"),
    ({"disturbance_amplitude": -1.0, "disturbance": "random"}, "disturbance_amplitude"),
    ({"plane": "sideways"}, "plane must be 'horizontal' or 'vertical'"),
    ({"mass_scale": [1.0, 2.0]}, r"mass_scale: expected a positive scalar or 3 positive values, found \[1.0, 2.0\]"),
    ({"friction_scale": -1.0}, "friction_scale: expected finite non-negative"),
    ({"torque_limits": [1.0, 0.0, 1.0]}, "torque_limits must be > 0"),
    ({"setpoint": [0.1, 0.2]}, "setpoint: expected a finite scalar or 3 values"),
    ({"frame_skip": 0}, r"frame_skip must be an integer in \[1, 1000\]"),
    ({"render_mode": "ascii"}, "render_mode must be one of"),
])
def test_bad_kwargs(kwargs, message):
    with pytest.raises(ValueError, match=message):
        gym.make(AAA, **kwargs)


def test_bad_actions():
    env = gym.make(AAA)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be finite"):
        env.step(np.array([0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match=r"Action dimension mismatch: expected shape \(3,\) but found \(2,\)"):
        env.step(np.zeros(2))


def test_out_of_range_actions_are_clipped():
    a, b = gym.make(AAA, disturbance="none", load=0.0), gym.make(AAA, disturbance="none", load=0.0)
    a.reset(seed=0)
    b.reset(seed=0)
    for _ in range(20):
        oa, *_ = a.step(np.array([5.0, -3.0, 0.5]))
        ob, *_ = b.step(np.array([1.0, -1.0, 0.5]))
    np.testing.assert_array_equal(oa, ob)


def test_observation_layout_mismatch():
    env = gym.make("robustarms/SCARA-v0").unwrapped
    with pytest.raises(ValueError, match=r"expected shape \(16,\) or \(B, 16\) for a 2-joint arm but found \(23,\)"):
        env.layout.split(np.zeros(23))


def test_callable_disturbance_must_return_joint_torques():
    env = gym.make(AAA, disturbance=lambda t: np.zeros(2))
    with pytest.raises(ValueError, match="must return 3 finite torques"):
        env.reset(seed=0)
        env.step(np.zeros(3))


@st.composite
def config_and_plan(draw):
    config = draw(st.sampled_from(E.CONFIGS))
    active = np.array([c == "A" for c in config])
    phases = []
    for _ in range(draw(st.integers(1, 3))):
        locked = [j for j in range(3) if draw(st.booleans())]
        if all(j in locked for j in np.flatnonzero(active)):  # at least one active joint must be free
            locked = [j for j in locked if not active[j]]
        fa = [j for j in range(3) if active[j] and j not in locked]
        fp = [j for j in range(3) if not active[j] and j not in locked]
        while len(fp) > len(fa):  # lock passive joints until the free actives can drive the rest
            locked.append(fp.pop())
        extra = [j for j in fa if draw(st.booleans())][: len(fa) - len(fp)]
        controlled = fp + extra or fa[:1]
        phases.append({"controlled": tuple(controlled), "locked": tuple(sorted(locked)),
                       "duration": draw(st.floats(0.02, 0.3)), "profile": draw(st.sampled_from(["quintic", "step"]))})
    return config, phases


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(config_and_plan(), st.integers(0, 2**16), st.sampled_from(["none", "paper", "random"]),
       st.floats(0, 1), st.sampled_from(["horizontal", "vertical"]))
def test_random_configurations_plans_and_actions_never_break(cp, seed, disturbance, load, plane):
    config, plan = cp
    env = gym.make(f"robustarms/UArmII-{config}-v1", plan=plan, disturbance=disturbance, load=load, plane=plane,
                   hold_time=0.05)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for _ in range(env.unwrapped.episode_steps):
        action = rng.uniform(-1.5, 1.5, env.action_space.shape)
        obs, r, term, trunc, info = env.step(action)
        assert np.all(np.isfinite(obs)) and np.isfinite(r)
        assert obs.shape == env.observation_space.shape
        locked = np.flatnonzero(info["locked"])
        assert set(locked) == set(plan[info["phase"]]["locked"])
        if term or trunc:
            break
    assert trunc or info["diverged"]


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_misdimensioned_actions_raise_gymnasiums_mujoco_message(env_id):
    """Gymnasium's own test_mujoco_action_dimensions, on our ids: every mis-dimensioned action raises
    ValueError("Action dimension mismatch ...") and names the shapes."""
    env = gym.make(env_id, disable_env_checker=True)
    env.reset(seed=0)
    (n,) = env.action_space.shape
    for bad in (np.zeros(n - 1), np.zeros(n + 1), np.zeros(()), np.zeros((1, n)), np.zeros((n, 1)) if n > 1 else np.zeros((2,))):
        with pytest.raises(ValueError, match=rf"Action dimension mismatch: expected shape \({n},\) but found"):
            env.step(bad)


def test_unknown_scara_keyword_and_complex_action():
    with pytest.raises(ValueError, match=r"unknown keyword argument 'config' for SCARAEnv"):
        gym.make("robustarms/SCARA-v1", config="AAA")
    env = gym.make("robustarms/UArmII-AAA-v1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be real"):
        env.step(np.array([1j, 0, 0]))
