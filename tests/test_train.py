"""Training: hyperparameter lookup, smoke runs of every algorithm and the residual, resume, shipped agents."""

import copy
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import robustarms.envs as E

pytest.importorskip("stable_baselines3")

from robustarms.eval import load_policy  # noqa: E402
from robustarms.eval.load_policy import shipped_agents  # noqa: E402
from robustarms.seeds import VALIDATION  # noqa: E402
from robustarms.train.train import load_hyperparams, train  # noqa: E402

AAA = "robustarms/UArmII-AAA-v0"
SCARA = "robustarms/SCARA-v1"


def test_hyperparameter_lookup_rules(tmp_path):
    hp = load_hyperparams("sac", "robustarms/SCARA-v0")
    assert hp["gamma"] == 0.995 and hp["batch_size"] == 256  # the env's entry over default
    assert load_hyperparams("sac", AAA)["gamma"] == 0.99  # no entry: default
    f = tmp_path / "x.yml"
    f.write_text("robustarms/SCARA-v0: {gamma: 0.9}\n")
    with pytest.raises(ValueError, match="no entry for 'robustarms/UArmII-AAA-v0' and no 'default' entry"):
        load_hyperparams("sac", AAA, f)
    with pytest.raises(ValueError, match="unknown algorithm 'dqn'; valid: ppo, sac, td3"):
        load_hyperparams("dqn", AAA)
    with pytest.raises(ValueError, match="unknown environment .robustarms/Nope-v0.; valid: robustarms/UArmII-AAA-v1"):
        train("sac", "robustarms/Nope-v0", timesteps=10, out=str(tmp_path), progress=False)
    with pytest.raises(ValueError, match=r"--residual must name a registered policy "
                                         r"\(hinf, lin-brandt, pd, pid, hinf-i, adaptive\), found .sac."):
        train("sac", AAA, timesteps=10, residual="sac", out=str(tmp_path), progress=False)


@pytest.mark.parametrize("algo, residual", [("ppo", None), ("sac", None), ("td3", None), ("sac", "hinf")])
def test_smoke_training_writes_a_loadable_run(tmp_path, algo, residual):
    hp = tmp_path / "hp.yml"
    start = "n_steps: 64" if algo == "ppo" else "learning_starts: 50"  # PPO collects rollouts; the others warm up
    norm = ", normalize_reward: true" if residual else ""  # VecNormalize on rewards, statistics saved
    hp.write_text(f"default: {{policy: MlpPolicy, {start}, batch_size: 32{norm}, policy_kwargs: {{net_arch: [16]}}}}\n")
    run = train(algo, AAA, timesteps=256, seed=1, residual=residual, out=str(tmp_path), checkpoint_freq=128,
                hyperparams=str(hp), progress=False)
    for name in ("model.zip", "config.yml", "command.txt", "train.json"):
        assert (run / name).exists(), name
    assert (run / "tb").is_dir() and list((run / "checkpoints").glob("model_*_steps.zip"))
    assert json.loads((run / "train.json").read_text())["steps"] >= 256
    assert (run / "vecnormalize.pkl").exists() == bool(residual)
    policy = load_policy(str(run / "model.zip"), gym.make(AAA))
    assert policy.kind == ("residual" if residual else "rl")
    # the loaded policy is the saved network composed as trained: clip(base + scale · learned)
    import stable_baselines3 as sb3

    from robustarms.baselines import make_policy, sb3_predict

    env = gym.make(AAA)
    obs = np.stack([env.reset(seed=s)[0] for s in range(3)])
    model = getattr(sb3, algo.upper()).load(run / "model.zip", device="cpu")
    learned, _ = sb3_predict.predict(model, obs, True)  # SB3's own to float32's rounding (test_agent_inputs)
    scale = json.loads((run / "residual.json").read_text())["scale"] if (run / "residual.json").exists() else 1.0
    base = make_policy(residual, env).predict(obs)[0] if residual else 0.0
    np.testing.assert_array_equal(policy.predict(obs)[0],
                                  np.clip(base + scale * np.asarray(learned, float), -1, 1).astype(np.float32))


def test_action_and_residual_scales_from_the_hyperparameters_bound_the_learned_action(tmp_path):
    import yaml

    from robustarms.baselines import make_policy

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, action_scale: 0.05, "
                  "residual_scale: 0.01, env_kwargs: {tracking_weight: 50.0}, policy_kwargs: {net_arch: [16]}}\n")
    env = gym.make(AAA)
    obs = np.stack([env.reset(seed=s)[0] for s in range(4)])
    obs[:, env.unwrapped.obs_slices["q"]] += 0.5  # far from the reference: H∞ pushes, the agent could too
    plain = train("sac", AAA, timesteps=120, seed=0, out=str(tmp_path), hyperparams=str(hp), progress=False)
    config = yaml.safe_load((plain / "config.yml").read_text())
    assert config["scale"] == 0.05 and config["env_kwargs"] == {"tracking_weight": 50.0}
    a, _ = load_policy(str(plain / "model.zip"), env).predict(obs)
    assert np.all(np.abs(a) <= 0.05 + 1e-7) and np.any(np.abs(a) > 1e-4)
    assert load_policy(str(plain / "model.zip"), env).kind == "rl"
    res = train("sac", AAA, timesteps=120, seed=0, residual="hinf", out=str(tmp_path), hyperparams=str(hp),
                progress=False)
    base, _ = make_policy("hinf", env).predict(obs)
    a, _ = load_policy(str(res / "model.zip"), env).predict(obs)
    inside = np.abs(base) < 0.99  # where H∞ is not at its limit, the residual is what moves a
    assert np.all(np.abs(a - base)[inside] <= 0.01 + 1e-6)


def test_an_off_policy_run_resumed_without_its_replay_buffer_refills_it_before_updating(tmp_path):
    """A finished model.zip alone (as the shipped folders keep): learning_starts transitions are collected
    before the first gradient step, as in a new run, instead of updating from a near-empty buffer."""
    import shutil

    import stable_baselines3 as sb3

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, policy_kwargs: {net_arch: [8]}}\n")
    kw = dict(seed=0, out=str(tmp_path), hyperparams=str(hp), progress=False, eval_freq=0, eval_episodes=1)
    run = train("sac", AAA, timesteps=100, **kw)
    shutil.rmtree(run / "checkpoints", ignore_errors=True)
    updates = sb3.SAC.load(run / "model.zip")._n_updates
    with pytest.warns(UserWarning, match="no replay buffer beside .*collecting 50 transitions before the first update"):
        train("sac", AAA, timesteps=170, resume=True, **kw)
    resumed = sb3.SAC.load(run / "model.zip")
    assert resumed.num_timesteps == 170 and resumed._n_updates - updates == 20  # steps 151–170 only, one each


def test_torch_threads_are_set_for_the_run_and_recorded_in_train_json_not_in_config(tmp_path):
    """--torch-threads is where a run computes, not what it learns: train.json records it, config.yml does not
    (so a resume at another count is not a changed recipe); a count below 1 is refused before any folder is made."""
    import torch

    before = torch.get_num_threads()
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, policy_kwargs: {net_arch: [8]}}\n")
    kw = dict(seed=0, out=str(tmp_path / "runs"), hyperparams=str(hp), progress=False, eval_freq=0, checkpoint_freq=100)
    try:
        with pytest.raises(ValueError, match="torch_threads must be an integer >= 1, found 0"):
            train("sac", AAA, timesteps=100, torch_threads=0, **kw)
        assert not (tmp_path / "runs").exists()
        run = train("sac", AAA, timesteps=100, torch_threads=2, **kw)
        assert torch.get_num_threads() == 2
        assert json.loads((run / "train.json").read_text())["torch_threads"] == 2
        assert "thread" not in (run / "config.yml").read_text()
        run = train("sac", AAA, timesteps=150, resume=True, torch_threads=1, **kw)   # no --override needed
        assert json.loads((run / "train.json").read_text())["torch_threads"] == 1 and torch.get_num_threads() == 1
    finally:
        torch.set_num_threads(before)


def test_an_off_policy_resume_takes_the_checkpoint_with_its_replay_buffer_over_a_newer_model_without(tmp_path):
    """A run stopped by a signal (or extended past its end) has a model.zip newer than its last checkpoint and no
    buffer beside it; resuming there would start the buffer over. The checkpoint with its buffer is taken."""
    import warnings

    from robustarms.train.train import _resume_point

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, policy_kwargs: {net_arch: [8]}}\n")
    kw = dict(seed=0, out=str(tmp_path), checkpoint_freq=100, hyperparams=str(hp), progress=False, eval_freq=0)
    run = train("sac", AAA, timesteps=250, **kw)   # checkpoints at 100 and 200 (the newest keeps its buffer), model at 250
    assert (run / "checkpoints" / "model_replay_buffer_200_steps.pkl").exists()
    assert _resume_point(run)[:2] == (200, run / "checkpoints" / "model_200_steps.zip")
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*no replay buffer beside")   # no refill from scratch
        run = train("sac", AAA, timesteps=300, resume=True, **kw)
    assert json.loads((run / "train.json").read_text())["resumed_from"] == 200
    ppo = train("ppo", AAA, timesteps=96, **{**kw, "hyperparams": None, "checkpoint_freq": 64})  # no buffer: the newest
    assert _resume_point(ppo)[0] == json.loads((ppo / "train.json").read_text())["steps"]


def test_resume_continues_the_step_count_and_refuses_what_it_cannot_resume(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, policy_kwargs: {net_arch: [16]}}\n")
    kw = dict(seed=0, out=str(tmp_path), checkpoint_freq=100, hyperparams=str(hp), progress=False)
    with pytest.raises(ValueError, match="--resume: no checkpoint"):
        train("sac", AAA, timesteps=200, resume=True, **kw)
    run = train("sac", AAA, timesteps=200, **kw)
    # the record is the plan: SB3 writes use_sde into the policy_kwargs it is given, which must not reach it
    from robustarms.train.sweep import _differences
    from robustarms.train.train import plan

    stored = yaml.safe_load((run / "config.yml").read_text())
    assert _differences(stored, plan("sac", AAA, 200, hyperparams=str(hp)).to_dict()) == []
    with pytest.raises(ValueError, match="already holds a trained model"):
        train("sac", AAA, timesteps=200, **kw)
    run = train("sac", AAA, timesteps=400, resume=True, **kw)
    info = json.loads((run / "train.json").read_text())
    assert info["resumed_from"] == 200 and info["steps"] == 400
    (run / "checkpoints" / "model_400_steps.zip").write_bytes(b"garbage")  # a checkpoint cut short: passed over
    with pytest.warns(UserWarning, match=r"model_400_steps.zip is unreadable"):
        run = train("sac", AAA, timesteps=600, resume=True, **kw)
    assert json.loads((run / "train.json").read_text())["resumed_from"] == 400  # from the finished model.zip
    for p in [run / "model.zip", *(run / "checkpoints").glob("model_*_steps.zip")]:
        p.write_bytes(b"garbage")
    with pytest.raises(ValueError, match="corrupted or unreadable"):
        train("sac", AAA, timesteps=800, resume=True, **kw)


# Each shipped agent's tracking episode with seed 0 (rms, final error in degrees; the SCARA's on a 10 s
# episode instead of 80 s: the same check in an eighth of the time), pinned when measured: a loading,
# input or composition change that alters an agent shows here. A newly shipped agent needs its line.
# The agents act in float64 (sb3_predict.deterministic_action_float64), so the pins hold on any CPU: in
# float32, five of them (APA/AAP/APP ppo, AAP/APP sac) came out differently on an AVX2 EPYC than where pinned.
SCARA_SHORT = {"duration": 10.0}
SHIPPED_SEED0 = {
    ("UArmII-AAA-v1", "ppo"): (0.339422, 0.397883), ("UArmII-AAA-v1", "residual-ppo"): (0.0593820, 0.0884585),
    ("UArmII-AAA-v1", "robust-residual-ppo"): (0.728805, 1.66983), ("UArmII-APA-v1", "ppo"): (0.129035, 0.0867883),
    ("UArmII-APA-v1", "residual-ppo"): (0.0407048, 0.0530009), ("UArmII-APA-v1", "robust-residual-ppo"): (0.415992, 0.575484),
    ("UArmII-PAP-v1", "ppo"): (1.19164, 5.58399), ("UArmII-PAP-v1", "residual-ppo"): (0.140732, 0.141504),
    ("UArmII-PAP-v1", "robust-residual-ppo"): (0.479739, 1.26288), ("SCARA-v1", "ppo"): (15.3033, 0.512489),
    ("SCARA-v1", "residual-ppo"): (8.49183, 0.642254), ("SCARA-v1", "robust-residual-ppo"): (8.48817, 0.00684588),
    ("UArmII-AAP-v1", "residual-ppo"): (0.126676, 0.0960807), ("UArmII-PAA-v1", "residual-ppo"): (0.0643786, 0.0748503),
    ("UArmII-APP-v1", "residual-ppo"): (0.543024, 0.405941), ("UArmII-PPA-v1", "residual-ppo"): (0.628694, 0.490519),
    ("UArmII-AAA-v1", "sac"): (1.09502, 0.737137), ("UArmII-AAP-v1", "ppo"): (0.385695, 0.108401),
    ("UArmII-AAP-v1", "sac"): (0.133859, 0.121883),
    ("UArmII-PAA-v1", "ppo"): (0.379122, 1.6008), ("UArmII-APP-v1", "ppo"): (0.222077, 0.377114),
    ("UArmII-PPA-v1", "ppo"): (0.135812, 0.0972027), ("UArmII-APA-v1", "sac"): (0.196431, 0.220898),
    ("UArmII-PAP-v1", "sac"): (0.523629, 0.234558),
    ("UArmII-PPA-v1", "sac"): (0.462355, 0.794813),
    ("UArmII-PAA-v1", "sac"): (0.293702, 0.545075),
    ("UArmII-APP-v1", "sac"): (0.070444, 0.0356737),
    ("SCARA-v1", "sac"): (15.3276, 1.11377),
}


def test_every_shipped_agent_has_pinned_numbers_and_every_pin_a_shipped_agent():
    shipped = {(e.split("/")[1], name) for e in E.ALL_IDS for name in shipped_agents(e)}
    assert shipped == set(SHIPPED_SEED0)
    assert not any(e in E.V0_IDS for e, _ in shipped)  # the v0 agents are retired (README, Training)


def test_every_shipped_agent_folder_holds_its_run_record_and_learning_curve():
    from robustarms.eval.load_policy import models_folder

    for env_id in E.ALL_IDS:
        for name in shipped_agents(env_id):
            folder = Path(models_folder()) / env_id.split("/")[1] / name
            assert (folder / "learning_curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", folder
            curve = (folder / "learning_curve.csv").read_text().splitlines()
            assert len(curve) >= 3, folder  # a header and at least two evaluations
            for record in ("command.txt", "config.yml", "train.json"):
                assert (folder / record).is_file(), (folder, record)


def test_every_shipped_agent_s_configuration_is_what_the_package_hyperparameter_files_plan():
    """``robustarms train`` with the shipped files retrains each agent as it was configured (the residual
    runs were given their --timesteps; their entries keep the networks they were trained with). A run
    stopped short of its plan is what the package plans when its budget is now where the run stopped and no
    schedule reads the total (APP sac: stopped at 1.1M of 1.5M, the recipe's budget since 2026-12-21)."""
    import json

    import yaml

    from robustarms.eval.load_policy import models_folder
    from robustarms.train.sweep import _differences
    from robustarms.train.train import SCHEDULED, plan

    for env_id in E.ALL_IDS:
        for name in shipped_agents(env_id):
            folder = Path(models_folder()) / env_id.split("/")[1] / name
            c = yaml.safe_load((folder / "config.yml").read_text())
            planned = plan(c["algo"], env_id, timesteps=c["timesteps"] if c["residual"] else None, seed=c["seed"],
                           residual=c["residual"], robust=c["robust"] is not None)
            differ = _differences(c, planned.to_dict())
            steps = json.loads((folder / "train.json").read_text())["steps"]
            if differ == ["timesteps"] and steps == planned.timesteps < c["timesteps"]:
                assert not any(isinstance(c["hyperparameters"].get(k), str) for k in SCHEDULED), (env_id, name)
                differ = []
            assert differ == [], (env_id, name)


@pytest.mark.parametrize("env_id", [e for e in E.ALL_IDS if shipped_agents(e)])
def test_shipped_agents_reproduce_their_pinned_numbers(env_id):
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval.metrics import episode_metrics
    from robustarms.eval.rollout import rollout_batched

    kw = SCARA_SHORT if "SCARA" in env_id else {}
    for name in shipped_agents(env_id):
        policy = load_policy(name, gym.make(env_id, **kw))
        assert policy.kind == ("robust" if name.startswith("robust-") else "residual" if "residual" in name else "rl")
        assert policy.name == name
        m = episode_metrics(rollout_batched(BatchedArmEnv(env_id, 1, **kw), policy, [0]))
        rms, final = SHIPPED_SEED0[(env_id.split("/")[1], name)]
        got = (float(m["rms_error_deg"][0]), float(m["final_error_deg"][0]))
        assert got == (pytest.approx(rms, rel=1e-5), pytest.approx(final, rel=1e-5)), name



# ids whose ppo.yml entry widens the plain action range past the default 0.1, so that the agent can apply
# the torque the analytic laws move the passive joints with (at 0.1 every plain agent sat on its bound)
WIDENED = [("ppo", f"robustarms/UArmII-{c}-v1") for c in ("AAP", "PAA", "APA", "APP", "PAP", "PPA")] + [
    ("sac", f"robustarms/UArmII-{c}-v1") for c in ("AAP", "PAA", "APA", "APP", "PAP", "PPA")]


@pytest.mark.parametrize("algo, env_id", WIDENED)
def test_a_widened_plain_action_range_covers_the_torque_pd_needs_at_nominal_conditions(algo, env_id):
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval.rollout import rollout_batched
    from robustarms.train.train import plan

    scale = plan(algo, env_id).scale
    kw = {"load": 0.0, "disturbance": "none"}
    env = gym.make(env_id, **kw)
    r = rollout_batched(BatchedArmEnv(env_id, 1, **kw), load_policy("pd", env), [0])
    need = np.abs(r["torque"][0]).max(axis=0) / env.unwrapped.torque_limits
    assert 0.1 < need.max() <= scale, (env_id, need.round(3), scale)  # 0.1 would clip PD; the range does not


def _tiny_sweep(tmp_path, backend):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 50, batch_size: 32, policy_kwargs: {net_arch: [16]}}\n")
    out = tmp_path / backend
    spec = tmp_path / f"{backend}.yml"
    spec.write_text(f"algos: [sac]\nenvs: [{AAA}]\nseeds: [0, 1]\ntimesteps: 150\nhyperparams: {hp}\nout: {out}\n"
                    f"eval: {{episodes: 1, worst_case: false, robustness: false}}\n")
    from robustarms.eval import results as lb
    from robustarms.train.sweep import sweep

    sweep(str(spec), backend, workers=2, progress=False)
    return {(r["env_id"], r["policy"]): r for r in lb.read(str(out / "leaderboard.csv"))}


def test_tiny_sweep_agrees_on_both_backends(tmp_path):
    pytest.importorskip("ray")
    local, remote = _tiny_sweep(tmp_path, "local"), _tiny_sweep(tmp_path, "ray")  # local: a pool of 2
    assert set(local) == set(remote) == {(AAA, "sac-seed0"), (AAA, "sac-seed1")}
    for key in local:  # same seeds, one torch thread per job: the same agents, the same metrics
        for m in ("rms_error_deg", "final_error_deg", "torque_rms"):
            assert float(local[key][m]) == pytest.approx(float(remote[key][m]), rel=1e-9), (key, m)
    assert local[(AAA, "sac-seed0")]["rms_error_deg"] != local[(AAA, "sac-seed1")]["rms_error_deg"]


BAD_SWEEPS = [
    ("algos: [dqn]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\n", "unknown algorithm 'dqn'"),
    ("algos: [sac]\nenvs: [robustarms/Nope-v0]\nseeds: [0]\n", "unknown environment 'robustarms/Nope-v0'; valid"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\nextra: 1\n", r"unknown keys \['extra'\]"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: []\n", "'seeds' must be a non-empty list, found \\[\\]"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [abc]\n", "seeds must be integers >= 0, found 'abc'"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [-1]\n", "seeds must be integers >= 0, found -1"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\ntimesteps: 0\n", "timesteps must be integers >= 1, found 0"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\ntimesteps: lots\n", "timesteps must be integers >= 1"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\nresidual: sac\n", "residual must be null or one of hinf"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\neval: {episode: 3}\n", "unknown eval key 'episode'; valid"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\neval: {episodes: x}\n",
     "eval episodes must be integers >= 1, found 'x'"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\neval: {robustness: 1}\n", "eval robustness must be a bool"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\neval: [1]\n", "'eval' must be a mapping"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\nrefresh: yes please\n", "refresh must be true or false"),
    ("algos: [sac]\nenvs: [robustarms/SCARA-v0]\nseeds: [0]\nout: 3\n", "out must be a path, found 3"),
    ("algos: [sac\nenvs: [x]\n", "is not valid YAML"),
    ("- a\n- b\n", "a sweep file is a mapping"),
]


@pytest.mark.parametrize("text, message", BAD_SWEEPS)
def test_bad_sweep_files(tmp_path, text, message):
    from robustarms.train.sweep import load_sweep

    f = tmp_path / "s.yml"
    f.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_sweep(str(f))


def test_a_missing_sweep_file_and_bad_hyperparameters_are_refused_before_any_run_folder(tmp_path):
    from robustarms.train.sweep import load_sweep, sweep

    with pytest.raises(ValueError, match="sweep file '.*nope.yml' does not exist"):
        load_sweep(str(tmp_path / "nope.yml"))
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_rate: fast}\n")
    spec = tmp_path / "s.yml"
    spec.write_text(f"algos: [ppo]\nenvs: [{AAA}]\nseeds: [0]\ntimesteps: 64\nhyperparams: {hp}\nout: {tmp_path / 'out'}\n")
    with pytest.raises(ValueError, match="ppo cannot be built|learning_rate"):
        sweep(str(spec), progress=False)
    assert not (tmp_path / "out" / "ppo").exists()


def test_the_example_sweep_file_is_valid():
    from pathlib import Path

    from robustarms.train.sweep import jobs, load_sweep

    spec = load_sweep(str(Path(__file__).parents[1] / "examples" / "sweep.yml"))
    assert len(jobs(spec)) == len(spec["algos"]) * len(spec["envs"]) * len(spec["seeds"]) == 4


def test_a_local_sweep_reuses_same_configuration_runs_and_refuses_changed_ones(tmp_path):
    """The local backend alone (no ray): a second run reuses both runs and gives identical rows; a
    changed budget is refused (naming the key) unless refresh, which retrains."""
    from robustarms.train.sweep import sweep

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 32, batch_size: 32, n_epochs: 1, policy_kwargs: {net_arch: [8]}}\n")
    spec = tmp_path / "s.yml"
    body = f"algos: [ppo]\nenvs: [{AAA}]\nseeds: [0, 1]\nhyperparams: {hp}\nout: {tmp_path / 'out'}\n" \
           f"eval: {{episodes: 1, worst_case: false, robustness: false}}\n"
    spec.write_text(body + "timesteps: 64\n")
    first = sweep(str(spec), "local", workers=1, progress=False)  # the pool path: test_tiny_sweep_agrees_on_both_backends
    again = sweep(str(spec), "local", workers=1, progress=False)  # in this process: reuse needs no pool
    assert [r["reused"] for r in first] == [False, False] and [r["reused"] for r in again] == [True, True]
    for a, b in zip(sorted(first, key=lambda r: r["policy"]), sorted(again, key=lambda r: r["policy"]), strict=True):
        for m in ("rms_error_deg", "final_error_deg", "l2_gain"):
            assert a[m] == b[m], m
    assert first[0]["rms_error_deg"] != first[1]["rms_error_deg"]  # two seeds, two agents
    spec.write_text(body + "timesteps: 96\n")
    with pytest.raises(ValueError, match=r"trained with another configuration: .*UArmII-AAA-v0_0 \(timesteps\)"):
        sweep(str(spec), "local", workers=1, progress=False)
    rows = sweep(str(spec), "local", workers=1, progress=False, refresh=True)
    assert [r["reused"] for r in rows] == [False, False]
    assert json.loads((tmp_path / "out" / "ppo" / "UArmII-AAA-v0_0" / "train.json").read_text())["steps"] == 96


def test_training_wrapper_and_evaluated_residual_policy_act_identically():
    from robustarms.baselines import make_policy
    from robustarms.baselines.residual import ResidualPolicy
    from robustarms.train.residual import ResidualWrapper

    class Learned:  # a fixed "agent": the same learned action for every observation
        observation_space = action_space = None

        def predict(self, obs, deterministic=True):
            a = np.array([0.7, -1.0, 1.0], np.float32)
            return (a if np.ndim(obs) == 1 else np.tile(a, (len(obs), 1))), None

    env = gym.make("robustarms/UArmII-AAA-v1", disturbance="none", load=0.0)
    hinf = make_policy("hinf", env)
    wrapper, policy = ResidualWrapper(env, hinf, 0.5), ResidualPolicy(Learned(), hinf, 0.5)
    obs, _ = wrapper.reset(seed=0)
    for _ in range(30):
        expected = policy.predict(obs)[0]  # one observation, as the wrapper sees it
        base = hinf.predict(obs)[0]
        learned = np.array([0.7, -1.0, 1.0], np.float32).astype(float)
        np.testing.assert_array_equal(expected, np.clip(base + 0.5 * learned, -1, 1).astype(np.float32))
        obs, _, _, _, info = wrapper.step(Learned().predict(obs)[0])
        np.testing.assert_allclose(info["torque"], expected * env.unwrapped.torque_limits, rtol=1e-6)


def test_resume_reaches_the_runs_own_total_keeps_its_history_and_statistics(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 50, batch_size: 25, n_epochs: 1, normalize_reward: true, "
                  "n_timesteps: 100000, policy_kwargs: {net_arch: [8]}}\n")
    kw = dict(seed=0, out=str(tmp_path), checkpoint_freq=100, hyperparams=str(hp), progress=False)
    run = train("ppo", AAA, timesteps=300, **kw)
    assert sorted(p.name for p in (run / "checkpoints").glob("model_vecnormalize_*_steps.pkl")) == [
        "model_vecnormalize_100_steps.pkl", "model_vecnormalize_200_steps.pkl", "model_vecnormalize_300_steps.pkl"]
    walls = json.loads((run / "checkpoints" / "wall.json").read_text())  # each checkpoint's training wall
    assert list(walls) == ["100", "200", "300"] and 0 < walls["100"] < walls["200"] < walls["300"]
    assert walls["300"] <= json.loads((run / "train.json").read_text())["wall_s"]
    # killed after the checkpoint at 200: no model, no train.json, no checkpoint at 300
    for p in (run / "model.zip", run / "train.json", run / "checkpoints" / "model_300_steps.zip"):
        p.unlink()
    walls["200"] = 1e6  # a marker: the resumed run's wall must start from the checkpoint's record
    (run / "checkpoints" / "wall.json").write_text(json.dumps(walls))
    run = train("ppo", AAA, resume=True, **kw)  # no --timesteps: the run's own 300, not the file's 100 000
    info = json.loads((run / "train.json").read_text())
    assert info["resumed_from"] == 200 and info["steps"] == 300
    assert 1e6 < info["wall_s"] < 1e6 + 600 and "wall_counts_from" not in info  # the killed segment's wall kept
    assert yaml_load(run / "config.yml")["timesteps"] == 300
    assert len((run / "command.txt").read_text().splitlines()) == 2  # both commands, in order
    with pytest.raises(ValueError, match="--timesteps 250 is below the 300 steps"):
        train("ppo", AAA, timesteps=250, resume=True, **kw)
    wall = info["wall_s"]
    run = train("ppo", AAA, timesteps=400, resume=True, **kw)
    info = json.loads((run / "train.json").read_text())
    assert info["steps"] == 400 and info["wall_s"] > wall  # the wall time of every segment, summed
    # a checkpoint from before checkpoints recorded the wall: the wall counts from it, and says so
    for p in (run / "model.zip", run / "train.json", run / "checkpoints" / "wall.json",
              run / "checkpoints" / "model_400_steps.zip"):
        p.unlink()
    info = json.loads((train("ppo", AAA, resume=True, **kw) / "train.json").read_text())
    assert info["wall_counts_from"] == info["resumed_from"] == 300 and info["wall_s"] < 600


def test_a_run_shorter_than_the_checkpoint_frequency_resumes_from_its_model(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 32, batch_size: 16, n_epochs: 1, policy_kwargs: {net_arch: [8]}}\n")
    kw = dict(seed=0, out=str(tmp_path), checkpoint_freq=10000, hyperparams=str(hp), progress=False)
    run = train("ppo", AAA, timesteps=64, **kw)
    assert not list((run / "checkpoints").glob("model_*_steps.zip"))
    run = train("ppo", AAA, timesteps=128, resume=True, **kw)
    assert json.loads((run / "train.json").read_text())["resumed_from"] == 64


def test_an_off_policy_run_below_learning_starts_is_warned_about(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, learning_starts: 500, batch_size: 16, policy_kwargs: {net_arch: [8]}}\n")
    with pytest.warns(UserWarning, match="do not exceed learning_starts=500; the run will make no gradient step"):
        train("sac", AAA, timesteps=100, seed=0, out=str(tmp_path), hyperparams=str(hp), progress=False)


def yaml_load(path):
    import yaml

    return yaml.safe_load(path.read_text())


@pytest.mark.parametrize("kwargs, hp, message", [
    ({"scale": -1.0}, "", r"residual scale must be in \(0, 2\]"),
    ({}, ", warp_factor: 9", r"ppo cannot be built with these hyperparameters .*warp_factor"),
    ({}, ", learning_rate: fast", r"hyperparameter learning_rate must be a number or lin_<number > 0> .*found 'fast'"),
    ({}, ", clip_range: lin_-1", r"hyperparameter clip_range must be a number or lin_<number > 0> .*found 'lin_-1'"),
    ({}, ", n_envs: 1, stagger: true", r"hyperparameter stagger needs the batched env: n_envs >= 2"),
    ({}, ", progress_input: 0", r"hyperparameter progress_input must be a bool, found 0"),
    ({}, ", action_repeat: 0", r"hyperparameter action_repeat must be a positive int, found 0"),
    ({}, ", n_envs: 2, stagger: true, action_repeat: 2", r"hyperparameter stagger needs the batched env: .*action_repeat=2"),
    ({}, ", nominal_fraction: 1.5", r"hyperparameter nominal_fraction must be a number in \[0, 1\], found 1.5"),
    ({"device": "bogus"}, "", r"--device must be auto, cpu, cuda, cuda:N or mps, found 'bogus'"),
])
def test_refused_training_leaves_no_run_folder(tmp_path, kwargs, hp, message):
    f = tmp_path / "hp.yml"
    f.write_text(f"default: {{policy: MlpPolicy, n_steps: 32, batch_size: 16{hp}}}\n")
    with pytest.raises(ValueError, match=message):
        train("ppo", AAA, timesteps=64, seed=0, out=str(tmp_path / "runs"), hyperparams=str(f), progress=False, **kwargs)
    assert not (tmp_path / "runs").exists()


def test_robust_runs_draw_every_episode_themselves_whatever_the_entry_s_nominal_fraction(tmp_path):
    from robustarms.train.train import plan

    f = tmp_path / "hp.yml"
    f.write_text("default: {policy: MlpPolicy, nominal_fraction: 0.25}\n")
    assert plan("ppo", AAA, hyperparams=str(f)).nominal_fraction == 0.25
    assert plan("ppo", AAA, hyperparams=str(f), robust=True).nominal_fraction == 0.0


def test_a_tiny_run_writes_its_learning_curve(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 64, batch_size: 32, n_epochs: 1, action_scale: 0.1, "
                  "policy_kwargs: {net_arch: [8]}}\n")
    run = train("ppo", AAA, timesteps=256, seed=0, out=str(tmp_path), hyperparams=str(hp), progress=False,
                eval_freq=128, eval_episodes=2)
    rows = (run / "learning_curve.csv").read_text().splitlines()
    assert rows[0] == "steps,rms_error_deg,final_error_deg,success_rate" and len(rows) == 3  # at 128 and 256 steps
    assert (run / "learning_curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the last point is the agent's own score on the first two validation seeds, as the evaluation computes it
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval.metrics import episode_metrics
    from robustarms.eval.rollout import rollout_batched

    m = episode_metrics(rollout_batched(BatchedArmEnv(AAA, 2), load_policy(str(run), gym.make(AAA)), VALIDATION.seeds(2)))
    last = [float(x) for x in rows[-1].split(",")]
    assert last[0] == 256 and last[1] == pytest.approx(float(np.mean(m["rms_error_deg"])), rel=1e-9)


def test_ctrl_c_during_training_saves_a_resumable_model_and_exits_130(tmp_path):
    import signal

    from helpers import cli_process, wait_for

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 64, batch_size: 64, n_epochs: 1, policy_kwargs: {net_arch: [8]}}\n")
    out = tmp_path / "runs"
    argv = ["train", "--algo", "ppo", "--env", "robustarms/UArmII-AAA-v1", "--timesteps", "1000000", "--hyperparams",
            str(hp), "--out", str(out), "--checkpoint-freq", "1000", "--eval-freq", "0", "--quiet"]
    run = out / "ppo" / "UArmII-AAA-v1_0"
    with cli_process(argv) as proc:
        wait_for(lambda: list((run / "checkpoints").glob("model_*_steps.zip")), "a checkpoint")
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=600)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("robustarms train: interrupted")
    steps = json.loads((run / "train.json").read_text())["steps"]
    assert 1000 <= steps < 1000000
    from robustarms.train.train import _resume_point

    assert _resume_point(run)[0] == steps  # the interrupted model is the newest state: --resume starts there


def test_a_residual_entry_overrides_the_hyperparameters_of_residual_runs_only(tmp_path):
    from robustarms.train.train import plan

    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, features: error, gamma: 0.9,\n"
                  "  residual: {features: error_integral, normalize_obs: true}}\n")
    plain, res = plan("ppo", AAA, hyperparams=str(hp)), plan("ppo", AAA, residual="pd", hyperparams=str(hp))
    assert (plain.features, plain.normalize_obs) == ("error", False)
    assert (res.features, res.normalize_obs) == ("error_integral", True)
    assert plain.hyperparameters == res.hyperparameters == {"policy": "MlpPolicy", "gamma": 0.9}


def test_params_over_the_file_plan_what_a_whole_copy_of_the_file_with_those_keys_changed_plans(tmp_path):
    """--params is the package entry with some keys changed and nothing else: the SAC envs A/B's arm C, a
    copy of sac.yml with two lines changed, is the same plan as the package file and two params."""
    from robustarms.train.train import parse_params, plan

    arm_c = Path(__file__).parents[1] / "experiments" / "sac_envs_ab" / "sac_8env_half.yml"
    v1 = "robustarms/UArmII-AAA-v1"
    params = parse_params(["n_envs:8", "train_freq:1"])
    assert params == {"n_envs": 8, "train_freq": 1}  # typed, as YAML reads them
    assert plan("sac", v1, params=params).to_dict() == plan("sac", v1, hyperparams=str(arm_c)).to_dict()
    assert plan("sac", v1, params=params) != plan("sac", v1)
    assert parse_params(["policy_kwargs:{net_arch: [256, 256]}", "ent_coef:auto_0.01"]) == {
        "policy_kwargs": {"net_arch": [256, 256]}, "ent_coef": "auto_0.01"}
    assert parse_params(["learning_rate:3e-4", "clip_range:lin_0.2"]) == {"learning_rate": 3e-4, "clip_range": "lin_0.2"}
    # over a residual run's own entry too
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, features: error, residual: {features: error_integral}}\n")
    assert plan("ppo", AAA, residual="pd", hyperparams=str(hp), params={"features": "raw"}).features == "raw"
    for items, message in ((["train_freq"], "key:value .e.g. train_freq:1., found 'train_freq'"),
                           ([":1"], "found ':1'"), (["gamma:"], "found 'gamma:'"),
                           (["gamma:0.9", "gamma:0.8"], "gives 'gamma' twice"),
                           (["policy_kwargs:{net_arch: [1"], "policy_kwargs.*not valid YAML")):
        with pytest.raises(ValueError, match=message):
            parse_params(items)
    with pytest.raises(ValueError, match="params cannot hold 'residual'"):
        plan("ppo", AAA, params={"residual": {"gamma": 0.9}})
    with pytest.raises(ValueError, match="hyperparameter n_envs must be a positive int, found 0"):
        train("sac", AAA, out=str(tmp_path / "out"), params={"n_envs": 0}, progress=False)
    assert not (tmp_path / "out").exists()  # refused before any run folder


def test_a_sweep_s_params_reach_every_job_and_bad_ones_are_refused_naming_the_file(tmp_path):
    from robustarms.train.sweep import jobs, load_sweep

    spec = tmp_path / "s.yml"
    spec.write_text(f"algos: [sac]\nenvs: [{AAA}]\nseeds: [0, 1]\nparams: {{train_freq: 8}}\nout: {tmp_path}\n")
    assert [j["params"] for j in jobs(load_sweep(str(spec)))] == [{"train_freq": 8}] * 2
    spec.write_text(f"algos: [sac]\nenvs: [{AAA}]\nseeds: [0]\nparams: [train_freq]\n")
    with pytest.raises(ValueError, match="s.yml: params must be a mapping"):
        load_sweep(str(spec))


def test_a_linear_schedule_anneals_from_its_value_to_zero_over_the_run(tmp_path):
    hp = tmp_path / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_envs: 2, stagger: true, n_steps: 32, batch_size: 32, n_epochs: 1,\n"
                  "  learning_rate: lin_3e-4, clip_range: lin_0.2, policy_kwargs: {net_arch: [8]}}\n")
    run = train("ppo", AAA, timesteps=128, seed=0, out=str(tmp_path), hyperparams=str(hp), progress=False, eval_freq=0,
                eval_episodes=1)
    config = yaml_load(run / "config.yml")
    assert config["stagger"] is True and config["hyperparameters"]["learning_rate"] == "lin_3e-4"
    import stable_baselines3 as sb3

    model = sb3.PPO.load(run / "model.zip", device="cpu")
    assert model.lr_schedule(1.0) == pytest.approx(3e-4) and model.lr_schedule(0.25) == pytest.approx(7.5e-5)
    assert model.clip_range(0.5) == pytest.approx(0.1)
    # the optimizer keeps the rate of the last update, made with no progress left: annealed to 0
    assert model.policy.optimizer.param_groups[0]["lr"] == 0.0


def test_a_stored_configuration_from_before_a_key_existed_reads_as_that_keys_old_value():
    from robustarms.train.sweep import _differences

    planned = {"algo": "ppo", "stagger": False, "progress_input": True, "action_repeat": 1, "nominal_fraction": 0.0,
               "device": "cpu"}
    assert _differences({"algo": "ppo", "device": "cuda"}, planned) == []  # no stagger then: it ran without
    assert _differences({"algo": "ppo"}, {**planned, "stagger": True}) == ["stagger"]
    assert _differences({"algo": "ppo"}, planned) == []  # it saw the progress then
    assert _differences({"algo": "ppo"}, {**planned, "progress_input": False}) == ["progress_input"]
    assert _differences({"algo": "ppo"}, {**planned, "action_repeat": 1}) == []  # it decided every step then
    assert _differences({"algo": "ppo"}, {**planned, "action_repeat": 10}) == ["action_repeat"]
    assert _differences({"algo": "ppo"}, {**planned, "nominal_fraction": 0.0}) == []  # every episode drawn then
    assert _differences({"algo": "ppo"}, {**planned, "nominal_fraction": 0.25}) == ["nominal_fraction"]
    reward = {"abs_weight": 0.01, "bonus_weight": 0.0, "bonus_width_deg": 1.0}  # no locked_weight then
    assert _differences({**planned, "reward": reward}, {**planned, "reward": {**reward, "locked_weight": 0.0}}) == []
    assert _differences({**planned, "reward": reward}, {**planned, "reward": {**reward, "locked_weight": 0.1}}) == ["reward"]


def test_a_robust_sweep_plans_the_robust_kind_and_scores_on_validation_seeds(tmp_path):
    from robustarms.seeds import VALIDATION
    from robustarms.train.sweep import jobs, load_sweep, prepare

    spec_file = tmp_path / "s.yml"
    spec_file.write_text(f"algos: [ppo]\nenvs: [{AAA}]\nseeds: [0, 1]\nresidual: pd\nrobust: true\ntimesteps: 64\n"
                         f"out: {tmp_path / 'runs'}\n")
    spec = load_sweep(str(spec_file))
    assert spec["eval"]["seed"] == VALIDATION.start  # a sweep is where choices are made: never the test seeds
    todo = prepare(spec)
    assert [j["robust"] for j in todo] == [True, True] and len(jobs(spec)) == 2
    from robustarms.train.train import plan, run_folder

    assert plan("ppo", AAA, 64, 0, "pd", robust=True).robust  # what prepare planned
    assert run_folder(str(tmp_path / "runs"), "ppo", AAA, 0, "pd", True).parent.name == "robust-residual-ppo"


def _with_and_without(tmp_path, algo, monkeypatch, speed_up: str, off, env: str = AAA, extra_hp: str = ""):
    """The same tiny run (256 steps, seed 0) with ``train/speedups.py``'s ``speed_up`` and with it replaced by
    ``off`` (``extra_hp``: more of the hyperparameter entry): both models after asserting their networks
    bitwise equal after the same gradient steps."""
    import stable_baselines3 as sb3
    import torch

    import robustarms.train.speedups as S

    extra = "n_steps: 64, n_epochs: 2" if algo == "ppo" else "learning_starts: 50"
    hp = tmp_path / "hp.yml"
    hp.write_text(f"default: {{policy: MlpPolicy, batch_size: 32, {extra}, policy_kwargs: {{net_arch: [16, 16]}}{extra_hp}}}\n")
    kw = dict(seed=0, hyperparams=str(hp), progress=False, eval_freq=0, eval_episodes=1)
    cls = getattr(sb3, algo.upper())
    fast = cls.load(train(algo, env, timesteps=256, out=str(tmp_path / "fast"), **kw) / "model.zip", device="cpu")
    monkeypatch.setattr(S, speed_up, off)  # apply_all, which train calls, looks it up there
    plain = cls.load(train(algo, env, timesteps=256, out=str(tmp_path / "plain"), **kw) / "model.zip", device="cpu")
    assert fast._n_updates == plain._n_updates > 0
    pa, pb = (torch.cat([p.detach().flatten() for p in m.policy.parameters()]) for m in (fast, plain))
    assert torch.equal(pa, pb)
    return fast, plain


@pytest.mark.parametrize("algo", ["sac", "ppo", "td3"])
def test_multi_tensor_optimizer_updates_train_bitwise_as_the_per_parameter_ones(tmp_path, algo, monkeypatch):
    """The speed-up (torch's ``foreach`` Adam) changes no number: the same run with it and without ends
    with bitwise equal networks after the same gradient steps, and the saved optimizers say which update
    each run used."""
    fast, plain = _with_and_without(tmp_path, algo, monkeypatch, "multi_tensor_updates", lambda model: [])
    opt_fast, opt_plain = (m.policy.optimizer if algo == "ppo" else m.critic.optimizer for m in (fast, plain))
    assert opt_fast.param_groups[0]["foreach"] is True and opt_plain.param_groups[0]["foreach"] is not True


@pytest.mark.parametrize("algo", ["sac", "td3", "ppo"])
def test_mode_switches_only_when_the_mode_changes_and_train_bitwise_as_before(tmp_path, algo, monkeypatch):
    """The speed-up (``set_training_mode`` acts only on a change, setting the flags SB3's walk would set)
    changes no number: the same run with it and without ends with bitwise equal networks; and the patched
    switch leaves every module in the mode asked for (the target networks in eval mode), without the walk."""
    from robustarms.train.speedups import mode_switch_when_changed

    fast, _ = _with_and_without(tmp_path, algo, monkeypatch, "mode_switch_when_changed", lambda policy: None)
    policy = fast.policy
    mode_switch_when_changed(policy)
    calls, original = [], type(policy).set_training_mode
    monkeypatch.setattr(type(policy), "set_training_mode", lambda self, mode: calls.append(mode) or original(self, mode))
    for mode in (False, False, True, True, False, True):
        policy.set_training_mode(mode)
        assert policy.training is mode
        assert all(m.training is mode for name, m in policy.named_modules() if "target" not in name), mode
        assert all(not m.training for name, m in policy.named_modules() if "target" in name)  # SAC's, TD3's targets
    assert calls == []  # the flags were set directly
    twin = copy.deepcopy(policy)  # a copy switches its own modules, not the original's
    twin.set_training_mode(False)
    assert not any(m.training for m in twin.modules()) and policy.training


def test_mode_switch_keeps_the_walk_for_a_module_with_its_own_train():
    """A module that overrides ``train`` (it may do more than set its flag) is switched by SB3's walk."""
    import torch

    from robustarms.train.speedups import mode_switch_when_changed

    seen = []

    class Special(torch.nn.Linear):
        def train(self, mode=True):
            seen.append(mode)
            return super().train(mode)

    class Policy(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.net = Special(2, 2)

        def set_training_mode(self, mode):
            self.train(mode)

    policy = Policy()
    mode_switch_when_changed(policy)
    seen.clear()
    policy.set_training_mode(False)
    policy.set_training_mode(False)
    assert seen == [False] and not policy.net.training


@pytest.mark.parametrize("algo", ["sac", "ppo"])
def test_lean_vec_bookkeeping_trains_bitwise_as_sb3s_own_and_saves_sb3s_statistics(tmp_path, algo, monkeypatch):
    """The VecEnv speed-ups (DummyVecEnv's copies, VecNormalize's one-row statistics) change no number: with
    observations and rewards normalized and episodes of 0.5 s (so terminal observations pass through the
    copies), the same run with them and without ends with bitwise equal networks and equal saved
    statistics, saved as SB3's own ``RunningMeanStd`` (the file loads without robustarms' classes)."""
    import pickle

    from stable_baselines3.common.running_mean_std import RunningMeanStd

    _with_and_without(tmp_path, algo, monkeypatch, "lean_bookkeeping", lambda venv: None, env=SCARA,
                      extra_hp=", normalize_obs: true, normalize_reward: true, env_kwargs: {duration: 0.5}")
    fast, plain = (pickle.loads(next((tmp_path / arm).rglob("vecnormalize.pkl")).read_bytes()) for arm in ("fast", "plain"))
    for a, b in ((fast.obs_rms, plain.obs_rms), (fast.ret_rms, plain.ret_rms)):
        assert type(a) is RunningMeanStd and a.count == b.count > 256
        assert np.array_equal(a.mean, b.mean) and np.array_equal(a.var, b.var)


def test_one_row_statistics_equal_sb3s_bitwise_and_the_copies_are_independent():
    """The one-row update gives SB3's numbers bitwise (float32 and float64 rows, non-finite entries, more
    rows through SB3's own update) and copies as SB3's class; the buffers' copies are new dicts and arrays."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    from robustarms.train.speedups import _InfosCopiedByDict, _ObsCopiedByArray, _one_row_statistics

    rng = np.random.default_rng(0)
    rows = [rng.normal(size=(1, 5)).astype(np.float32) * 10.0 ** k for k in range(-3, 4)]
    rows += [rng.normal(size=(1, 5)), rng.normal(size=(3, 5)), np.array([[1.0, np.inf, 2.0, np.nan, 0.0]])]
    fast, plain = RunningMeanStd(shape=(5,)), RunningMeanStd(shape=(5,))
    fast.__class__ = _one_row_statistics()
    for row in rows:
        with np.errstate(invalid="ignore"):  # inf - inf, as numpy's own variance computes it
            fast.update(row)
            plain.update(row)
        assert np.array_equal(fast.mean, plain.mean, equal_nan=True) and fast.count == plain.count
        assert np.array_equal(fast.var, plain.var, equal_nan=True) and fast.var.dtype == plain.var.dtype
    assert type(copy.deepcopy(fast)) is RunningMeanStd
    infos = _InfosCopiedByDict([{"a": 1.0}, {"b": np.zeros(2)}])
    copied = copy.deepcopy(infos)
    copied[0]["terminal_observation"] = 1
    assert infos[0] == {"a": 1.0} and type(copied) is list and copied[1] is not infos[1]
    obs = _ObsCopiedByArray({None: np.zeros((1, 2))})
    copy.deepcopy(obs)[None][0, 0] = 5.0
    assert obs[None][0, 0] == 0.0


def test_the_training_bench_times_the_speed_ups_that_train_applies(monkeypatch):
    """``train_steps_per_s`` (train/bench.py) measures what ``robustarms train`` runs: its models get
    train/speedups.py's ``apply_all`` (before 2026-12-24 they did not, so the bench timed SB3's plain path)."""
    import robustarms.train.bench as B
    import robustarms.train.speedups as S

    seen, original = [], S.apply_all
    monkeypatch.setattr(S, "apply_all", lambda model, venv: seen.append(model) or original(model, venv))
    assert B.train_rate("sac", "dummy", 32) > 0
    assert len(seen) == 1 and seen[0].critic.optimizer.param_groups[0]["foreach"] is True
