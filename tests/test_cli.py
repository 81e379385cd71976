"""The command line end to end on tiny budgets, and its refusals of bad input."""

import csv
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import robustarms.envs  # noqa: F401
from robustarms.cli import main
from robustarms.eval import load_policy
from robustarms.eval import results as lb

AAA = "robustarms/UArmII-AAA-v0"
TINY = ["--episodes", "1", "--repetitions", "1", "--quiet"]


def test_leaderboard_end_to_end_writes_the_design_columns_and_replaces_rows(tmp_path, capsys):
    out, md = tmp_path / "lb.csv", tmp_path / "lb.md"
    args = ["leaderboard", "--out", str(out), "--markdown", str(md), "--envs", AAA, "--policies", "pd,hinf",
            "--population", "2", "--iterations", "1", "--workers", "1", *TINY]
    assert main(args) == 0
    args[args.index("pd,hinf")] = "pd"
    assert main(args) == 0  # a re-run replaces pd's row and keeps hinf's
    with open(out, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    assert tuple(header[: len(lb.COLUMNS)]) == lb.COLUMNS and len(rows) == 2
    row = dict(zip(header, rows[1], strict=True))
    assert row["policy"] == "pd" and row["kind"] == "baseline" and row["episodes"] == "1"
    assert 0 <= float(row["robustness_score"]) <= 1 and float(row["l2_gain_worst"]) > 0
    assert "| UArmII-AAA-v0 | hinf | analytic |" in md.read_text()


def test_eval_writes_json_keyed_by_metric_names(tmp_path):
    out = tmp_path / "m.json"
    assert main(["eval", "--env", AAA, "--policy", "hinf", "--json", str(out), "--no-worst-case", "--no-robustness",
                 "--env-kwarg", "load=0.0", "--env-kwarg", "disturbance=paper", *TINY]) == 0
    m = json.loads(out.read_text())
    assert set(lb.COLUMNS) <= set(m) and m["robustness_score"] is None  # skipped parts are null, not invented
    assert m["success_rate"] == 1.0 and m["final_error_deg"] < 0.5 and m["l2_gain_worst"] is None  # measured 0.17°
    assert m["gamma"] == 3.0 and 0 < m["l2_gain"] < 10


def test_compare_writes_table_csv_and_figures_into_the_env_s_folder(tmp_path, capsys):
    assert main(["compare", "--env", AAA, "--policies", "hinf,pd", "--out", str(tmp_path), "--episodes", "2",
                 "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "hinf" in text and "rms_error_deg" in text and "2 episodes per policy" in text
    folder = tmp_path / AAA.split("/")[-1]
    with open(folder / "compare.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["policy"] for r in rows] == ["hinf", "pd"] and all(r["episodes"] == "2" for r in rows)
    assert all(r["created_at"].startswith("20") and r["created_at"].endswith("+00:00") for r in rows)
    for name in ("hinf.png", "pd.png", "errors.png"):
        assert (folder / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (folder / "notes.txt").write_text("mine")  # not compare's: it stays
    assert main(["compare", "--env", AAA, "--policies", "pd", "--out", str(tmp_path), "--episodes", "1", "--quiet"]) == 0
    assert "1 episode per policy" in capsys.readouterr().out
    assert sorted(p.name for p in folder.iterdir()) == ["compare.csv", "errors.png", "files.txt", "notes.txt", "pd.png"]


def test_a_model_whose_name_holds_a_control_character_or_comma_is_refused(tmp_path):
    import shutil

    from robustarms.eval.load_policy import models_folder

    src = Path(models_folder()) / "UArmII-AAA-v1" / "ppo"
    for bad in ("a,b", "x\ry"):
        run = tmp_path / bad
        shutil.copytree(src, run)
        with pytest.raises(ValueError, match="holds a comma or a control character"):
            load_policy(str(run), gym.make("robustarms/UArmII-AAA-v1"))
    with pytest.raises(ValueError, match=r"CSV cell policy='x\\ry' holds a control character; nothing written"):
        lb.to_csv([{"env_id": AAA, "policy": "x\ry"}])


@pytest.mark.parametrize("argv, message", [
    (["eval", "--env", "robustarms/UArmII-XYZ-v0", "--policy", "pd"], "valid: robustarms/UArmII-AAA-v1"),
    (["eval", "--env", AAA, "--policy", "magic"], "unknown policy 'magic'; valid: hinf, lin-brandt, pd"),
    (["eval", "--env", AAA, "--policy", "missing/model.zip"], "does not exist"),
    (["compare", "--policies", "hinf,lqr"], "unknown policy 'lqr'"),
    (["leaderboard", "--envs", "robustarms/Nope-v0"], "unknown environment"),
])
def test_bad_names_list_the_valid_ones(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_bad_episodes_are_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["eval", "--env", AAA, "--policy", "pd", "--episodes", "0"])
    assert e.value.code == 2
    assert "argument --episodes: expected an integer >= 1, found '0'" in capsys.readouterr().err


def test_malformed_leaderboard_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "lb.csv"
    out.write_text("not,a,leaderboard\n")
    assert main(["leaderboard", "--out", str(out), "--envs", AAA, *TINY]) == 2
    assert "malformed leaderboard header" in capsys.readouterr().err and out.read_text() == "not,a,leaderboard\n"


def test_model_files_that_do_not_fit_are_refused(tmp_path):
    bad = tmp_path / "junk.zip"
    bad.write_text("not a zip")
    env = gym.make(AAA)
    with pytest.raises(ValueError, match="not a stable-baselines3 model"):
        load_policy(str(bad), env)
    sb3 = pytest.importorskip("stable_baselines3")
    model = sb3.PPO("MlpPolicy", gym.make("robustarms/SCARA-v0"), n_steps=64, device="cpu")
    model.save(tmp_path / "scara" / "model.zip")
    with pytest.raises(ValueError, match=r"has no config.yml naming the id it was trained on"):
        load_policy(str(tmp_path / "scara" / "model.zip"), gym.make("robustarms/SCARA-v0"))
    with pytest.raises(ValueError, match=r"action shape expected \(3,\) but found \(2,\)"):
        load_policy(str(tmp_path / "scara" / "model.zip"), env, force=True)
    loaded = load_policy(str(tmp_path / "scara" / "model.zip"), gym.make("robustarms/SCARA-v0"), force=True)
    assert loaded.kind == "rl" and loaded.name == "scara"
    obs = np.zeros((4, gym.make("robustarms/SCARA-v0").observation_space.shape[0]))
    assert loaded.predict(obs)[0].shape == (4, 2)


def test_bench_tiny_writes_every_field(tmp_path):
    out = tmp_path / "bench.json"
    assert main(["bench", "--tiny", "--quiet", "--out", str(out), "--leaderboard-meta", str(tmp_path / "none")]) == 0
    b = json.loads(out.read_text())
    keys = {"env_steps_per_s", "reacher_v5_steps_per_s", "raw_mj_step_per_s", "hinf_predict_us", "lin_brandt_predict_us",
            "batched_steps_per_s", "sync_vector_steps_per_s", "async_vector_steps_per_s", "leaderboard_wall_s", "machine"}
    assert keys <= set(b)
    assert set(b["env_steps_per_s"]) == set(robustarms.envs.ENV_IDS) and all(v > 0 for v in b["env_steps_per_s"].values())
    assert b["raw_mj_step_per_s"] > 0 and b["hinf_predict_us"] > 0 and b["leaderboard_wall_s"] is None
    assert set(b["batched_steps_per_s"]) == {"1", "4"} and b["machine"]["cpus"] >= 1


def test_figures_name_policies_whose_error_curves_coincide():
    from robustarms.eval.plots import coinciding

    t = np.linspace(0, 1, 50)
    base = {"q": np.zeros((1, 50, 2)), "q_ref": np.zeros((1, 50, 2)), "controlled": np.ones((1, 50, 2), bool),
            "valid": np.ones((1, 50), bool), "time": t[None]}
    a = {**base, "q": np.sin(2 * np.pi * t)[None, :, None].repeat(2, axis=2) * 0.1}
    b = {**a, "q": a["q"] * 1.01}  # 1 % apart: one curve hides the other
    c = {**a, "q": -a["q"]}
    pairs = coinciding({"pd": a, "lin-brandt": b, "hinf": c}, 0)
    assert [(x, y) for x, y, _ in pairs] == [("pd", "lin-brandt")]
    assert pairs[0][2] == pytest.approx(np.rad2deg(0.001), rel=0.05)


def test_a_run_folder_stands_for_its_model_and_an_agent_trained_elsewhere_is_refused(tmp_path, capsys):
    sb3 = pytest.importorskip("stable_baselines3")
    run = tmp_path / "ppo" / "UArmII-APA-v0_0"
    model = sb3.PPO("MlpPolicy", gym.make("robustarms/UArmII-APA-v0"), n_steps=64, device="cpu")
    model.save(run / "model.zip")
    (run / "name.txt").write_text("ppo\n")
    (run / "config.yml").write_text("env_id: robustarms/UArmII-APA-v0\n")
    loaded = load_policy(str(run), gym.make("robustarms/UArmII-APA-v0"))
    assert loaded.name == "ppo@UArmII-APA-v0_0" and loaded.kind == "rl"  # never the shipped agent's bare name
    # the same spaces on another id (v1, or another two-action configuration): refused unless forced
    for other in ("robustarms/UArmII-APA-v1", "robustarms/UArmII-AAP-v0"):
        with pytest.raises(ValueError, match=r"was trained on robustarms/UArmII-APA-v0, not .*; pass --force"):
            load_policy(str(run), gym.make(other))
    assert load_policy(str(run), gym.make("robustarms/UArmII-APA-v1"), force=True).name == "ppo@UArmII-APA-v0_0"
    assert main(["eval", "--env", "robustarms/UArmII-APA-v1", "--policy", str(run), "--episodes", "1", "--no-worst-case",
                 "--no-robustness", "--quiet"]) == 2
    assert "was trained on robustarms/UArmII-APA-v0" in capsys.readouterr().err


def test_a_negative_seed_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["eval", "--env", AAA, "--policy", "pd", "--seed", "-1"])
    assert e.value.code == 2 and "argument --seed: expected an integer >= 0, found '-1'" in capsys.readouterr().err


@pytest.mark.parametrize("signame, code, said", [("SIGINT", 130, "interrupted"), ("SIGTERM", 143, "terminated")])
def test_ctrl_c_or_sigterm_stops_the_leaderboard_and_keeps_finished_rows(tmp_path, signame, code, said):
    import signal

    from helpers import cli_process, wait_for

    out = tmp_path / "lb.csv"
    envs = ",".join(robustarms.envs.ENV_IDS[:7])  # 21 UArm II pairs: far more than finish before the signal
    argv = ["leaderboard", "--out", str(out), "--envs", envs, "--policies", "pd,hinf,lin-brandt", "--episodes", "1",
            "--repetitions", "1", "--population", "2", "--iterations", "1", "--workers", "2", "--quiet"]
    with cli_process(argv) as proc:
        wait_for(lambda: out.exists() and len(lb.read(str(out))) >= 1, "a finished row")
        proc.send_signal(getattr(signal, signame))
        _, err = proc.communicate(timeout=600)  # an end, not a speed bound: the worker pool is stopped, not awaited
    assert proc.returncode == code, err
    assert err.strip().splitlines()[-1] == f"robustarms leaderboard: {said}; results finished before it are kept"
    assert "Traceback" not in err
    rows = lb.read(str(out))
    assert 1 <= len(rows) < 21


@pytest.mark.parametrize("argv, message", [
    # FILE is a plain file: a path under it cannot be created (permissions cannot be relied on: tests may run as root)
    (["eval", "--env", AAA, "--policy", "pd", "--json", "FILE/m.json"], "--json 'FILE/m.json' cannot be created"),
    (["leaderboard", "--envs", AAA, "--markdown", "FILE/x.md"], "--markdown 'FILE/x.md' cannot be created"),
    (["leaderboard", "--envs", AAA, "--out", "DIR"], "--out 'DIR' is a folder; expected a file"),
    (["compare", "--out", "FILE"], "--out 'FILE' is a file; expected a folder"),
    (["bench", "--out", "FILE/b.json"], "--out 'FILE/b.json' cannot be created"),
])
def test_outputs_that_cannot_be_written_are_refused_before_any_work(argv, message, tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    sub = lambda s: s.replace("FILE", str(tmp_path / "f")).replace("DIR", str(tmp_path))  # noqa: E731
    assert main([sub(a) for a in argv]) == 2
    assert sub(message) in capsys.readouterr().err


def test_a_population_of_one_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["leaderboard", "--population", "1"])
    assert e.value.code == 2 and "argument --population: expected an integer >= 2" in capsys.readouterr().err


def test_every_option_of_every_subcommand_says_what_it_is_and_its_default():
    import argparse

    from robustarms.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        text = " ".join(parser.format_help().split())
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help, (name, action.dest)  # every option is explained
            if action.option_strings and not action.required:
                shown = " ".join(action.help.split())
                assert "default" in shown or f"{shown} (default: " in text, (name, action.dest)
