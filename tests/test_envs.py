"""Every registered environment through the same checks, plus brakes, energy, errors, rendering."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import robustarms.envs as E
from robustarms.envs.batched import BatchedArmEnv


def rollout(env, seed, steps, actions=None):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(123)
    for k in range(steps):
        a = rng.uniform(-1, 1, env.action_space.shape) if actions is None else actions[k]
        obs, r, term, trunc, info = env.step(a)
        out.append(np.concatenate([obs, [r], info["disturbance"]]))
        if term or trunc:
            break
    return np.array(out[1:])


def _only_the_unbounded_box_warning_is_allowed():
    """Every warning an env checker gives is an error, except the documented one: the observation
    Box is unbounded (±inf), as Gymnasium's MuJoCo environments' are."""
    warnings.simplefilter("error")
    warnings.filterwarnings("ignore", message=r".*Box observation space (minimum|maximum) value is -?infinity")


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id)
    with warnings.catch_warnings():
        _only_the_unbounded_box_warning_is_allowed()
        check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_sb3_check_env(env_id):
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        _only_the_unbounded_box_warning_is_allowed()
        sb3.check_env(gym.make(env_id).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_same_seed_is_bitwise_identical_and_other_seed_is_not(env_id):
    a = rollout(gym.make(env_id), seed=7, steps=150)
    b = rollout(gym.make(env_id), seed=7, steps=150)
    c = rollout(gym.make(env_id), seed=8, steps=150)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)  # the load and the random disturbance come from the seed


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_observation_layout_and_info(env_id):
    env = gym.make(env_id, disturbance="paper", load=0.3)
    obs, info = env.reset(seed=0)
    u = env.unwrapped
    parts = u.layout.split(obs)
    assert obs.shape == env.observation_space.shape == (7 * u.n + 2,)
    assert np.allclose(parts["q"], u.q0) and parts["phase"][0] == 0 and parts["progress"][0] == 0
    assert set(info) >= {"phase", "disturbance", "load", "tracking_error", "diverged"}
    a = np.linspace(0.9, -0.9, env.action_space.shape[0]).astype(np.float32)  # a push the reward sees
    for _ in range(20):
        obs, r, term, trunc, info = env.step(a)
    s, c = u.layout.split(obs), info["controlled"]
    e, ed = np.where(c, s["q"] - s["q_ref"], 0.0), np.where(c, s["qd"] - s["qd_ref"], 0.0)
    assert info["reward_tracking"] == pytest.approx(-10.0 * np.sum(e**2), rel=1e-12) and info["reward_tracking"] < -1e-8
    assert info["reward_velocity"] == pytest.approx(-0.1 * np.sum(ed**2), rel=1e-12) and info["reward_velocity"] < -1e-6
    assert info["reward_torque"] == pytest.approx(-0.01 * np.sum(a.astype(float) ** 2), rel=1e-12)
    assert info["reward_divergence"] == 0.0
    assert r == pytest.approx(info["reward_tracking"] + info["reward_velocity"] + info["reward_torque"], rel=1e-12)
    assert info["load"] == 0.3 and info["disturbance"].shape == (u.n,)
    assert env.spec.max_episode_steps is None  # no TimeLimit: the env truncates itself at the end of its plan


@pytest.mark.parametrize("weight, term", [("tracking_weight", "reward_tracking"), ("velocity_weight", "reward_velocity"),
                                          ("torque_weight", "reward_torque")])
def test_each_reward_weight_scales_its_own_term(weight, term):
    def terms(**kw):
        env = gym.make("robustarms/UArmII-AAA-v1", disturbance="none", load=0.0, **kw)
        env.reset(seed=0)
        for _ in range(20):
            info = env.step(np.array([0.9, 0.0, -0.9], np.float32))[4]
        return info

    base, scaled = terms(), terms(**{weight: 3.0 * {"tracking_weight": 10.0, "velocity_weight": 0.1,
                                                    "torque_weight": 0.01}[weight]})
    assert scaled[term] == pytest.approx(3.0 * base[term], rel=1e-12) and base[term] < 0
    for other in {"reward_tracking", "reward_velocity", "reward_torque"} - {term}:
        assert scaled[other] == base[other]


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_make_vec_returns_the_batched_env_which_steps_as_the_sync_vector_env(env_id):
    """The registered ``vector_entry_point``: ``gym.make_vec`` builds a BatchedArmEnv with the user's keywords
    only, and it steps as Gymnasium's SyncVectorEnv of single envs does (same seeds, same actions)."""
    kwargs = {"load": (0.1, 0.9)}
    batched = gym.make_vec(env_id, num_envs=3, **kwargs)
    sync = gym.make_vec(env_id, num_envs=3, vectorization_mode="sync", **kwargs)
    assert isinstance(batched, BatchedArmEnv) and batched.kwargs == kwargs and batched.spec.id == env_id
    assert isinstance(sync, gym.vector.SyncVectorEnv)
    batched.spec.to_json()  # a string entry point keeps the spec serialisable
    ob, _ = batched.reset(seed=11)
    os_, _ = sync.reset(seed=11)
    np.testing.assert_array_equal(ob, os_)
    actions = np.random.default_rng(0).uniform(-1, 1, (20, 3) + batched.single_action_space.shape)
    for a in actions * batched.single_action_space.high:
        ob, rb, *_ = batched.step(a)
        os_, rs, *_ = sync.step(a)
    np.testing.assert_allclose(ob, os_, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(rb, rs, rtol=1e-9, atol=1e-12)
    assert np.abs(ob - ob[:1]).max() > 0  # the instances differ (loads drawn per seed), so equal is not trivially so
    batched.close(), sync.close()


def test_the_vector_entry_names_only_registered_ids():
    from robustarms.envs import vector_entry
    with pytest.raises(AttributeError, match="not a registered robustarms id"):
        vector_entry.__getattr__("UArmII-XYZ-v1")


@pytest.mark.parametrize("env_id", E.ENV_IDS)
def test_make_vec(env_id):
    envs = gym.make_vec(env_id, num_envs=4, vectorization_mode="sync")
    obs, _ = envs.reset(seed=3)
    assert obs.shape == (4,) + envs.single_observation_space.shape
    obs, r, term, trunc, info = envs.step(np.zeros((4,) + envs.single_action_space.shape))
    assert np.all(np.isfinite(obs)) and r.shape == (4,)
    singles = [gym.make(env_id) for _ in range(4)]
    for i, s in enumerate(singles):
        s.reset(seed=3 + i)
    np.testing.assert_array_equal(info["load"], [s.unwrapped.load for s in singles])  # instance i is seed 3 + i
    assert len(set(np.round(info["load"], 12))) == 4
    envs.close()


def test_brake_engagement_conserves_the_free_joints_momentum():
    """The impulse q̇ ← q̇ − M⁻¹Sᵀλ stops the newly locked joints and leaves (M q̇) of every other joint
    unchanged: the brake absorbs only the momentum of the joints it locks."""
    env = gym.make("robustarms/UArmII-AAA-v1", disturbance="none", load=0.6).unwrapped
    env.reset(seed=0)
    ph = env.physics
    ph.data.qpos[:], ph.data.qvel[:] = [0.3, -0.8, 1.1], [1.5, -2.0, 3.0]
    ph.forward()
    before = ph.mass_matrix() @ ph.qd
    ph.set_brakes(np.array([False, True, False]))
    after = ph.mass_matrix() @ ph.qd
    assert ph.qd[1] == 0.0 and abs(ph.qd[0] - 1.5) > 0.05  # the free joints' velocities did change
    np.testing.assert_allclose(after[[0, 2]], before[[0, 2]], rtol=1e-12, atol=1e-12)


def test_pickle_round_trips_non_default_kwargs():
    env = gym.make("robustarms/UArmII-APA-v0", plan="redundant", load=(0.2, 0.4), disturbance="paper",
                   mass_scale=[1.1, 0.9, 1.0], plane="vertical", torque_limits=[3.0, 2.0, 1.0])
    clone = pickle.loads(pickle.dumps(env.unwrapped))
    for k in ("plan", "load", "disturbance", "mass_scale", "plane", "torque_limits", "config"):
        assert clone._ezpickle_kwargs[k] == env.unwrapped._ezpickle_kwargs[k]
    assert clone.plan == env.unwrapped.plan and clone.load_range == (0.2, 0.4)
    assert clone.plant_params.gravity == 9.81
    np.testing.assert_array_equal(rollout(clone, 1, 50), rollout(env.unwrapped, 1, 50))


def test_paper_disturbance_is_applied_and_reported():
    env = gym.make("robustarms/UArmII-AAA-v0", disturbance="paper", load=0.0)
    env.reset(seed=0)
    ws = []
    for _ in range(200):
        *_, info = env.step(np.zeros(3))
        ws.append(info["disturbance"])
    ws = np.array(ws)
    t = np.arange(200) * 0.005  # the torque held during step k is w(t_k)
    s = t - 0.3
    w1 = np.where(s >= 0, -0.5 * np.exp(-4 * s) * np.sin(4 * np.pi * s), 0.0)
    w3 = np.where(s >= 0, 0.5 * np.exp(-6 * s) * np.sin(4 * np.pi * s), 0.0)
    np.testing.assert_allclose(ws, np.column_stack([w1, np.zeros(200), w3]), atol=1e-15)
    assert np.array_equal(env.unwrapped.data.qfrc_applied, ws[-1])


def test_random_disturbance_bounded_seeded_and_rich():
    env = gym.make("robustarms/UArmII-AAA-v0", disturbance="random", disturbance_amplitude=0.2)
    env.reset(seed=5)
    d = env.unwrapped.disturbance
    t = np.linspace(0, env.unwrapped.duration, 4001)
    w = d(t)
    assert w.shape == (4001, 3) and np.max(np.abs(w)) <= 0.2 + 1e-12
    assert np.all(np.std(w, axis=0) > 1e-3)  # not a constant on any joint
    env.reset(seed=5)
    assert np.array_equal(d(t), w)
    env.reset(seed=6)
    assert not np.array_equal(d(t), w)


def test_callable_disturbance():
    env = gym.make("robustarms/SCARA-v0", disturbance=lambda t: np.array([0.001, -0.002]))
    env.reset(seed=0)
    *_, info = env.step(np.zeros(2))
    assert np.array_equal(info["disturbance"], [0.001, -0.002])


def test_kinetic_energy_never_increases_without_input():
    for env_id, q0 in (("robustarms/UArmII-AAA-v0", [0.3, -1.0, 2.0]), ("robustarms/SCARA-v0", [0.5, 1.5])):
        env = gym.make(env_id, disturbance="none", load=0.7, q0=q0).unwrapped
        env.reset(seed=0)
        env.data.qvel[:] = np.linspace(3.0, -4.0, env.n)
        ke = []
        for _ in range(400):
            env.step(np.zeros(env.action_space.shape))
            env.physics.forward()
            ke.append(env.physics.kinetic_energy())
        assert np.all(np.diff(ke) <= 1e-12 * ke[0]), env_id
        assert ke[-1] < ke[0]


def test_kinetic_energy_is_conserved_without_friction():
    env = gym.make("robustarms/UArmII-AAA-v0", disturbance="none", friction_scale=0.0, load=0.5).unwrapped
    env.reset(seed=0)
    env.data.qvel[:] = [2.0, -3.0, 4.0]
    env.physics.forward()
    ke0 = env.physics.kinetic_energy()
    for _ in range(400):
        env.step(np.zeros(3))
    env.physics.forward()
    assert env.physics.kinetic_energy() == pytest.approx(ke0, rel=1e-6)


@pytest.mark.parametrize("env_id", ["robustarms/UArmII-APA-v0", "robustarms/UArmII-APA-v1"])  # 1 ms and 5 ms steps
def test_brakes_hold_while_other_joints_move_at_full_torque(env_id):
    # APA phase 1 (index 1) locks joint 1; drive joints 0 and 2 at full torque with opposite signs.
    env = gym.make(env_id, disturbance="none", load=1.0,
                   plan=[{"controlled": (1, 2), "duration": 0.1}, {"controlled": (0, 2), "duration": 3.0, "locked": (1,)}])
    env.reset(seed=0)
    held, worst = None, 0.0
    for k in range(600):
        a = np.array([1.0, -1.0]) if k % 200 < 100 else np.array([-1.0, 1.0])
        obs, r, term, trunc, info = env.step(a)
        if info["locked"][1]:
            held = env.unwrapped.physics.q[1] if held is None else held
            worst = max(worst, abs(env.unwrapped.physics.q[1] - held))
        assert not term
    assert held is not None and np.max(np.abs(env.unwrapped.physics.qd[[0, 2]])) > 1.0  # the others moved
    assert worst < 1e-5


def test_unlocked_brake_releases():
    env = gym.make("robustarms/UArmII-PAP-v0", disturbance="none").unwrapped
    env.reset(seed=0)
    assert list(env.physics.locked) == [True, False, False]
    while env.phase < 2:
        env.step(np.zeros(1))
    assert list(env.physics.locked) == [False, False, True]


def test_quintic_reference_reaches_target_and_phases_advance():
    env = gym.make("robustarms/UArmII-APA-v0", disturbance="none").unwrapped
    obs, _ = env.reset(seed=0)
    phases, refs = [], []
    for _ in range(env.episode_steps):
        obs, *_ = env.step(np.zeros(2))
        s = env.layout.split(obs)
        phases.append(int(s["phase"][0]))
        refs.append(s["q_ref"].copy())
    assert phases[0] == 0 and phases[-1] == 1 and phases.index(1) == 199  # at t = 1 s, the 200th step
    assert refs[199][1] == pytest.approx(np.deg2rad(20.0), abs=1e-12)  # the locked joint holds its target
    assert abs(refs[198][1] - np.deg2rad(20.0)) < 1e-6  # the quintic arrives at rest
    np.testing.assert_allclose(refs[-1][[0, 2]], np.deg2rad(20.0), atol=1e-12)


def test_scara_mass_matrix_is_the_papers_in_si():
    env = gym.make("robustarms/SCARA-v0").unwrapped
    for eps in (0.0, 0.5, 1.0):
        env.reset(seed=0, options={"load": eps})
        for q2 in (-1.0, 0.3, 2.0):
            env.data.qpos[:] = [0.4, q2]
            env.physics.forward()
            c = np.cos(q2)
            m11 = 846 + 60 * eps**2 + 1000 * eps + 172 * c + 960 * eps * c
            # The paper's M12 omits the load's cross term m_L·l1·l2·cos q2 = 480ε cos q2, which its own
            # N(q, q̇) (86 + 480ε) and the kinetic energy of a tip mass require: a misprint we add back.
            m12 = 51 + 60 * eps**2 + 360 * eps + 86 * c + 480 * eps * c
            m22 = 51 + 60 * eps**2 + 360 * eps
            paper = np.array([[m11, m12], [m12, m22]]) * E.params.OZ_IN2
            # the paper rounds its coefficients to whole oz·in² (e.g. 2·m2·l1·r2 = 171.6 → 172)
            np.testing.assert_allclose(env.physics.mass_matrix(), paper, rtol=0, atol=1.0 * E.params.OZ_IN2)
            # and the unrounded Section V formula, in oz and inch, holds to round-off
            m1, m2, J1, J2, r1, r2, l1, l2 = 13.86, 3.33, 62.39, 16.70, 6.12, 3.22, 8.0, 6.0
            mL, JL = 10 * eps, 60 * eps**2
            e11 = J1 + m1 * r1**2 + J2 + m2 * (l1**2 + r2**2 + 2 * l1 * r2 * c) + JL + mL * (l1**2 + l2**2 + 2 * l1 * l2 * c)
            e12 = J2 + m2 * (r2**2 + l1 * r2 * c) + JL + mL * (l2**2 + l1 * l2 * c)
            e22 = J2 + m2 * r2**2 + JL + mL * l2**2
            exact = np.array([[e11, e12], [e12, e22]]) * E.params.OZ_IN2
            np.testing.assert_allclose(env.physics.mass_matrix(), exact, rtol=1e-12)


def test_assets_hold_the_nominal_parameters():
    import mujoco

    for robot in (E.UARM2, E.SCARA):
        m = mujoco.MjModel.from_xml_path(str(E.physics.ASSETS / robot.asset))
        links = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"link{i + 1}") for i in range(robot.params.n)]
        p = robot.params
        np.testing.assert_allclose(m.body_mass[links], p.masses, rtol=1e-5)
        np.testing.assert_allclose(m.body_inertia[links, 2], p.inertias, rtol=1e-5)
        np.testing.assert_allclose(m.body_ipos[links, 0], p.coms, rtol=1e-5)
        np.testing.assert_allclose(m.dof_damping, p.friction, rtol=1e-4)
        np.testing.assert_allclose(m.actuator_ctrlrange[:, 1], robot.torque_limits)


def test_divergence_ends_episode_without_raising():
    env = gym.make("robustarms/SCARA-v0", disturbance="none", max_speed=2.0)
    env.reset(seed=0)
    for _ in range(2000):
        obs, r, term, trunc, info = env.step(np.ones(2))
        if term:
            break
    assert term and info["diverged"] and np.all(np.isfinite(obs)) and info["reward_divergence"] == -100.0


def test_rgb_array_frame():
    env = gym.make("robustarms/UArmII-APA-v0", render_mode="rgb_array", width=160, height=120,
                   q0=[0.5, 0.8, -0.6])
    env.reset(seed=0)
    frame = env.render()  # needs offscreen OpenGL: MUJOCO_GL=egl (set in conftest.py) and Mesa's EGL
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 5.0 and len(np.unique(frame.reshape(-1, 3), axis=0)) > 20
    env.close()


@pytest.mark.parametrize("env_id", ["robustarms/UArmII-PAP-v1", "robustarms/SCARA-v1"])
def test_a_deep_copy_mid_episode_continues_exactly_as_the_original(env_id):
    """Simulation state, phase, step count, disturbance and random generator are copied: the copy and
    the original give bitwise the same steps, and the same next episode (from their generators)."""
    import copy

    env = gym.make(env_id)
    env.reset(seed=3)
    n = env.action_space.shape
    for _ in range(120):  # into PAP's second phase
        env.step(np.full(n, 0.2))
    twin = copy.deepcopy(env)
    assert twin.unwrapped.physics.data is not env.unwrapped.physics.data
    for k in range(200):
        a = np.full(n, 0.1 * np.sin(k))
        s, t = env.step(a), twin.step(a)
        np.testing.assert_array_equal(s[0], t[0])
        assert s[1] == t[1] and s[4]["phase"] == t[4]["phase"]
    np.testing.assert_array_equal(env.reset()[0], twin.reset()[0])
    assert env.unwrapped.load == twin.unwrapped.load
