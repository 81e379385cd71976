"""The leaderboard's figures (eval/result_figures.py): the profile's runs are RMS relative to PD's."""

import pytest

from robustarms.eval import results as lb
from robustarms.eval.result_figures import figures, forest_marks, profile_runs

AAA, PAP = "robustarms/UArmII-AAA-v1", "robustarms/UArmII-PAP-v1"


def _row(env, policy, kind, rms):
    r = {c: 0.5 for c in lb.COLUMNS}
    r.update(env_id=env, policy=policy, kind=kind, episodes=30, seed=2_000_000, rms_error_deg=rms, version="0.1.0",
             created_at="2026-12-20T00:00:00+00:00", rms_error_deg_lo=rms * 0.9, rms_error_deg_hi=rms * 1.1,
             n_seeds=1 if kind == "rl" else 0, preview=1 if kind == "rl" else 0)
    return r


def test_the_profile_scores_each_run_relative_to_pd_on_its_id(tmp_path, monkeypatch):
    monkeypatch.setenv("ROBUSTARMS_MODELS", str(tmp_path / "none"))  # no recipes: one run per row
    rows = [_row(AAA, "pd", "baseline", 2.0), _row(AAA, "pid", "baseline", 0.1), _row(PAP, "pd", "baseline", 4.0),
            _row(PAP, "pid", "baseline", 0.4), _row(PAP, "ppo", "rl", 1.0)]
    runs = profile_runs(rows)
    assert runs["pd"] == [1.0, 1.0] and runs["pid"] == pytest.approx([0.05, 0.1]) and runs["ppo"] == [0.25]
    path = tmp_path / "lb.csv"
    lb.update(str(path), rows)
    written = figures(str(path), str(tmp_path / "figs"))
    assert [p.split("/")[-1] for p in written] == ["forest.png", "profile.png"]
    assert all((tmp_path / "figs" / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in ("forest.png", "profile.png"))


def test_figures_refuse_a_leaderboard_without_current_ids(tmp_path):
    path = tmp_path / "lb.csv"
    lb.update(str(path), [_row("robustarms/UArmII-AAA-v0", "pd", "baseline", 1.0)])
    with pytest.raises(ValueError, match="no rows of the current ids"):
        figures(str(path), str(tmp_path / "figs"))


def test_the_forest_draws_a_recipe_s_seed_range_apart_from_its_interval():
    recipe = {**_row(AAA, "ppo", "rl", 0.359), "rms_error_deg_lo": 0.266, "rms_error_deg_hi": 0.429,
              "rms_error_deg_seed_min": 0.233, "rms_error_deg_seed_max": 0.456, "n_seeds": 5, "preview": 0}
    assert forest_marks(recipe, "rms_error_deg") == {"value": 0.359, "interval": (0.266, 0.429), "seeds": (0.233, 0.456)}
    law = lb.complete(_row(AAA, "pd", "baseline", 2.0))   # the spread columns at their NaN default
    assert forest_marks(law, "rms_error_deg")["seeds"] is None and forest_marks(law, "rms_error_deg")["interval"] == (1.8, 2.2)
