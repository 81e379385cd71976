"""The compiled task step (envs/task_kernel.py) equals the numpy task step it replaces, on every id.

Each check wraps a batched env's ``task.outcome`` so that every step of a whole episode is computed
both ways from the same state (through every phase change and brake), plus the same step with
diverging states injected (a speed above the bound, NaN, an unstable MuJoCo state, an instance not
running); and the controls (clip, torques, disturbance row) both ways.
"""

from __future__ import annotations

import numpy as np
import pytest

from robustarms import envs as E
from robustarms.envs import task_kernel
from robustarms.envs.batched import BatchedArmEnv
from robustarms.envs.task import Task

pytestmark = pytest.mark.skipif(not task_kernel.AVAILABLE, reason="numba is not installed")


def _same(got, want):
    obs, reward, terms, diverged, truncated, e = got
    obs_n, reward_n, terms_n, diverged_n, truncated_n, e_n = want
    np.testing.assert_allclose(obs, obs_n, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(reward, reward_n, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(e, e_n, rtol=1e-12, atol=1e-12)
    assert list(terms) == list(terms_n)
    for k in terms:
        np.testing.assert_allclose(terms[k], terms_n[k], rtol=1e-12, atol=1e-15, err_msg=k)
    np.testing.assert_array_equal(diverged, diverged_n)
    np.testing.assert_array_equal(truncated, truncated_n)


def _numpy(task: Task, *args):
    with np.errstate(over="ignore"):  # the injected 1e160 speed squares to inf in both paths
        return task.outcome_numpy(*args)


def _checked(task: Task, seen: dict):
    assert task.compiled
    compiled = task.outcome

    def both(q, qd, a, stable, run):
        got = compiled(q, qd, a, stable, run)
        _same(got, _numpy(task, q, qd, a, stable, run))
        seen["phases"].update(task.phase.tolist())
        seen["truncated"] |= bool(got[4].any())
        if seen["steps"] % 97 == 0:  # the same step with diverging states injected
            bad_q, bad_qd = q.copy(), qd.copy()
            bad_qd[0, -1] = 1e160
            bad_q[1 % len(q), 0] = np.nan
            bad_qd[1 % len(q), 0] = -np.inf
            unstable = np.array(stable, bool).copy()
            unstable[-1] = False
            bad = compiled(bad_q, bad_qd, a, unstable, run)
            _same(bad, _numpy(task, bad_q, bad_qd, a, unstable, run))
            assert bad[3].all() and np.isfinite(bad[0]).all()
            idle = run.copy()
            idle[0] = False
            _same(compiled(bad_q, bad_qd, a, unstable, idle), _numpy(task, bad_q, bad_qd, a, unstable, idle))
        seen["steps"] += 1
        return got

    task.outcome = both


@pytest.mark.parametrize("env_id", [*E.ENV_IDS, "robustarms/UArmII-PAP-v0"])
def test_the_compiled_task_step_equals_the_numpy_step_over_a_whole_episode(env_id):
    kwargs = {"duration": 3.0} if "SCARA" in env_id else {}
    env = BatchedArmEnv(env_id, 3, **kwargs, reset_noise_scale=0.05)
    seen = {"phases": set(), "truncated": False, "steps": 0}
    _checked(env.task, seen)
    rng = np.random.default_rng(0)
    env.reset(seed=5)
    for _ in range(env.task.episode_steps):
        env.step(rng.uniform(-1.5, 1.5, env.action_space.shape))  # out of range too: clipped
    assert seen["truncated"] and seen["phases"] == set(range(len(env.task.table)))
    env.close()


def test_the_compiled_controls_equal_numpy_and_refuse_a_non_finite_action():
    env = BatchedArmEnv("robustarms/UArmII-APA-v1", 4, disturbance="random")
    env.reset(seed=1)
    task = env.task
    task.step_count[:] = [0, 3, 17, 400]
    a = np.random.default_rng(2).uniform(-2, 2, env.action_space.shape)
    a_c, a_n = a.copy(), a.copy()
    torque, w = task.controls(a_c)
    task.compiled = False
    torque_n, w_n = task.controls(a_n)
    np.testing.assert_array_equal(a_c, a_n)
    np.testing.assert_array_equal(torque, torque_n)
    np.testing.assert_array_equal(w, w_n)
    assert np.abs(a_c).max() == 1.0 and np.abs(a).max() > 1.0
    assert np.all(w == task.w[np.arange(4), task.step_count]) and np.any(w != 0)
    task.compiled = True
    bad = a.copy()
    bad[2, 0] = np.nan
    assert task.controls(bad) is None and np.array_equal(bad[[0, 1, 3]], a[[0, 1, 3]])
    env.close()


@pytest.mark.parametrize("env_id", ["robustarms/UArmII-PAP-v1", "robustarms/SCARA-v1"])
def test_the_single_env_info_is_instance_0_of_the_batched_info(env_id):
    # Task.info builds the single env's dict directly (for speed); it must stay row 0 of Task.infos
    env = BatchedArmEnv(env_id, 1)
    env.reset(seed=3)
    rng = np.random.default_rng(4)
    task = env.task
    for _ in range(900):  # through PAP's first phase change at 4 s
        a = rng.uniform(-1, 1, env.action_space.shape)
        torque, w = task.controls(a.copy())
        *_, info = env.step(a)
    obs, reward, terms, diverged, truncated, e = task.outcome(env.q, env.qd, a, np.ones(1, bool), np.ones(1, bool))
    rows = task.infos(torque, w, diverged, terms, e)
    one = task.info(torque, w, diverged, terms, e)
    assert list(one) == list(rows) and task.phase[0] >= (1 if "PAP" in env_id else 0)
    for key, value in rows.items():
        np.testing.assert_array_equal(one[key], value[0], err_msg=key)
    env.close()
