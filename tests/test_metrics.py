"""Metric functions against hand-computed cases, and the L2 gains of the H∞ law."""

import gymnasium as gym
import numpy as np
import pytest
from helpers import make_envs, rollout

import robustarms.envs  # noqa: F401
from robustarms.baselines import HInfPolicy
from robustarms.eval import metrics as M
from robustarms.eval.metrics import aggregate, episode_metrics
from robustarms.eval.worst_case import worst_case_gain

DT = 0.001
T = np.arange(1, 2001) * DT  # 2 s


def test_rms_and_max_of_known_signals():
    # joint 0: A sin(2π t) over whole periods (RMS A/√2); joint 1 not controlled (ignored, however large)
    A = 0.3
    e = np.stack([A * np.sin(2 * np.pi * T), 100 * np.ones_like(T)], axis=-1)[None]
    ctrl = np.zeros_like(e, bool)
    ctrl[..., 0] = True
    valid = np.ones(e.shape[:2], bool)
    assert M.rms_error(e, ctrl, valid)[0] == pytest.approx(A / np.sqrt(2), rel=1e-6)
    assert M.max_error(e, ctrl, valid)[0] == pytest.approx(A, rel=1e-6)
    # two controlled joints with constant errors 3 and 4: mean over joints of e² = 12.5
    e2 = np.broadcast_to([3.0, 4.0], (1, 10, 2))
    assert M.rms_error(e2, np.ones_like(e2, bool), np.ones((1, 10), bool))[0] == pytest.approx(np.sqrt(12.5))


def test_settle_time_of_known_signals():
    t = T[None]
    valid = np.ones_like(t, bool)
    decay = np.exp(-T)[None]  # enters 0.2 at t = ln 5 and stays
    assert M.settle_time(t, decay, valid, 0.2)[0] == pytest.approx(np.log(5), abs=DT)
    bump = decay + 0.5 * ((T > 1.7) & (T < 1.8))[None]  # leaves the band again until 1.8 s
    assert M.settle_time(t, bump, valid, 0.2)[0] == pytest.approx(1.8, abs=DT)
    never = np.full_like(t, 0.3)
    assert np.isnan(M.settle_time(t, never, valid, 0.2)[0])
    # an episode that stopped early is judged on its valid steps: outside the band at its end
    short = valid.copy()
    short[0, 1000:] = False
    assert np.isnan(M.settle_time(t, decay, short, 0.2)[0])  # exp(−1) = 0.37 at its last step
    assert M.settle_time(t, decay, short, 0.4)[0] == pytest.approx(-np.log(0.4), abs=DT)


def test_l2_gain_energy_and_torque_of_known_signals():
    w = np.stack([np.sin(3 * T), np.cos(5 * T)], axis=-1)[None]
    x = 2.5 * w  # a static gain of 2.5
    valid = np.ones((1, len(T)), bool)
    assert M.l2_gain(x, w, valid, DT)[0] == pytest.approx(2.5, rel=1e-12)
    assert np.isnan(M.l2_gain(x, 0 * w, valid, DT)[0])  # no disturbance energy: no gain
    tau, qd = np.full((1, 1000, 2), [2.0, -1.0]), np.full((1, 1000, 2), [3.0, 3.0])
    ok = np.ones((1, 1000), bool)
    assert M.control_energy(tau, qd, ok, DT)[0] == pytest.approx(3.0)  # |2·3 − 1·3| over 1 s
    assert M.torque_rms(tau, np.array([True, False]), ok)[0] == pytest.approx(2.0)  # active joint only
    assert M.torque_rms(tau, np.array([True, True]), ok)[0] == pytest.approx(np.sqrt(2.5))


def test_aggregate_takes_worst_for_max_and_gain():
    per = {"rms_error_deg": np.array([1.0, 3.0]), "max_error_deg": np.array([2.0, 5.0]),
           "final_error_deg": np.array([0.5, 1.5]), "settle_time_s": np.array([2.0, np.nan]),
           "success": np.array([True, False]), "torque_rms": np.array([1.0, 1.0]),
           "control_energy": np.array([1.0, 3.0]), "l2_gain": np.array([0.5, 4.0])}
    a = aggregate(per)
    assert (a["rms_error_deg"], a["max_error_deg"], a["success_rate"], a["settle_time_s"], a["l2_gain"]) == (
        2.0, 5.0, 0.5, 2.0, 4.0)


def _paper_aaa(**kwargs):
    return make_envs("robustarms/UArmII-AAA-v0", 1, {"load": 0.0, "disturbance": "paper", **kwargs})


def test_hinf_l2_gain_on_nominal_aaa_and_its_certificate():
    envs = _paper_aaa()
    policy = HInfPolicy.from_env(envs[0])
    gain = episode_metrics(rollout(envs, policy, [0]))["l2_gain"][0]
    assert gain == pytest.approx(3.24, rel=0.02)  # measured 3.24 (x̃ in rad and rad/s, w in N·m)
    # (the certificate's weighted gain against the design's γ: test_hinf.py)


def test_worst_case_search_beats_the_paper_disturbance_improves_and_replays():
    envs = _paper_aaa()
    policy = HInfPolicy.from_env(envs[0])
    paper = episode_metrics(rollout(envs, policy, [0]))["l2_gain"][0]
    worst = worst_case_gain("robustarms/UArmII-AAA-v0", policy, population=4, iterations=3, seed=0)
    assert worst["gain"] >= paper  # measured 3.9 (24 episodes) against 3.2
    assert worst["history"][-1] > worst["history"][0]  # the search itself improved on its random first draws
    # replaying the returned disturbance reproduces the returned gain
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.envs.disturbances import PiecewiseConstant
    from robustarms.eval.metrics import disturbance_gain
    from robustarms.eval.rollout import rollout_batched

    venv = BatchedArmEnv("robustarms/UArmII-AAA-v0", 1)
    horizon = venv.task_spec.episode_steps * venv.task_spec.dt
    start = {"load": venv.task_spec.nominal_load}
    rec = rollout_batched(venv, policy, [0], {**start, "disturbance": [PiecewiseConstant(worst["values"], horizon)]})
    calm = rollout_batched(BatchedArmEnv("robustarms/UArmII-AAA-v0", 1), policy, [0], {**start, "disturbance": "none"})
    assert disturbance_gain(rec, calm)[0] == pytest.approx(worst["gain"], rel=1e-9)
    assert np.abs(worst["values"]).max() <= worst["amplitude"] == pytest.approx(0.1) and worst["episodes"] == 12


def test_metrics_of_a_rollout_match_the_episode_it_ran():
    env = gym.make("robustarms/UArmII-AAA-v0", load=0.0, disturbance="none")
    policy = HInfPolicy.from_env(env)
    m = episode_metrics(rollout([env], policy, [0]))
    assert m["success"][0] and m["final_error_deg"][0] < 0.01 and m["max_error_deg"][0] < 0.05
    assert 3.0 < m["settle_time_s"][0] < 4.0  # within 1° of 20° once the quintic is nearly there


def test_disturbance_gain_removes_the_undisturbed_tracking_error():
    n, steps = 2, len(T)
    w = np.stack([np.sin(3 * T), np.cos(5 * T)], axis=-1)[None]
    base = {"controlled": np.ones((1, steps, n), bool), "q_ref": np.zeros((1, steps, n)), "qd_ref": np.zeros((1, steps, n)),
            "valid": np.ones((1, steps), bool), "diverged": np.array([False]), "dt": DT}
    calm = {**base, "q": np.full((1, steps, n), 1.0), "qd": np.zeros((1, steps, n)), "disturbance": 0 * w}
    hit = {**base, "q": 1.0 + 1.5 * w, "qd": np.zeros((1, steps, n)), "disturbance": w}
    assert M.disturbance_gain(hit, calm)[0] == pytest.approx(1.5, rel=1e-12)
    assert M.l2_gain(M.tracking_state_error(hit), w, base["valid"], DT)[0] > 2.0  # the plain ratio counts the 1 rad too


def test_evaluate_is_deterministic_and_its_l2_gain_is_the_episodes_own_ratio():
    import json

    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval.evaluate import evaluate
    from robustarms.eval.rollout import rollout_batched

    env_id = "robustarms/UArmII-APA-v1"
    kw = dict(episodes=2, seed=4, worst_case=False, robustness=False, progress=False)
    a, b = evaluate(env_id, "hinf", **kw), evaluate(env_id, "hinf", **kw)
    same = lambda r: json.dumps({k: v for k, v in r.items() if k != "created_at"}, sort_keys=True, default=str)  # noqa: E731
    assert same(a) == same(b)  # NaN-aware: the skipped parts are NaN in both
    # l2_gain recomputed by hand: the nominal load, the same seeds' disturbances, minus the same episodes without w
    policy = HInfPolicy.from_env(gym.make(env_id))
    venv = BatchedArmEnv(env_id, 2)
    nominal = {"load": venv.task_spec.nominal_load}
    rec = rollout_batched(venv, policy, [4, 5], nominal)
    calm = rollout_batched(venv, policy, [4, 5], {**nominal, "disturbance": "none"})
    gains = []
    for i in range(2):
        v = rec["valid"][i] & calm["valid"][i]
        c, cc = rec["controlled"][i][v], calm["controlled"][i][v]
        x = np.concatenate([np.where(c, rec["q"][i][v] - rec["q_ref"][i][v], 0),
                            np.where(c, rec["qd"][i][v] - rec["qd_ref"][i][v], 0)], 1)
        x0 = np.concatenate([np.where(cc, calm["q"][i][v] - calm["q_ref"][i][v], 0),
                             np.where(cc, calm["qd"][i][v] - calm["qd_ref"][i][v], 0)], 1)
        gains.append(np.sqrt(np.sum((x - x0) ** 2) / np.sum(rec["disturbance"][i][v] ** 2)))
    assert a["l2_gain"] == pytest.approx(max(gains), rel=1e-9) and a["l2_gain"] > 0.1


def test_the_scara_l2_path_starts_on_its_targets_and_the_worst_case_is_at_least_the_nominal_gain(monkeypatch):
    """The SCARA's step reference starts away from the arm, so its L2 episodes start at rest on the
    targets (x̃(0) = 0) and hold them; l2_gain_worst is max(search, l2_gain), whichever is larger."""
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval import evaluate as ev
    from robustarms.eval.rollout import rollout_batched
    from robustarms.eval.worst_case import on_reference_start

    env_id, short = "robustarms/SCARA-v1", {"duration": 2.0}  # 200 control steps instead of 8000
    venv = BatchedArmEnv(env_id, 1, **short)
    start = on_reference_start(venv.task_spec)
    np.testing.assert_array_equal(start["q0"], venv.task_spec.final_targets)
    assert not np.allclose(venv.task_spec.q0, venv.task_spec.final_targets)  # the tracking episodes start elsewhere
    rec = rollout_batched(venv, HInfPolicy.from_env(gym.make(env_id, **short)), [0], {**start, "disturbance": "none"})
    np.testing.assert_allclose(rec["q_ref"][0], np.broadcast_to(venv.task_spec.final_targets, rec["q_ref"][0].shape))
    assert np.abs(rec["q"][0] - rec["q_ref"][0]).max() < 1e-9  # without w nothing moves it off the targets
    kw = dict(episodes=1, env_kwargs=short, robustness=False, population=2, iterations=1, progress=False)
    for found in (0.0, 99.0):
        monkeypatch.setattr(ev.WorstCaseSearch, "finish", lambda self, *a, g=found, **k: {"gain": g})
        row = ev.evaluate(env_id, "hinf", **kw)
        assert row["l2_gain_worst"] == max(found, row["l2_gain"]) and row["l2_gain"] > 0
