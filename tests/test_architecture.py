"""The house rules a newcomer relies on: one policy registry, one-way layers, one front door."""

import ast
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import robustarms
from robustarms.baselines import policy_names, register_policy, unregister_policy
from robustarms.cli import main
from robustarms.eval.leaderboard import jobs

ROOT = Path(__file__).resolve().parents[1]
AAA = "robustarms/UArmII-AAA-v0"
LAYERS = ("envs", "baselines", "eval", "train")  # each may import only those before it
# modules of the root package that every layer may use: leaves that import no layer themselves
ROOT_LEAVES = ("robustarms.arguments", "robustarms.environment", "robustarms.extras", "robustarms.plotting",
               "robustarms.seeds")


class ZeroTorque:
    """A toy controller: no torque at all, so the arm stays where it starts."""

    def __init__(self, env):
        self.n_active = env.action_space.shape[0]

    @classmethod
    def from_env(cls, env):
        return cls(env)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        return np.zeros(obs.shape[:-1] + (self.n_active,), np.float32), state


@pytest.fixture
def toy():
    register_policy("toy", ZeroTorque, "baseline")
    yield "toy"
    unregister_policy("toy")


def test_a_controller_added_through_the_registry_alone_reaches_every_command(toy, tmp_path, capsys):
    assert "toy" in policy_names(default=True) and "toy" in policy_names(residual_base=True)
    # eval --policy: at rest at 0 with no torque and no disturbance, the arm ends exactly 20° short
    out = tmp_path / "toy.json"
    assert main(["eval", "--env", AAA, "--policy", "toy", "--episodes", "1", "--no-worst-case", "--no-robustness",
                 "--env-kwarg", "disturbance=none", "--env-kwarg", "load=0.0", "--json", str(out), "--quiet"]) == 0
    import json

    row = json.loads(out.read_text())
    assert row["policy"] == "toy" and row["kind"] == "baseline"
    assert row["final_error_deg"] == pytest.approx(20.0, abs=1e-9) and row["torque_rms"] == 0.0
    # compare --policies, and compare's defaults
    assert main(["compare", "--env", AAA, "--policies", "toy,pd", "--episodes", "1", "--out", str(tmp_path / "c"),
                 "--quiet"]) == 0
    assert (tmp_path / "c" / AAA.split("/")[-1] / "toy.png").exists() and "toy" in capsys.readouterr().out
    assert "toy" in policy_names(default=True, env_id=AAA)  # compare's default list on an id
    # the leaderboard's policy list
    assert (AAA, "toy", {}) in jobs([AAA], None, {})


def test_registry_refuses_bad_entries():
    with pytest.raises(ValueError, match="a policy named 'hinf' is registered already"):
        register_policy("hinf", ZeroTorque, "analytic")
    with pytest.raises(ValueError, match="policy kind must be one of analytic, baseline, found 'magic'"):
        register_policy("x", ZeroTorque, "magic")
    with pytest.raises(ValueError, match=r"without ',', '/'"):
        register_policy("a,b", ZeroTorque, "baseline")
    with pytest.raises(ValueError, match="must have from_env"):
        register_policy("x", object, "baseline")
    assert "x" not in policy_names()


def _imports(path: Path) -> set[str]:
    """Every module a source file imports, relative imports resolved within its package."""
    package = "robustarms." + path.parent.name
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{parent}.{base}" if base else parent
            out.add(base)
    return out


@pytest.mark.parametrize("layer", LAYERS)
def test_layers_read_in_one_direction(layer):
    allowed = {f"robustarms.{x}" for x in LAYERS[: LAYERS.index(layer) + 1]} | set(ROOT_LEAVES)
    files = sorted((ROOT / layer).glob("*.py"))
    assert files
    for f in files:
        ours = {m for m in _imports(f) if m.split(".")[0] == "robustarms"}
        bad = {m for m in ours if ".".join(m.split(".")[:2]) not in allowed}
        assert not bad, f"{f.relative_to(ROOT)} imports {sorted(bad)}; {layer}/ may import only {sorted(allowed)}"


@pytest.mark.parametrize("leaf", ROOT_LEAVES)
def test_the_root_package_s_shared_modules_import_no_layer(leaf):
    ours = {m for m in _imports(ROOT / "robustarms" / f"{leaf.split('.')[1]}.py") if m.split(".")[0] == "robustarms"}
    assert ours <= set(ROOT_LEAVES), (f"{leaf} imports {sorted(ours - set(ROOT_LEAVES))}: every layer may import it, "
                                      f"so it may import no layer (only other shared modules)")


def _imported_names(path: Path) -> set[tuple[str, str]]:
    """(module, name) of every ``from module import name`` of a source file, relative modules resolved."""
    package = "robustarms." + path.parent.name
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{parent}.{base}" if base else parent
            out |= {(base, a.name) for a in node.names}
    return out


def _layer(module: str) -> str:
    return module.split(".")[1] if module.startswith("robustarms.") and module.count(".") else module


SOURCES = sorted(p for d in LAYERS + ("robustarms",) for p in (ROOT / d).glob("*.py"))


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_name_and_no_subcommand_module_crosses_a_package(path):
    """A package uses another's public names only, and another's subcommands module (its command-line
    surface) only from the front door (``robustarms/cli.py``): train/ stands on its own."""
    here = "robustarms" if path.parent.name == "robustarms" else path.parent.name
    for module, name in _imported_names(path):
        if not module.startswith("robustarms") or _layer(module) == here:
            continue
        assert not name.startswith("_"), f"{path.relative_to(ROOT)} imports the private {module}.{name}"
        if path != ROOT / "robustarms" / "cli.py":
            assert not (module.endswith(".commands") or name == "commands"), (
                f"{path.relative_to(ROOT)} imports {module}.{name}: shared argument types are robustarms.arguments")


def test_the_import_check_sees_a_forbidden_import(tmp_path):
    (tmp_path / "eval").mkdir()
    bad = tmp_path / "eval" / "x.py"
    bad.write_text("from robustarms.train.train import train\nfrom ..train import sweep\n")
    assert {"robustarms.train.train", "robustarms.train"} <= _imports(bad)


def test_front_door_lists_every_subcommand_and_the_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    assert e.value.code == 0
    text = capsys.readouterr().out
    for cmd in ("compare", "eval", "leaderboard", "bench", "train", "sweep"):
        assert cmd in text
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"robustarms {robustarms.__version__}" != "robustarms unknown"


def test_import_robustarms_registers_the_ids():
    code = "import robustarms, gymnasium as gym; e = gym.make('robustarms/UArmII-AAA-v0'); print(e.spec.id)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == AAA, out.stderr


def test_design_references_resolve():
    """Every 'docs/<file> §n' a source file or the README cites names a file and section that exist."""
    import re

    cited = {}
    for f in [ROOT / "README.md", *ROOT.glob("*/*.py")]:
        for doc, sec in re.findall(r"(docs/[\w.-]+\.md) §(\d+)", f.read_text(encoding="utf-8")):
            cited.setdefault((doc, sec), f.relative_to(ROOT))
    assert cited
    for (doc, sec), where in cited.items():
        path = ROOT / doc
        assert path.exists(), f"{where} cites {doc}, which does not exist"
        assert re.search(rf"^## {sec}\. ", path.read_text(encoding="utf-8"), re.M), f"{where} cites {doc} §{sec}: no such section"
    steering = "DESIGN" + ".md"  # spelled apart so that this file does not cite it either
    stray = [f.relative_to(ROOT) for f in [ROOT / "README.md", *ROOT.glob("*/*.py")] if steering in f.read_text(encoding="utf-8")]
    assert not stray, f"{stray} cite the steering design file, which is not in the repository (cite docs/design.md)"


TOY_METRIC = r'''
import sys, numpy as np
import robustarms.eval.metrics as M
# the toy: the largest RMS error of the episodes, a row of the table and nothing else
M.METRICS = M.METRICS + (M.Metric("toy_peak_rms_deg", "peak RMS (°)", "largest episode RMS", M._max,
                                  episode_key="rms_error_deg", curve=True, findings=True),)
from robustarms.eval import compare, findings, intervals, results
from robustarms.train import curves
assert "toy_peak_rms_deg" in results.COLUMNS and {"toy_peak_rms_deg_lo", "toy_peak_rms_deg_hi"} <= set(results.WRITTEN)
assert "toy_peak_rms_deg" in results.MD_COLUMNS and "toy_peak_rms_deg" in compare.TABLE
assert "toy_peak_rms_deg" in curves.FIELDS and ("toy_peak_rms_deg", "peak RMS (°)", False) in findings.NUMBERS
per_episode = {"rms_error_deg": np.array([0.1, 0.4, 0.2]), "success": np.array([True, True, False])}
assert M.aggregate({**per_episode, **{k: np.zeros(3) for k in ("max_error_deg", "final_error_deg", "settle_time_s",
                   "torque_rms", "control_energy", "l2_gain")}})["toy_peak_rms_deg"] == 0.4
rows = results.read(sys.argv[1])  # written before the toy existed: read with the toy at its older files' value
assert rows and all(r["toy_peak_rms_deg"] == "nan" for r in rows)
assert results.to_csv(rows).splitlines()[0].split(",") == list(results.WRITTEN)
print("ok")
'''


def test_a_metric_added_to_the_table_alone_reaches_every_column_table_and_curve():
    """README's "Where to add a metric": one row of ``metrics.METRICS`` (and its per-episode value) is all
    it takes; the CSV columns and intervals, leaderboard.md, compare's table, the learning curve and the
    findings derive from it, and an older leaderboard file reads with the new column."""
    out = subprocess.run([sys.executable, "-c", TOY_METRIC, str(ROOT / "leaderboard.csv")], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


TOY_REWARD_TERM = r'''
import gymnasium as gym, numpy as np
import robustarms.envs.reward as R
# the toy: an L1 effort term, one row of the table and nothing else
R.REWARD_TERMS.append(R.RewardTerm("effort_abs", "effort_abs_weight", 0.0, R.ACTION, 1, "Σ |a|"))
from robustarms.envs.batched import BatchedArmEnv
env = gym.make("robustarms/UArmII-AAA-v1", effort_abs_weight=2.0)
env.reset(seed=0)
a = np.array([0.5, -0.25, 0.1], np.float32)
_, r, _, _, info = env.step(a)
assert np.isclose(info["reward_effort_abs"], -2.0 * np.abs(a.astype(float)).sum(), rtol=1e-12)
assert np.isclose(r, sum(info[k] for k in R.info_keys()), rtol=1e-12)
venv = BatchedArmEnv("robustarms/UArmII-AAA-v1", 2, effort_abs_weight=2.0)
venv.reset(seed=0)
venv.task.compiled = False  # the numpy path reads the same table
_, r_np, _, _, info_np = venv.step(np.tile(a, (2, 1)))
assert np.allclose(info_np["reward_effort_abs"], info["reward_effort_abs"], rtol=1e-12) and np.isclose(r_np[0], r)
try:
    gym.make("robustarms/UArmII-AAA-v1", effort_abs_weight=-1.0)
except ValueError as e:
    assert "effort_abs_weight must be a finite number >= 0" in str(e)
else:
    raise AssertionError("a negative weight was accepted")
print("ok")
'''


def test_a_reward_term_added_to_the_table_alone_reaches_both_step_paths_and_the_keywords():
    """README's "Where to add a reward term": one ``RewardTerm`` row of ``envs/reward.py`` gives its env
    keyword (validated), its ``info`` entry and its share of the reward, compiled and numpy alike."""
    out = subprocess.run([sys.executable, "-c", TOY_REWARD_TERM], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


TOY_CATEGORY = r'''
import robustarms.eval.robustness as rob
# the toy: a long observation delay, one Category line and nothing else
rob.CATEGORIES = rob.CATEGORIES + (rob._leveled("long_delay", "delay", (0.05,), "delay={} s", seeded=False),)
rob.CATEGORY_COLUMNS = tuple(c.column for c in rob.CATEGORIES)  # derived so in the module itself
from robustarms.eval import results
from robustarms.train import robust
assert "robustness_long_delay" in results.COLUMNS and "robustness_long_delay" in results.WRITTEN
assert robust.RANGES["delay"] == (0.0, 0.05, "perturbation")  # the robust kind trains across the new level too
from robustarms.baselines import make_policy
from robustarms.envs.task_spec import TaskSpec
task = TaskSpec.make("robustarms/UArmII-AAA-v1")
r = rob.robustness_suite(task, make_policy("pd", task), repetitions=1)
assert "robustness_long_delay" in r and r["robustness_detail"]["long_delay"].keys() == {"delay=0.05 s"}
print("ok")
'''


def test_a_robustness_category_added_by_one_line_reaches_the_suite_the_columns_and_the_robust_ranges():
    """README's "Where to add a perturbation": a ``Category`` line of ``eval/robustness.py`` over a perturbation of
    ``eval/perturbations.py`` gives the suite's settings, the CSV column and the robust kind's training range."""
    out = subprocess.run([sys.executable, "-c", TOY_CATEGORY], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


# Where a gym env is built outside envs/: only where one is stepped or rendered, never to learn what a task is
# (that is the TaskSpec's: TaskSpec.make(id, **kwargs)). Each file's count of `gym.make(` calls, and why.
GYM_MAKE_ALLOWED = {
    "eval/bench.py": (4, "measures the single env through gym.make"),
    "eval/commands.py": (1, "the video command renders a single env"),
    "eval/video.py": (1, "renders a single env"),
    "train/robust.py": (2, "the robust kind steps randomized single envs"),
    "train/train.py": (1, "the DummyVecEnv path trains on single envs"),
}


def test_no_gym_env_is_built_as_configuration():
    found = {}
    for path in SOURCES:
        rel = str(path.relative_to(ROOT))
        calls = sum(1 for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
                    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "make"
                    and isinstance(node.func.value, ast.Name) and node.func.value.id == "gym")
        if calls and not rel.startswith("envs/"):
            found[rel] = calls
    assert found == {k: n for k, (n, _) in GYM_MAKE_ALLOWED.items()}, found


OBS_ARITHMETIC = re.compile(r"\b(obs|row|x|observation)\[[^\]]*\b[1-7] \* (self\.)?n\b|// 7\b|7 \* (self\.)?n \+ 2")


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_observations_are_read_by_name_not_by_index_arithmetic(path):
    """``ObsLayout`` and the block indices of envs/observation.py name every field; an observation read
    as ``row[2 * n + j]`` (or its size as ``7 * n + 2``) elsewhere breaks silently when the layout changes."""
    if path.name == "observation.py":
        return
    bad = [f"{i}: {line.strip()}" for i, line in enumerate(path.read_text().splitlines(), 1) if OBS_ARITHMETIC.search(line)]
    assert not bad, f"{path.relative_to(ROOT)} reads observations by index arithmetic: {bad}"


def test_the_index_arithmetic_check_sees_it():
    assert OBS_ARITHMETIC.search("e = row[j] - row[2 * n + j]") and OBS_ARITHMETIC.search("n = (size - 2) // 7")
    assert not OBS_ARITHMETIC.search("row[Q_REF * n + j]")


# functions allowed past 60 lines or 10 parameters, and why (the rest of the package keeps to both)
LONG_OR_WIDE = {
    "envs/task_spec.py:build": "every keyword gym.make takes, validated in one place (they stay flat: they are gym.make's)",
    "train/train.py:train": "the train command's options, one keyword each (typed configs next)",
    "train/train.py:plan": "train's options that shape a run, one keyword each as train takes them",
    "envs/task_kernel.py:_outcome": "a numba kernel: its arrays are passed one by one (no objects in nopython mode)",
    "baselines/single_obs_kernel.py:_hinf_torques": "a numba kernel (arrays one by one)",
    "baselines/single_obs_kernel.py:_hinf_rows": "a numba kernel (arrays one by one)",
    "baselines/single_obs_kernel.py:_linear_torques": "a numba kernel (arrays one by one)",
    "eval/leaderboard.py:run_leaderboard": "the leaderboard command's options, one keyword each",
    "eval/evaluate.py:evaluate": "the evaluation's settings, one keyword each (the leaderboard passes them through)",
    "eval/worst_case.py:worst_case_gain": "the search's settings, one keyword each",
    "eval/compare.py:compare": "the compare command's options, one keyword each",
}


def test_functions_fit_on_a_screen_and_take_few_parameters():
    found = {}
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                a = node.args
                bound = int(bool(a.args) and a.args[0].arg in ("self", "cls"))
                params = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) - bound
                lines = node.end_lineno - node.lineno + 1
                if lines > 60 or params > 10:
                    found[f"{path.relative_to(ROOT)}:{node.name}"] = (lines, params)
    assert set(found) <= set(LONG_OR_WIDE), {k: v for k, v in found.items() if k not in LONG_OR_WIDE}
    assert set(LONG_OR_WIDE) <= set(found), f"no longer long or wide, drop from the list: {set(LONG_OR_WIDE) - set(found)}"
