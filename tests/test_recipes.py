"""Recipes (eval/recipes.py): ≥ 5 seeds of one configuration, shipped by validation, scored on test seeds,
reported as the IQM over seeds."""

import json

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

from robustarms.eval import recipes  # noqa: E402
from robustarms.eval import results as lb  # noqa: E402
from robustarms.eval.intervals import iqm  # noqa: E402
from robustarms.eval.leaderboard import run_leaderboard  # noqa: E402
from robustarms.seeds import TEST  # noqa: E402

AAA = "robustarms/UArmII-AAA-v1"
TINY = dict(episodes=3, seed=TEST.start, repetitions=1, population=2, iterations=1)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Five tiny PPO runs of one configuration, seeds 0–4 (a few seconds each)."""
    from robustarms.train.train import train

    out = tmp_path_factory.mktemp("runs")
    hp = out / "hp.yml"
    hp.write_text("default: {policy: MlpPolicy, n_steps: 64, batch_size: 32, policy_kwargs: {net_arch: [8]}}\n")
    return [train("ppo", AAA, timesteps=64, seed=s, out=str(out), hyperparams=str(hp), eval_freq=0, progress=False)
            for s in range(5)]


@pytest.fixture
def models(tmp_path, monkeypatch):
    monkeypatch.setenv("ROBUSTARMS_MODELS", str(tmp_path / "models"))
    return tmp_path / "models"


def test_a_recipe_ships_the_median_validation_seed_and_its_row_is_the_iqm_over_seeds(runs, models):
    record = recipes.ship(AAA, "ppo", [str(r) for r in runs])
    val = [recipes.validation_rms(r) for r in runs]
    assert record["seeds"] == [0, 1, 2, 3, 4]
    assert val[record["shipped_seed"]] == sorted(val)[2]  # the median of five, by validation, not test
    folder = models / "UArmII-AAA-v1" / "ppo"
    shipped = runs[record["shipped_seed"]] / "model.zip"
    assert (folder / "model.zip").read_bytes() == shipped.read_bytes()
    assert sorted(p.name for p in (folder / "seeds").iterdir()) == [f"seed{s}" for s in range(5)]
    assert not (folder / "seeds" / "seed0" / "checkpoints").exists()

    with pytest.raises(ValueError, match="not scored"):
        recipes.recipe_row(AAA, "ppo", TINY)
    seeds = recipes.score(AAA, "ppo", TINY)
    row = recipes.recipe_row(AAA, "ppo", TINY)
    assert row["n_seeds"] == 5 and row["preview"] == 0 and row["policy"] == "ppo" and row["kind"] == "rl"
    rms = [s["rms_error_deg"] for s in seeds]
    assert row["rms_error_deg"] == pytest.approx(iqm(np.array(rms)))  # the middle three seeds' mean
    assert row["rms_error_deg_lo"] <= row["rms_error_deg"] <= row["rms_error_deg_hi"]
    assert row["l2_gain_worst"] == pytest.approx(iqm(np.array([s["l2_gain_worst"] for s in seeds])))
    # the per-seed spread: the extremes of the seeds' own numbers, which the IQM's interval does not bound
    assert (row["rms_error_deg_seed_min"], row["rms_error_deg_seed_max"]) == pytest.approx((min(rms), max(rms)), rel=1e-5)
    assert row["rms_error_deg_seed_min"] <= row["rms_error_deg"] <= row["rms_error_deg_seed_max"]
    assert len(lb.read(recipes.seeds_path(AAA, "ppo"))) == 5  # every seed's own row is kept

    # the leaderboard takes the row from the scored seeds, and refuses them scored with other settings
    out = run_leaderboard(str(models / "lb.csv"), envs=[AAA], policies=["ppo", "pd"], workers=1, progress=False, **TINY)
    got = {r["policy"]: r for r in out["rows"]}
    assert got["ppo"]["n_seeds"] == "5" and float(got["ppo"]["rms_error_deg"]) == pytest.approx(row["rms_error_deg"], rel=1e-5)
    assert float(got["ppo"]["rms_error_deg_seed_max"]) == pytest.approx(max(rms), rel=1e-5)
    assert got["pd"]["rms_error_deg_seed_min"] == "nan"   # a law nothing was trained for has no seeds to spread
    md = (models / "lb.md").read_text() if (models / "lb.md").exists() else lb.to_markdown(out["rows"])
    ppo_line = next(line for line in md.splitlines() if "| ppo |" in line)
    assert f"| {lb._number(min(rms))}–{lb._number(max(rms))} |" in ppo_line
    with pytest.raises(ValueError, match="its seeds were scored with .* the leaderboard asks for"):
        run_leaderboard(str(models / "lb.csv"), envs=[AAA], policies=["ppo"], progress=False, **{**TINY, "episodes": 4})


def test_a_seed_range_leaves_out_seeds_without_the_number_and_is_nan_where_none_has_it():
    assert recipes.seed_range([0.4, float("nan"), 0.1, 2.0]) == (0.1, 2.0)
    assert all(np.isnan(recipes.seed_range([float("nan")] * 5)))


def test_a_recipe_is_five_runs_of_one_configuration(runs, models, tmp_path):
    with pytest.raises(ValueError, match="needs >= 5 runs"):
        recipes.ship(AAA, "ppo", [str(r) for r in runs[:4]])
    with pytest.raises(ValueError, match="repeat a training seed"):
        recipes.ship(AAA, "ppo", [str(r) for r in runs[:4]] + [str(runs[0])])
    other = tmp_path / "other"
    import shutil

    shutil.copytree(runs[4], other)
    config = yaml.safe_load((other / "config.yml").read_text())
    config["timesteps"] = 128
    (other / "config.yml").write_text(yaml.safe_dump(config))
    with pytest.raises(ValueError, match="differs from .* in timesteps: a recipe is one configuration"):
        recipes.ship(AAA, "ppo", [str(r) for r in runs[:4]] + [str(other)])
    # a run stopped by a signal saves its model and a train.json at the steps it reached: not a seed
    short = tmp_path / "short"
    shutil.copytree(runs[4], short)
    record = json.loads((short / "train.json").read_text())
    (short / "train.json").write_text(json.dumps({**record, "steps": 32}))
    with pytest.raises(ValueError, match="short stopped at 32 of its 64 steps .*trains every seed to its budget"):
        recipes.ship(AAA, "ppo", [str(r) for r in runs[:4]] + [str(short)])
    assert not models.exists()  # nothing written


def test_a_recipe_record_with_too_few_seeds_is_refused(runs, models):
    recipes.ship(AAA, "ppo", [str(r) for r in runs])
    path = models / "UArmII-AAA-v1" / "ppo" / recipes.RECIPE
    record = json.loads(path.read_text())
    path.write_text(json.dumps({**record, "seeds": record["seeds"][:3]}))
    with pytest.raises(ValueError, match="3 seeds; a recipe needs >= 5"):
        recipes.read_recipe(AAA, "ppo")


def test_every_shipped_recipe_is_whole_and_ships_its_median_validation_seed():
    """Each models/<id>/<name>/recipe.json: >= 5 seed folders of one configuration, the shipped model the
    seed of median validation RMS, and every seed scored on the test seeds with the leaderboard's settings."""
    import robustarms.envs as E

    found = recipes.recipes(list(E.ENV_IDS))
    for env_id, name in found:
        record = recipes.read_recipe(env_id, name)
        folder = recipes.recipe_folder(env_id, name)
        runs = [folder / "seeds" / f"seed{s}" for s in record["seeds"]]
        recipes.check_runs(env_id, runs)  # >= 5, distinct seeds, one configuration
        val = [recipes.validation_rms(r) for r in runs]
        assert val[record["seeds"].index(record["shipped_seed"])] == sorted(val)[(len(val) - 1) // 2], (env_id, name)
        shipped = folder / "seeds" / f"seed{record['shipped_seed']}" / "model.zip"
        assert (folder / "model.zip").read_bytes() == shipped.read_bytes(), (env_id, name)
        rows = lb.read(str(folder / recipes.SEEDS_CSV))
        assert sorted(r["policy"] for r in rows) == sorted(f"{name}-seed{s}" for s in record["seeds"])
        assert all(int(r["seed"]) == TEST.start and int(r["episodes"]) == 30 for r in rows), (env_id, name)
    assert found, "no recipe shipped"


def test_recipe_walls_sum_a_recipe_s_seeds_and_estimate_a_preview_as_five_runs_at_the_recipe_s_steps(
        runs, models, monkeypatch):
    import shutil

    monkeypatch.setattr(recipes, "BUDGET", {})  # no front door: a preview's recipe steps are its own plan
    recipes.ship(AAA, "ppo", [str(r) for r in runs])
    shutil.copytree(runs[0], models / "UArmII-AAA-v1" / "sac")  # a single-seed agent: a preview
    walls = [json.loads((r / "train.json").read_text())["wall_s"] for r in runs]
    got = {r["name"]: r for r in recipes.walls([AAA])}
    assert got["ppo"]["measured"] and got["ppo"]["seeds"] == 5 and got["ppo"]["wall_s"] == pytest.approx(sum(walls))
    assert not got["sac"]["measured"] and got["sac"]["wall_s"] == pytest.approx(5 * walls[0])
    text = recipes.walls_markdown(list(got.values()))
    assert f"Recipes trained: 1 of 2, {sum(walls) / 3600:.1f} h measured" in text
    assert f"the whole set ≈ {(sum(walls) + 5 * walls[0]) / 3600:.1f} h" in text
    assert f"the 1 preview's recipe ≈ {5 * walls[0] / 3600:.1f} h more (estimated)" in text
    assert "undercount" not in text and "the recipe's" not in text
    done = recipes.walls_markdown([got["ppo"]])  # every recipe trained: no estimate left to state
    assert "Recipes trained: 1 of 1" in done and "estimated" not in done
    # a preview stopped before its planned total is scaled to it: its recipe trains every seed to the end
    sac = models / "UArmII-AAA-v1" / "sac" / "train.json"
    planned = yaml.safe_load((runs[0] / "config.yml").read_text())["timesteps"]
    sac.write_text(json.dumps({**json.loads(sac.read_text()), "steps": planned // 4}))
    got = {r["name"]: r for r in recipes.walls([AAA])}
    assert got["sac"]["wall_s"] == pytest.approx(5 * walls[0] * planned / (planned // 4))
    assert f"× 4.00: the recipe's {planned} steps, the run's {planned // 4})" in recipes.walls_markdown(
        list(got.values()))
    # the front door's budget, the package command's total, wins over the run's plan (a budget set since)
    got = {r["name"]: r for r in recipes.walls([AAA], budget=lambda config: 2 * planned)}
    assert got["sac"]["wall_s"] == pytest.approx(5 * walls[0] * 2 * planned / (planned // 4))
    assert got["ppo"]["wall_s"] == pytest.approx(sum(walls))  # a recipe's walls are measured, never scaled
    # a seed resumed from a checkpoint with no wall record counts from there: the table says so
    info = json.loads((runs[2] / "train.json").read_text())
    (runs[2] / "train.json").write_text(json.dumps({**info, "wall_counts_from": 128}))
    try:
        assert recipes.ship(AAA, "ppo", [str(r) for r in runs])["train_wall_counts_from"] == {"2": 128}
        assert "5 seeds, measured (1 seed counted from a resume on: an undercount)" in recipes.walls_markdown(
            recipes.walls([AAA]))
    finally:  # the runs are the module's
        (runs[2] / "train.json").write_text(json.dumps(info))


def test_a_preview_s_recipe_steps_are_the_package_command_s():
    """The budget the front door registers: train/hyperparams' total for a run's config, whatever file the run
    itself was trained from (the AAP sac preview's A/B file planned 1.5M; the package entry says the same)."""
    from robustarms.train.commands import recipe_budget
    from robustarms.train.train import load_hyperparams

    config = yaml.safe_load((recipes.recipe_folder("robustarms/UArmII-AAP-v1", "sac") / "config.yml").read_text())
    assert recipe_budget(config) == load_hyperparams("sac", "robustarms/UArmII-AAP-v1")["n_timesteps"] == 1_500_000
    assert recipe_budget({**config, "algo": "ppo"}) == load_hyperparams("ppo", "robustarms/UArmII-AAP-v1")["n_timesteps"]


def test_docs_seeds_shows_the_current_recipe_walls():
    """docs/seeds.md's table is `robustarms recipe walls` on the shipped models (after a ship:
    `robustarms recipe walls --update docs/seeds.md`)."""
    from pathlib import Path

    import robustarms.envs as E

    doc = (Path(__file__).parents[1] / "docs" / "seeds.md").read_text(encoding="utf-8")
    start, end = doc.find(recipes.WALLS_BLOCK[0]), doc.find(recipes.WALLS_BLOCK[1])
    assert 0 <= start < end, "docs/seeds.md has no recipe walls block"
    from robustarms.train.commands import recipe_budget  # what the command uses (the front door registers it)

    table = recipes.walls_markdown(recipes.walls(list(E.ENV_IDS), budget=recipe_budget))
    assert doc[start + len(recipes.WALLS_BLOCK[0]):end] == table


def test_the_walls_block_is_replaced_in_place_and_a_file_without_it_refused(tmp_path):
    md = tmp_path / "x.md"
    md.write_text("before\n" + recipes.WALLS_BLOCK[0] + "old\n" + recipes.WALLS_BLOCK[1] + "\nafter\n")
    recipes.update_walls_block(str(md), "new\n")
    assert md.read_text() == "before\n" + recipes.WALLS_BLOCK[0] + "new\n" + recipes.WALLS_BLOCK[1] + "\nafter\n"
    md.write_text("no block\n")
    with pytest.raises(ValueError, match="no recipe walls block"):
        recipes.update_walls_block(str(md), "new\n")
    assert md.read_text() == "no block\n"
    with pytest.raises(ValueError, match="no such file"):
        recipes.update_walls_block(str(tmp_path / "missing.md"), "new\n")
