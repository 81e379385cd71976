"""Leaderboard CSV: exact columns, keyed merge, atomic writes, malformed files refused."""

import csv
import os

import pytest

from robustarms.eval import results as lb

DESIGN_COLUMNS = ("env_id, policy, kind, episodes, seed, rms_error_deg, max_error_deg, final_error_deg, "
                  "settle_time_s, success_rate, torque_rms, control_energy, l2_gain, l2_gain_worst, robustness_score, "
                  "robustness_model, robustness_velocity_noise, robustness_torque_noise, robustness_actuator_lag, "
                  "robustness_delay, robustness_torque_pulses, robustness_error_deg, version, created_at").split(", ")


def _row(env="robustarms/UArmII-AAA-v0", policy="pd", rms=1.0):
    r = {c: 0.5 for c in lb.COLUMNS}
    r.update(env_id=env, policy=policy, kind="baseline", episodes=2, seed=0, rms_error_deg=rms, version="0.1.0",
             created_at="2026-12-12T00:00:00+00:00")
    return r


def test_columns_are_designs_in_order():
    assert list(lb.COLUMNS) == DESIGN_COLUMNS
    header = lb.to_csv([_row()]).splitlines()[0].split(",")
    assert header[: len(DESIGN_COLUMNS)] == DESIGN_COLUMNS


def test_rerun_replaces_rows_and_keeps_others(tmp_path):
    path = str(tmp_path / "lb.csv")
    lb.update(path, [_row(policy="pd", rms=1.0), _row(policy="hinf", rms=2.0)])
    lb.update(path, [_row(policy="pd", rms=3.0), _row(env="robustarms/SCARA-v0", policy="pd")])
    rows = lb.read(path)
    assert [(r["env_id"], r["policy"]) for r in rows] == [("robustarms/UArmII-AAA-v0", "hinf"),
                                                          ("robustarms/UArmII-AAA-v0", "pd"), ("robustarms/SCARA-v0", "pd")]
    assert float(rows[1]["rms_error_deg"]) == 3.0 and float(rows[0]["rms_error_deg"]) == 2.0


def test_interrupted_write_leaves_the_old_file_intact(tmp_path, monkeypatch):
    path = str(tmp_path / "lb.csv")
    lb.update(path, [_row(rms=1.0)])
    before = open(path).read()

    def crash(src, dst):
        raise KeyboardInterrupt  # killed between writing the temporary file and the rename

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(KeyboardInterrupt):
        lb.update(path, [_row(rms=9.0)])
    assert open(path).read() == before
    assert os.listdir(tmp_path) == ["lb.csv"]  # no temporary file left behind


@pytest.mark.parametrize("content, message", [
    ("", "empty file"),
    ("env_id,policy,score\nx,y,1\n", "malformed leaderboard header"),
    (",".join(DESIGN_COLUMNS) + "\n" + "a,b\n", "line 2 has 2 fields"),
])
def test_malformed_file_is_refused_and_not_overwritten(tmp_path, content, message):
    path = tmp_path / "lb.csv"
    path.write_text(content)
    with pytest.raises(lb.LeaderboardError, match=message):
        lb.update(str(path), [_row()])
    assert path.read_text() == content


def test_duplicate_rows_are_refused(tmp_path):
    path = tmp_path / "lb.csv"
    text = lb.to_csv([_row()])
    path.write_text(text + text.splitlines()[1] + "\n")
    with pytest.raises(lb.LeaderboardError, match="repeats the row"):
        lb.read(str(path))


def test_bad_rows_are_refused():
    bad = _row()
    del bad["l2_gain"]
    with pytest.raises(ValueError, match=r"lacks the columns \['l2_gain'\]"):
        lb.merge([], [bad])
    with pytest.raises(ValueError, match="kind must be one of"):
        lb.merge([], [{**_row(), "kind": "magic"}])


def test_markdown_and_csv_round_trip(tmp_path):
    path, md = str(tmp_path / "lb.csv"), str(tmp_path / "lb.md")
    lb.update(path, [_row(rms=1.25)], markdown=md)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["rms_error_deg"] == "1.25"
    table = open(md).read().splitlines()
    assert table[0].startswith("| env_id | policy |") and "UArmII-AAA-v0 | pd | baseline | – | – | 1.25 |" in table[2]


def test_files_with_the_old_pulse_column_name_are_read_and_rewritten_under_the_new(tmp_path):
    path = tmp_path / "lb.csv"
    old_header = [c if c != "robustness_torque_pulses" else "robustness_perturbation" for c in lb.COLUMNS]
    row = _row()
    row["robustness_torque_pulses"] = 0.25
    path.write_text(",".join(old_header) + "\n" + ",".join(lb._fmt(row[c]) for c in lb.COLUMNS) + "\n")
    rows = lb.read(str(path))
    assert rows[0]["robustness_torque_pulses"] == "0.25" and "robustness_perturbation" not in rows[0]
    lb.update(str(path), [_row(policy="hinf")])
    header = path.read_text().splitlines()[0].split(",")
    assert header == list(lb.WRITTEN) and "0.25" in path.read_text().splitlines()[2]


def test_concurrent_writers_lose_no_row(tmp_path):
    """Two processes merging 30 rows each into one file: all 60 survive (read–merge–replace is locked)."""
    import multiprocessing

    path = str(tmp_path / "lb.csv")
    ctx = multiprocessing.get_context("spawn")
    procs = [ctx.Process(target=_write_many, args=(path, tag)) for tag in ("a", "b")]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
    assert all(p.exitcode == 0 for p in procs)
    assert len(lb.read(path)) == 60


def _write_many(path, tag):
    for i in range(30):
        lb.update(path, [_row(policy=f"{tag}{i}")])


def test_files_without_the_error_column_read_it_as_nan(tmp_path):
    path = tmp_path / "lb.csv"
    old = [c for c in lb.COLUMNS if c != "robustness_error_deg"]
    row = _row()
    path.write_text(",".join(old) + "\n" + ",".join(lb._fmt(row[c]) for c in old) + "\n")
    rows = lb.read(str(path))
    assert rows[0]["robustness_error_deg"] == "nan" and rows[0]["policy"] == "pd"


def test_the_ray_backend_writes_the_local_backends_rows(tmp_path):
    pytest.importorskip("ray")
    from robustarms.eval.leaderboard import run_leaderboard

    kw = dict(envs=["robustarms/UArmII-AAA-v1"], policies=["pd", "hinf"], episodes=1, repetitions=1, population=2,
              iterations=1, progress=False)
    local = run_leaderboard(str(tmp_path / "local.csv"), workers=1, **kw)["rows"]
    remote = run_leaderboard(str(tmp_path / "ray.csv"), workers=2, backend="ray", **kw)["rows"]
    strip = lambda rows: [{k: v for k, v in r.items() if k != "created_at"} for r in rows]  # noqa: E731
    assert strip(local) == strip(remote) and len(local) == 2


def test_unknown_backend_is_refused_before_any_work(tmp_path):
    from robustarms.eval.leaderboard import run_leaderboard

    with pytest.raises(ValueError, match="unknown backend 'dask'; valid: local, ray"):
        run_leaderboard(str(tmp_path / "lb.csv"), backend="dask")
    assert not (tmp_path / "lb.csv").exists()


def test_extra_columns_are_kept_and_a_replaced_row_is_replaced_whole(tmp_path):
    """A user's own column after the documented ones survives every update; a replaced row takes the new
    row's values in every column (no cell of the old row lingers, the extra one included)."""
    path = tmp_path / "lb.csv"
    old = [dict(_row(policy="pd", rms=1.0), notes="tuned by hand"), dict(_row(policy="hinf", rms=2.0), notes="paper")]
    path.write_text(lb.to_csv(old))
    new = _row(policy="pd", rms=9.0)
    new["l2_gain"] = 7.0
    lb.update(str(path), [new])
    rows = {r["policy"]: r for r in lb.read(str(path))}
    header = path.read_text().splitlines()[0].split(",")
    assert header[-1] == "notes" and header[: len(lb.COLUMNS)] == list(lb.COLUMNS)
    assert rows["hinf"]["notes"] == "paper" and rows["hinf"]["rms_error_deg"] == "2"
    assert rows["pd"]["rms_error_deg"] == "9" and rows["pd"]["l2_gain"] == "7" and rows["pd"]["notes"] == ""


def test_readme_table_goes_between_the_markers_and_nothing_else_changes(tmp_path):
    from robustarms.eval.leaderboard import README_BEGIN, README_END, write_readme_table

    readme = tmp_path / "README.md"
    head, tail = "# Title\n\nbefore ✓\n", "\nafter\n## More\n"
    readme.write_text(f"{head}{README_BEGIN}\nold table\n{README_END}{tail}")
    write_readme_table(str(readme), "| a |\n|---|\n| 1 |\n")
    write_readme_table(str(readme), "| b |\n|---|\n| 2 |\n")  # a second run replaces, never appends
    assert readme.read_text() == f"{head}{README_BEGIN}\n| b |\n|---|\n| 2 |\n{README_END}{tail}"


def test_a_readme_without_markers_is_refused_before_any_pair_runs(tmp_path):
    from robustarms.eval.leaderboard import run_leaderboard

    readme = tmp_path / "README.md"
    readme.write_text("# no markers here\n")
    with pytest.raises(ValueError, match="no <!-- leaderboard:begin --> … <!-- leaderboard:end --> markers|no .* markers"):
        run_leaderboard(str(tmp_path / "lb.csv"), envs=["robustarms/UArmII-AAA-v1"], policies=["pd"], readme=str(readme))
    assert not (tmp_path / "lb.csv").exists() and readme.read_text() == "# no markers here\n"


@pytest.mark.parametrize("envs, policies, whole", [(None, None, True), (["robustarms/SCARA-v1"], None, False),
                                                   (None, ["pd"], False)])
def test_the_meta_file_is_written_only_for_a_whole_run(tmp_path, monkeypatch, envs, policies, whole):
    """The meta file says how long the whole leaderboard takes, so a partial run must not write it
    (the pairs themselves are stubbed: what is tested is the bookkeeping)."""
    import json

    from robustarms.eval import leaderboard

    def fake_jobs(fn, todo, backend, workers, address):
        for env_id, policy, _ in todo:
            yield dict(_row(env=env_id, policy=policy), kind="baseline")

    monkeypatch.setattr(leaderboard, "run_jobs", fake_jobs)
    out = tmp_path / "lb.csv"
    res = leaderboard.run_leaderboard(str(out), envs=envs, policies=policies, progress=False)
    meta = tmp_path / "lb.csv.meta.json"
    assert meta.exists() == whole
    if whole:
        m = json.loads(meta.read_text())
        assert m["pairs"] == res["pairs"] == len(lb.read(str(out))) and m["wall_s"] >= 0


def _learned(n_seeds, preview, policy="ppo"):
    return {**_row(policy=policy), "kind": "rl", "n_seeds": n_seeds, "preview": preview}


def test_a_learned_row_needs_five_seeds_unless_it_is_a_single_seed_preview(tmp_path):
    path = str(tmp_path / "lb.csv")
    with pytest.raises(ValueError, match=r"'ppo' \(rl\) has n_seeds 1: a learned row is a recipe over >= 5"):
        lb.update(path, [_learned(1, 0)])
    assert not os.path.exists(path)  # nothing written
    with pytest.raises(ValueError, match="n_seeds 4"):
        lb.update(path, [_learned(4, 0)])
    rows = lb.update(path, [_learned(1, 1, "ppo"), _learned(5, 0, "sac"), _row()])
    assert [(r["policy"], r["n_seeds"], r["preview"]) for r in rows] == [("pd", "0", "0"), ("ppo", 1, 1), ("sac", 5, 0)]


def test_a_file_holding_a_learned_single_seed_row_not_marked_preview_is_refused(tmp_path):
    path = tmp_path / "lb.csv"
    text = lb.to_csv([{**_learned(5, 0), "n_seeds": 1}])   # written past merge, which would refuse it
    path.write_text(text)
    with pytest.raises(lb.LeaderboardError, match="line 2: the learned row 'ppo' .* n_seeds 1"):
        lb.read(str(path))


def test_an_older_file_s_learned_rows_read_as_single_seed_previews_and_its_laws_as_untrained(tmp_path):
    path = tmp_path / "lb.csv"
    rows = [_learned(1, 1), _row()]
    path.write_text(",".join(lb.COLUMNS) + "\n" + "".join(",".join(lb._fmt(r[c]) for c in lb.COLUMNS) + "\n" for r in rows))
    got = {r["policy"]: r for r in lb.read(str(path))}
    assert (got["ppo"]["n_seeds"], got["ppo"]["preview"], got["pd"]["n_seeds"]) == ("1", "1", "0")
    assert got["pd"]["rms_error_deg_lo"] == "nan" and got["ppo"]["rms_error_deg_seed_max"] == "nan"
    # the file before the per-seed spread (its header ends at preview) reads too, the spread as NaN
    before = [c for c in lb.WRITTEN if c not in lb.SPREAD_COLUMNS]
    path.write_text(",".join(before) + "\n" + ",".join(lb._fmt(lb.complete(_learned(5, 0))[c]) for c in before) + "\n")
    assert lb.read(str(path))[0]["rms_error_deg_seed_min"] == "nan"


def test_the_markdown_shows_each_number_with_its_interval():
    row = {**_row(rms=0.145), "rms_error_deg_lo": 0.12, "rms_error_deg_hi": 0.17}
    assert lb.md_cell(row, "rms_error_deg") == "0.145 [0.12, 0.17]"
    assert lb.md_cell(row, "max_error_deg") == "0.5"  # no interval: the number alone
    assert lb.md_cell(_learned(1, 1), "seeds") == "1 (preview)" and lb.md_cell(_learned(5, 0), "seeds") == "5"
    assert lb.md_cell(_row(), "seeds") == "–"
    # a seed or an episode count is an integer in full (the test range starts at 2000000, which .3g shows as 2e+06)
    assert lb.md_cell({**row, "seed": "2000000", "episodes": 30.0}, "seed") == "2000000"
    assert lb.md_cell({**row, "episodes": 30.0}, "episodes") == "30" and lb.md_cell({"seed": ""}, "seed") == "–"
    spread = {**_learned(5, 0), "rms_error_deg_seed_min": 0.389436, "rms_error_deg_seed_max": 8.86531}
    assert lb.md_cell(spread, lb.SEED_RANGE) == "0.389–8.87" and lb.md_cell(_row(), lb.SEED_RANGE) == "–"


def test_the_leaderboard_refuses_seeds_outside_the_test_range_before_any_work(tmp_path):
    from robustarms.eval.leaderboard import run_leaderboard

    with pytest.raises(ValueError, match=r"the leaderboard uses seeds 0 … 2007, outside the test range \[2000000, 3000000\)"):
        run_leaderboard(str(tmp_path / "lb.csv"), seed=0, progress=False)
    # the worst-case search's seeds (seed + 1000·it + i) reach 2007 past the first: they too must stay inside
    with pytest.raises(ValueError, match="uses seeds 2998000 … 3000007"):
        run_leaderboard(str(tmp_path / "lb.csv"), seed=2_998_000, episodes=30, progress=False)
    assert not os.listdir(tmp_path)
