"""The wheel: built from the source tree, installed (no editable path) into a fresh virtual environment,
it finds its shipped agents from any folder."""

import os
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    import setuptools

    # this environment's setuptools when it meets pyproject's build requirement (faster, offline), else pip's own
    (need,) = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["build-system"]["requires"]
    isolation = [] if int(setuptools.__version__.split(".")[0]) >= int(need.split(">=")[1]) else ["--use-pep517"]
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(tmp / "dist"),
                            *(isolation or ["--no-build-isolation"])], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    (wheel,) = (tmp / "dist").glob("robustarms-*.whl")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(tmp / "venv")], check=True)
    python = tmp / "venv" / "bin" / "python"
    site = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    # the dependencies (mujoco, torch, …) from this environment, as a plain path: its .pth files, and with
    # them the editable install of the source tree, are not processed there
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q", str(wheel)],
                   check=True, capture_output=True)
    return tmp, python


def test_the_installed_wheel_loads_a_shipped_agent_by_name_from_any_folder(installed):
    tmp, python = installed
    code = ("import gymnasium as gym, numpy as np, robustarms\n"
            "from robustarms.eval.load_policy import load_policy, models_folder\n"
            "env = gym.make('robustarms/UArmII-AAA-v1'); obs, _ = env.reset(seed=0)\n"
            "p = load_policy('ppo', env); a, _ = p.predict(obs[None])\n"
            "from robustarms.eval.recipes import recipe_row\n"  # a recipe's seeds and scores are package data too
            "r = recipe_row('robustarms/UArmII-AAA-v1', 'residual-ppo', dict(episodes=30, seed=2000000, population=8,"
            " iterations=3, repetitions=2))\n"
            "print(robustarms.__file__); print(models_folder()); print(p.name, p.kind, a.shape, r['n_seeds'])")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "ROBUSTARMS_MODELS")}
    out = subprocess.run([python, "-c", code], cwd=tmp, capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    where, models, loaded = out.stdout.strip().splitlines()
    assert where.startswith(str(tmp / "venv")) and models.startswith(str(tmp / "venv"))  # not the source tree
    assert loaded == "ppo rl (1, 3) 5"


def test_the_installed_command_compares_an_analytic_law_and_a_shipped_agent(installed):
    tmp, python = installed
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "ROBUSTARMS_MODELS")}
    out = subprocess.run([python.parent / "robustarms", "compare", "--env", "robustarms/UArmII-AAA-v1", "--policies",
                          "hinf,ppo", "--episodes", "1", "--out", str(tmp / "cmp"), "--quiet"], cwd=tmp,
                         capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert (tmp / "cmp" / "UArmII-AAA-v1" / "ppo.png").exists()
