"""The task spec: one validated description of a task that the envs run and every other part reads.

What is checked: ``TaskSpec.make(id, **kw)`` describes exactly the env ``gym.make(id, **kw)`` runs
(every field, every id); bad keywords are refused by the spec with the env's own message (validated
once, in one place); a spec is frozen; a batch built from a spec steps bitwise as one built from the
id; a policy built from a spec acts as one built from the env; and the harness builds no gym env to
learn what a task is.
"""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs as E
from robustarms.baselines import make_policy
from robustarms.envs.arm_env import SPEC_ATTRIBUTES, ArmEnv
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.task_spec import TaskSpec, as_task, task_of

AAA, SCARA = "robustarms/UArmII-AAA-v1", "robustarms/SCARA-v1"


def _same(a, b) -> bool:
    """Equal values: arrays entry by entry, objects (a plan table, the nominal model) field by field."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    if hasattr(a, "__dict__") and not dataclasses.is_dataclass(a) and type(a) is type(b):
        return vars(a).keys() == vars(b).keys() and all(_same(v, vars(b)[k]) for k, v in vars(a).items())
    return a == b


@pytest.mark.parametrize("env_id", E.ALL_IDS)
def test_the_spec_of_an_id_is_the_task_its_env_runs(env_id):
    spec, env = TaskSpec.make(env_id), gym.make(env_id).unwrapped
    for name in SPEC_ATTRIBUTES:
        assert _same(getattr(spec, name), getattr(env, name)), name
    assert spec.env_id == task_of(gym.make(env_id)).env_id == env_id
    assert spec.dt == env.dt == env.physics.timestep * env.frame_skip
    assert (spec.action_size,) == env.action_space.shape and (spec.observation_size,) == env.observation_space.shape
    np.testing.assert_array_equal(spec.initial_reference()[0], env.reference()[0])  # the env after construction


def test_keywords_change_the_spec_as_they_change_the_env():
    kw = dict(load=0.3, setpoint=0.1, hold_time=0.5, tracking_weight=2.0, physics_timestep=0.001, plan="default")
    spec, env = TaskSpec.make("robustarms/UArmII-PPA-v1", **kw), gym.make("robustarms/UArmII-PPA-v1", **kw).unwrapped
    assert spec.episode_steps == env.episode_steps and spec.frame_skip == 5 and spec.load_range == (0.3, 0.3)
    assert [p.duration for p in spec.plan] == [p.duration for p in env.plan]  # PPA's strokes follow the set-point
    assert spec.chosen == kw and spec.weights["tracking"] == 2.0


@pytest.mark.parametrize("env_id, kwargs", [
    (AAA, {"load": 2.0}), (AAA, {"max_speed": 0.0}), (AAA, {"physics_timestep": 0.003}), (AAA, {"frame_skip": 0}),
    (AAA, {"config": "PAP"}), (AAA, {"no_such": 1}), (AAA, {"render_mode": "window"}), (AAA, {"hold_time": 1e9}),
    (SCARA, {"plan": "redundant"}), (SCARA, {"torque_limits": -1.0}), (SCARA, {"mass_scale": 0.0}),
])
def test_a_bad_keyword_is_refused_by_the_spec_with_the_envs_own_message(env_id, kwargs):
    with pytest.raises(ValueError) as from_env:
        gym.make(env_id, **kwargs)
    with pytest.raises(ValueError) as from_spec:
        TaskSpec.make(env_id, **kwargs)
    assert str(from_spec.value) == str(from_env.value)


def test_a_spec_is_frozen_and_its_arrays_are_read_only():
    spec = TaskSpec.make(AAA)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.max_speed = 1.0
    for arr in (spec.active, spec.setpoint, spec.q0, spec.torque_limits, spec.final_targets):
        with pytest.raises(ValueError):
            arr[0] = 1
    env_q0 = gym.make(AAA).unwrapped.q0  # an env's attributes are its spec's, read-only as well
    with pytest.raises(ValueError):
        env_q0[0] = 1


def test_derive_changes_only_what_it_names_and_refuses_an_unknown_keyword():
    spec = TaskSpec.make("robustarms/UArmII-APA-v1", setpoint=0.2)
    heavy = spec.derive(load=0.9, mass_scale=1.2)
    made = TaskSpec.make("robustarms/UArmII-APA-v1", setpoint=0.2, load=0.9, mass_scale=1.2)
    for name in SPEC_ATTRIBUTES:
        assert _same(getattr(heavy, name), getattr(made, name)), name
    assert heavy.env_id == spec.env_id and heavy.chosen == {"setpoint": 0.2, "load": 0.9, "mass_scale": 1.2}
    assert as_task(spec) is spec and as_task(spec, {"load": 0.9}).load_range == (0.9, 0.9)
    with pytest.raises(ValueError, match="derive: unknown keyword argument"):
        spec.derive(config="AAA")


@pytest.mark.parametrize("env_id", [AAA, "robustarms/UArmII-PAP-v1"])
def test_a_batch_built_from_a_spec_steps_as_one_built_from_the_id(env_id):
    kw = {"load": (0.2, 0.8)}
    a, b = BatchedArmEnv(env_id, 3, **kw), BatchedArmEnv(TaskSpec.make(env_id, **kw), 3)
    policy = make_policy("hinf", TaskSpec.make(env_id, **kw))
    oa, _ = a.reset(seed=4)
    ob, _ = b.reset(seed=4)
    for _ in range(300):
        act = policy.predict(oa)[0]
        oa, ra, *_ = a.step(act)
        ob, rb, *_ = b.step(act)
        np.testing.assert_array_equal(oa, ob)
        np.testing.assert_array_equal(ra, rb)


@pytest.mark.parametrize("law", ["hinf", "lin-brandt", "pid", "hinf-i", "adaptive", "pid-tuned"])
def test_a_policy_built_from_the_spec_acts_as_one_built_from_the_env(law):
    env_id = "robustarms/UArmII-APA-v1"
    env = gym.make(env_id)
    obs, _ = env.reset(seed=1)
    from_env, from_spec = make_policy(law, env), make_policy(law, TaskSpec.make(env_id))
    for _ in range(50):
        a = from_env.predict(obs)[0]
        np.testing.assert_array_equal(a, from_spec.predict(obs)[0])
        obs = env.step(a)[0]


def test_the_harness_builds_no_gym_env_to_learn_what_a_task_is(monkeypatch):
    """evaluate() (tracking, L2 gain, worst-case search, robustness suite) and a policy's construction
    read the spec: with the single env's constructor refused, they still run."""
    from robustarms.eval.evaluate import evaluate

    def refused(self, *args, **kwargs):
        raise AssertionError("the harness built a gym env")

    monkeypatch.setattr(ArmEnv, "__init__", refused)
    row = evaluate(AAA, "pid", episodes=2, population=2, iterations=1, repetitions=1, progress=False)
    assert np.isfinite(row["rms_error_deg"]) and np.isfinite(row["l2_gain_worst"]) and 0 <= row["robustness_score"] <= 1
