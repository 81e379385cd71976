"""Reliability: what a fresh machine, a careless caller or a killed process must not break (issue 32).

One section per guarantee: the core install's CLI, ended episodes, outputs that would destroy a file,
run folders, signals and workers, resumed runs, damaged inputs, the environment around the process.
Each test fails with its fix removed (said beside it where that is not plain).
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import robustarms  # noqa: F401
from robustarms.cli import main
from robustarms.eval import results
from robustarms.eval.leaderboard import readme_rows

ROOT = Path(__file__).resolve().parents[1]
A = "robustarms/UArmII-AAA-v1"
TINY_HP = "default: {policy: MlpPolicy, n_steps: 64, batch_size: 64, n_epochs: 1, policy_kwargs: {net_arch: [8]}}\n"

def _blocking(modules: tuple[str, ...]) -> str:
    """Code that makes ``modules`` (and their submodules) unimportable and unfound in the child Python."""
    return ("import sys, importlib.abc\n"
            f"BLOCKED = {modules!r}\n"
            "class Block(importlib.abc.MetaPathFinder):\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name.split('.')[0] in BLOCKED:\n"
            "            raise ModuleNotFoundError(f'No module named {name!r}')\n"
            "sys.meta_path.insert(0, Block())\n"
            "import importlib.util\n"
            "_find = importlib.util.find_spec\n"
            "importlib.util.find_spec = lambda n, *a: None if n.split('.')[0] in BLOCKED else _find(n, *a)\n")


# A child Python in which stable_baselines3, torch and ray cannot be imported: the core install.
NO_EXTRAS = _blocking(("stable_baselines3", "torch", "ray"))


def _core_cli(argv: list[str], cwd) -> subprocess.CompletedProcess:
    code = NO_EXTRAS + "from robustarms.cli import main\nsys.exit(main(sys.argv[1:]))\n"
    return subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, cwd=cwd, timeout=600,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})


# --- 1. the core install -------------------------------------------------------------------------------
def test_building_the_cli_imports_no_extra():
    code = ("import sys; from robustarms.cli import build_parser; build_parser(); "
            "print(sorted(m for m in ('stable_baselines3', 'torch', 'ray') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_core_modules_are_pyprojects_dependencies():
    import tomllib

    from robustarms.environment import CORE_MODULES

    deps = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["dependencies"]
    names = [d.split(">")[0].split("<")[0].split("=")[0].split("[")[0].strip() for d in deps]
    assert sorted({"pyyaml": "yaml"}.get(n, n) for n in names) == sorted(CORE_MODULES)


def test_the_ids_named_for_a_python_without_the_core_are_the_ids_registered():
    import robustarms.envs as E
    from robustarms.environment import REGISTERED_IDS

    assert sorted(REGISTERED_IDS) == sorted(E.ALL_IDS) == sorted(k for k in gym.registry if k.startswith("robustarms/"))


def test_gym_make_in_a_python_with_gymnasium_but_without_mujoco_says_what_is_missing():
    """Seen before the fix: `import robustarms` registered nothing there, so gym.make raised Gymnasium's
    "Namespace robustarms not found", which points at a typo, not at the missing dependency."""
    code = _blocking(("mujoco",)) + (
        "import gymnasium as gym, robustarms\n"
        "try:\n"
        "    gym.make('robustarms/UArmII-PAP-v1', disturbance=False)\n"
        "except ModuleNotFoundError as e:\n"
        "    print('REFUSED', e)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("REFUSED robustarms needs the core dependency mujoco, which this Python (")
    assert "-m pip install -e ." in done.stdout


@pytest.mark.parametrize("how", ["installed", "source folder"])
def test_help_needs_only_the_standard_library_and_commands_say_where_to_install(tmp_path, how):
    """In a Python without the core dependencies (robustarms run under another Python than the one it was
    installed into, or from its source folder alone: no site-packages, the checkout first on the path, so the
    subpackages are its top-level folders): every --help works, and running anything says which Python lacks
    what, in one line."""
    from robustarms.environment import CORE_MODULES

    if how == "installed":
        flags, start = [], _blocking(CORE_MODULES + ("stable_baselines3", "torch", "ray"))
    else:  # -S: no site module, so neither the dependencies nor the editable install's finder
        flags, start = ["-S"], f"import sys\nsys.path.insert(0, {str(ROOT)!r})\nBLOCKED = {CORE_MODULES!r}\n"
    code = start + (
        "import argparse, contextlib, io, json\n"
        "from robustarms.cli import build_parser, main\n"
        "sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))\n"
        "helps = {}\n"
        "for name in [None, *sub.choices]:\n"
        "    out = io.StringIO()\n"
        "    with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):\n"
        "        main(['--help'] if name is None else [name, '--help'])\n"
        "    helps[str(name)] = out.getvalue()\n"
        "errors = {}\n"
        "for stmt in ('import robustarms.envs', 'from robustarms.eval import load_policy'):\n"
        "    try:\n"
        "        exec(stmt)\n"
        "    except ModuleNotFoundError as e:\n"
        "        errors[stmt] = str(e)\n"
        "loaded = sorted(m for m in sys.modules if m.split('.')[0] in BLOCKED)\n"
        "print(json.dumps({'helps': helps, 'errors': errors, 'loaded': loaded, 'exe': sys.executable}))\n"
        "sys.exit(main(sys.argv[1:]))\n")
    done = subprocess.run([sys.executable, *flags, "-c", code, "compare", "--episodes", "1", "--out", str(tmp_path / "c")],
                          capture_output=True, text=True, cwd=tmp_path, timeout=300)
    report = __import__("json").loads(done.stdout.splitlines()[-1])
    assert report["loaded"] == []
    assert len(report["helps"]) == 11
    for name, text in report["helps"].items():
        assert text.startswith("usage: robustarms") and "--help" in text, name
    assert "this Python lacks gymnasium mujoco numpy" in report["helps"]["compare"]
    assert set(report["errors"]) == {"import robustarms.envs", "from robustarms.eval import load_policy"}
    for message in (*report["errors"].values(), done.stderr):
        assert "robustarms needs the core dependencies gymnasium, mujoco, numpy" in message
        assert f"{report['exe']} -m pip install -e ." in message
    assert done.returncode == 2 and done.stderr.startswith("robustarms compare: error: ")
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "c").exists()


def test_without_the_rl_extra_compare_runs_and_train_names_the_extra(tmp_path):
    done = _core_cli(["compare", "--policies", "pd", "--episodes", "1", "--out", str(tmp_path / "c"), "--quiet"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "c" / "UArmII-APA-v1" / "compare.csv").exists()
    for argv in (["train", "--algo", "ppo", "--env", A], ["eval", "--env", A, "--policy", "ppo"],
                 ["leaderboard", "--envs", A, "--out", str(tmp_path / "lb.csv")]):
        refused = _core_cli(argv, tmp_path)
        assert refused.returncode == 2 and "needs the rl extra" in refused.stderr, (argv, refused.stderr)
        assert "pip install" in refused.stderr and "Traceback" not in refused.stderr
    assert not (tmp_path / "lb.csv").exists()


# --- 2. ended episodes ---------------------------------------------------------------------------------
def _run_to_end(env, action: float):
    while True:
        *_, terminated, truncated, _ = env.step(np.full(env.action_space.shape, action))
        if terminated or truncated:
            return terminated, truncated


@pytest.mark.parametrize("kwargs, action, ended_by", [({"disturbance": "none"}, 0.0, "truncated"),
                                                      ({"max_speed": 0.5, "disturbance": "none"}, 1.0, "terminated")])
def test_stepping_an_ended_episode_needs_a_reset(kwargs, action, ended_by):
    env = gym.make(A, disable_env_checker=True, **kwargs)
    env.reset(seed=0)
    terminated, truncated = _run_to_end(env, action)
    assert {"terminated": terminated, "truncated": truncated}[ended_by]
    with pytest.raises(gym.error.ResetNeeded, match=r"Cannot call env.step\(\) on an episode that has ended"):
        env.step(np.zeros(env.action_space.shape))
    env.reset(seed=1)
    env.step(np.zeros(env.action_space.shape))  # a reset clears it


@pytest.mark.parametrize("compiled", [True, False])
def test_the_task_refuses_a_step_count_past_its_disturbance_table(compiled):
    """The compiled kernel does not check indices (numba): past the table it read 1e252 N·m and, after
    ~1e6 steps, segfaulted. It now checks them; the numpy path says the same."""
    env = gym.make(A, disturbance="none").unwrapped
    env.reset(seed=0)
    task = env.task
    task.compiled = compiled
    task.step_count[:] = task.w.shape[1]  # one past the last row
    with pytest.raises(gym.error.ResetNeeded, match=r"past the episode's 1000 steps"):
        task.controls(np.zeros((1, 3)))


def test_the_batched_env_never_reads_past_an_episode_across_autoresets():
    from robustarms.envs.batched import BatchedArmEnv

    env = BatchedArmEnv(A, 2, disturbance="none")
    env.reset(seed=[0, 1])
    ends = 0
    for _ in range(2 * env.task.episode_steps + 5):  # two whole episodes and into a third, each autoreset
        _, _, terminated, truncated, info = env.step(np.zeros((2, 3)))
        ends += int(np.sum(terminated | truncated))
        assert np.all(info["disturbance"] == 0.0) and np.all(env.task.step_count <= env.task.episode_steps)
    assert ends == 4


# --- 3. outputs that would destroy a file --------------------------------------------------------------
@pytest.mark.parametrize("flags", [["--out", "X.csv", "--markdown", "X.csv"], ["--markdown", "R.md", "--readme", "R.md"],
                                   ["--out", "X.csv", "--markdown", "X.csv.meta.json"]])
def test_an_output_equal_to_another_is_refused_before_anything_is_written(flags, tmp_path, capsys):
    for name in ("X.csv", "R.md", "X.csv.meta.json"):
        (tmp_path / name).write_text("precious\n")
    (tmp_path / "link.md").symlink_to(tmp_path / "R.md")
    argv = ["leaderboard", "--envs", A, "--policies", "pd"] + [str(tmp_path / f) if f[0] != "-" else f for f in flags]
    assert main(argv) == 2
    assert "are the same file" in capsys.readouterr().err
    assert all((tmp_path / n).read_text() == "precious\n" for n in ("X.csv", "R.md", "X.csv.meta.json"))


def test_a_symlink_is_the_same_file_and_writes_follow_it(tmp_path, capsys):
    target = tmp_path / "R.md"
    target.write_text("precious\n")
    (tmp_path / "link.md").symlink_to(target)
    assert main(["leaderboard", "--envs", A, "--policies", "pd", "--markdown", str(target), "--readme",
                 str(tmp_path / "link.md")]) == 2
    assert "are the same file" in capsys.readouterr().err and target.read_text() == "precious\n"
    real = tmp_path / "real.csv"
    (tmp_path / "lb.csv").symlink_to(real)
    results.atomic_write(str(tmp_path / "lb.csv"), "text\n")
    assert (tmp_path / "lb.csv").is_symlink() and real.read_text() == "text\n"


def test_a_subset_leaderboard_cannot_drop_the_readme_s_rows(tmp_path, capsys):
    from robustarms.eval.leaderboard import README_BEGIN, README_END

    readme = tmp_path / "README.md"  # a README that shows the whole table (leaderboard.md between its markers)
    readme.write_text(f"# x\n{README_BEGIN}\n{(ROOT / 'leaderboard.md').read_text(encoding='utf-8')}{README_END}\n",
                      encoding="utf-8")
    before = readme.read_text()
    assert main(["leaderboard", "--envs", A, "--policies", "pd", "--out", str(tmp_path / "fresh.csv"), "--readme",
                 str(readme)]) == 2
    err = capsys.readouterr().err
    rows = len(readme_rows(str(readme)))  # every row of its table but the one pd row on A that fresh.csv will hold
    assert rows > 100
    assert f"its table has {rows - 1} rows that" in err and readme.read_text() == before
    assert not (tmp_path / "fresh.csv").exists()


# --- 4. run folders ------------------------------------------------------------------------------------
def test_a_run_folder_being_trained_is_locked(tmp_path):
    from robustarms.train.train import run_folder, run_lock, train

    run = run_folder(str(tmp_path), "ppo", A, 0)
    with run_lock(run):  # another process holds it (flock locks are per open file, so this acts as one)
        with pytest.raises(ValueError, match=rf"is being trained by another process \(pid {os.getpid()}\)"):
            train("ppo", A, 64, out=str(tmp_path), progress=False)
    assert not run.exists()


def test_a_sweep_refuses_a_repeated_seed(tmp_path):
    from robustarms.train.sweep import load_sweep

    f = tmp_path / "s.yml"
    f.write_text(f"algos: [ppo]\nenvs: [{A}]\nseeds: [0, 0]\n")
    with pytest.raises(ValueError, match=r"'seeds' repeats 0"):
        load_sweep(str(f))


def test_resume_refuses_changed_hyperparameters_unless_overridden_and_records_what_it_used(tmp_path):
    import yaml

    from robustarms.train.train import train

    hp, hp2 = tmp_path / "hp.yml", tmp_path / "hp2.yml"
    hp.write_text(TINY_HP)
    hp2.write_text(TINY_HP.replace("n_epochs: 1", "n_epochs: 1, gamma: 0.5"))
    kw = dict(out=str(tmp_path / "runs"), progress=False, eval_freq=0)
    run = train("ppo", A, 64, hyperparams=str(hp), **kw)
    with pytest.raises(ValueError, match=r"hyperparameters.gamma \(None -> 0.5\); pass --override"):
        train("ppo", A, 192, hyperparams=str(hp2), resume=True, **kw)
    train("ppo", A, 192, hyperparams=str(hp2), resume=True, override=True, **kw)
    assert yaml.safe_load((run / "config.yml").read_text())["hyperparameters"]["gamma"] == 0.5
    import stable_baselines3 as sb3

    assert sb3.PPO.load(run / "model.zip").gamma == 0.5  # the model used what config.yml records


# --- 6. a finished run resumed -------------------------------------------------------------------------
def test_a_finished_run_resumed_says_it_is_complete_and_exits_0(tmp_path, capsys):
    hp = tmp_path / "hp.yml"
    hp.write_text(TINY_HP)
    base = ["train", "--algo", "ppo", "--env", A, "--hyperparams", str(hp), "--out", str(tmp_path), "--quiet",
            "--eval-freq", "0"]
    assert main(base + ["--timesteps", "100"]) == 0
    assert "ppo: 100 steps round up to 128" in capsys.readouterr().err  # said when the run is planned
    assert main(base + ["--resume"]) == 0
    assert "is complete: 128 steps of the 100 planned; nothing to train" in capsys.readouterr().err


# --- 7. damaged inputs ---------------------------------------------------------------------------------
def _leaderboard_text() -> str:
    return (ROOT / "leaderboard.csv").read_text(encoding="utf-8")


def _line_of(fragment: str) -> int:
    """The line number of the first line of the shipped leaderboard holding ``fragment``."""
    return next(i for i, line in enumerate(_leaderboard_text().splitlines(), 1) if fragment in line)


def _first_row() -> list[str]:
    return _leaderboard_text().splitlines()[1].split(",")


_RMS = "," + _first_row()[5] + ","  # the first row's rms_error_deg, between its neighbours' commas
_EPISODES_SEED = "," + ",".join(_first_row()[3:5]) + ","  # its episodes and seed


@pytest.mark.parametrize("damage, message", [
    (lambda t: t[: len(t) // 2], r"ends without a newline"),
    (lambda t: t + t.splitlines()[0] + "\n", r"repeats the header"),
    (lambda t: t.replace(_RMS, ",fast,", 1), rf"line {_line_of(_RMS)}: rms_error_deg 'fast' is not a number"),
    (lambda t: t.replace(",analytic,", ",magic,", 1), rf"line {_line_of(',analytic,')}: kind 'magic' is not one of"),
    (lambda t: t.replace("robustarms/UArmII-AAA-v1,", "robustarms/Nope-v1,", 1), r"line 2: unknown env_id"),
    (lambda t: t.replace(_EPISODES_SEED, ",ten," + _first_row()[4] + ",", 1), r"line 2: episodes 'ten' is not a number"),
])
def test_a_damaged_leaderboard_is_refused_with_its_line_and_left_as_it_is(damage, message, tmp_path, capsys):
    f = tmp_path / "lb.csv"
    text = damage(_leaderboard_text())
    f.write_text(text)
    assert main(["leaderboard", "--envs", A, "--policies", "pd", "--out", str(f)]) == 2
    assert __import__("re").search(message, capsys.readouterr().err)
    assert f.read_text() == text


def test_resume_passes_over_a_truncated_checkpoint_to_the_newest_readable_one(tmp_path):
    from robustarms.train.train import latest_checkpoint

    folder = tmp_path / "checkpoints"
    folder.mkdir()
    for steps in (1000, 2000):
        with zipfile.ZipFile(folder / f"model_{steps}_steps.zip", "w") as z:
            z.writestr("data", "x" * 1000)
    newest = folder / "model_2000_steps.zip"
    newest.write_bytes(newest.read_bytes()[:200])  # cut short mid-write
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert latest_checkpoint(folder) == folder / "model_1000_steps.zip"
    assert any("model_2000_steps.zip is unreadable" in str(w.message) for w in caught)


def test_checkpoints_are_written_atomically(tmp_path):
    """A checkpoint appears whole or not at all: each file goes to a temporary name first."""
    from robustarms.train.train import _saved

    seen = []
    _saved(tmp_path / "model_1_steps.zip", lambda p: seen.append((p, os.path.exists(tmp_path / "model_1_steps.zip")))
           or Path(p).write_text("x"))
    assert seen == [(str(tmp_path / ".tmp-model_1_steps.zip"), False)]
    assert (tmp_path / "model_1_steps.zip").read_text() == "x" and not (tmp_path / ".tmp-model_1_steps.zip").exists()


@pytest.mark.parametrize("edit, message", [
    (("residual.json", "{bad"), r"residual.json is not valid JSON"),
    (("residual.json", '{"base": "nope", "scale": 0.2}'), r"residual.json: expected \{\"base\": null or one of"),
    (("config.yml", "env_id: [1, 2"), r"config.yml is not valid YAML"),
    (("kind.txt", "weird"), r"kind.txt says 'weird'"),
    (("config.yml", None), r"has no config.yml naming the id it was trained on"),
])
def test_a_broken_agent_folder_is_refused_naming_the_file(edit, message, tmp_path):
    import shutil

    from robustarms.eval.load_policy import load_policy, models_folder

    run = tmp_path / "agent"
    shutil.copytree(f"{models_folder()}/UArmII-AAA-v1/residual-ppo", run)
    name, text = edit
    (run / name).unlink() if text is None else (run / name).write_text(text + "\n")
    with pytest.raises(ValueError, match=message):
        load_policy(str(run), gym.make(A))


# --- 8. the environment around the process -------------------------------------------------------------
def test_numba_caches_in_a_temp_folder_where_neither_of_its_own_can_be_written():
    from robustarms.environment import numba_cache_dir

    unwritable = "/proc/robustarms-test"  # nobody, root included, can create a file under /proc
    folder = numba_cache_dir(unwritable, {"XDG_CACHE_HOME": unwritable})
    assert folder is not None and folder.startswith(__import__("tempfile").gettempdir())
    assert numba_cache_dir(unwritable, {"XDG_CACHE_HOME": unwritable, "NUMBA_CACHE_DIR": "/x"}) is None
    assert numba_cache_dir(str(ROOT / "envs"), {}) is None


def test_a_python_without_mujoco_is_told_it_is_not_the_one_robustarms_was_installed_into(monkeypatch):
    from robustarms import environment

    monkeypatch.setitem(sys.modules, "mujoco", None)   # import mujoco raises ModuleNotFoundError, name 'mujoco'
    with pytest.raises(ModuleNotFoundError, match=r"robustarms needs MuJoCo \(a core dependency.*this Python \(") as e:
        environment.import_mujoco()
    assert e.value.name == "mujoco" and f"{sys.executable} -m pip install -e ." in str(e.value)


def test_a_bad_mujoco_gl_breaks_only_rendering(tmp_path):
    env = {**os.environ, "MUJOCO_GL": "bogus"}
    out = subprocess.run([sys.executable, "-m", "robustarms.cli", "eval", "--env", A, "--policy", "pd", "--episodes", "1",
                          "--no-worst-case", "--no-robustness", "--quiet"], capture_output=True, text=True, env=env,
                         timeout=600, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    code = "import gymnasium as gym, robustarms; gym.make('robustarms/UArmII-AAA-v1', render_mode='rgb_array')"
    refused = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert "MUJOCO_GL='bogus' is not one of egl, osmesa, glfw" in refused.stderr


def test_a_window_without_a_display_is_refused_before_any_work(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(ValueError, match=r"render_mode='human' opens a window, and there is no display"):
        gym.make(A, render_mode="human")


def test_a_cuda_device_without_cuda_is_refused(tmp_path):
    torch = pytest.importorskip("torch")
    if torch.cuda.is_available():
        pytest.skip("this machine has CUDA")
    from robustarms.train.train import train

    with pytest.raises(ValueError, match=r"--device cuda: this machine has 0 CUDA devices"):
        train("ppo", A, 64, device="cuda", out=str(tmp_path / "runs"), progress=False)
    assert not (tmp_path / "runs").exists()


# --- 5. workers die with their parent ------------------------------------------------------------------
PARENT = """
import os, sys, time
from robustarms.eval.parallel import run_jobs
def job(x):
    print(os.getpid(), flush=True)
    time.sleep(600)
if __name__ == "__main__":
    for _ in run_jobs(job, [0, 1], "local", 2):
        pass
"""


def test_pool_workers_die_when_their_parent_is_killed(tmp_path):
    import signal

    from helpers import wait_for

    script = tmp_path / "parent.py"
    script.write_text(PARENT)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    workers = []
    try:
        workers = [int(proc.stdout.readline()) for _ in range(2)]
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()

        def gone():
            alive = []
            for pid in workers:
                try:
                    with open(f"/proc/{pid}/stat") as f:
                        alive.append(f.read().split()[2] != "Z")
                except FileNotFoundError:
                    alive.append(False)
            return not any(alive)

        wait_for(gone, "the workers' end", timeout=120)  # they used to stay alive, blocked on the pipe, for minutes
    finally:
        for pid in workers:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        proc.kill()


# --- 9/11. the README's examples ---------------------------------------------------------------------------
def _readme_commands() -> list[list[str]]:
    import shlex

    text, out, inside = (ROOT / "README.md").read_text(encoding="utf-8"), [], False
    for line in text.splitlines():
        if line.startswith("```"):
            inside = line.strip() == "```bash"
            continue
        if inside and line.startswith("robustarms "):
            out.append(shlex.split(line.split("  #")[0].split(" # ")[0], comments=True)[1:])
    return out


def test_every_readme_command_parses_and_names_files_that_exist():
    from robustarms.cli import build_parser

    commands = _readme_commands()
    assert len(commands) >= 5
    for argv in commands:
        args = build_parser().parse_args(argv)  # a renamed or removed flag fails here
        for key in ("file", "hyperparams"):  # inputs the command reads must be in the checkout
            path = getattr(args, key, None)
            assert path is None or (ROOT / path).exists(), (argv, path)


def test_duplicate_env_kwargs_and_names_are_refused(capsys):
    for argv, message in (
            (["eval", "--env", A, "--policy", "pd", "--env-kwarg", "load=0.1", "--env-kwarg", "load=0.2"],
             "--env-kwarg load is given twice (0.1, then 0.2)"),
            (["leaderboard", "--envs", f"{A},{A}", "--policies", "pd"], f"--envs names '{A}' more than once"),
            (["leaderboard", "--envs", A, "--policies", "pd,pd"], "--policies names 'pd' more than once"),
            (["compare", "--policies", "pd,pd"], "--policies names 'pd' more than once"),
            (["leaderboard", "--address", "h:1", "--envs", A, "--policies", "pd"], "used only with --backend ray")):
        assert main(argv) == 2, argv
        assert message in capsys.readouterr().err, argv

