"""The README's findings (eval/findings.py): a side is named better only when the intervals separate."""

from robustarms.eval import findings

AAA = "robustarms/UArmII-AAA-v1"


def _row(policy, kind, rms, lo, hi, n_seeds=0, preview=0):
    return {"env_id": AAA, "policy": policy, "kind": kind, "rms_error_deg": rms, "rms_error_deg_lo": lo,
            "rms_error_deg_hi": hi, "n_seeds": n_seeds, "preview": preview}


def _rms_verdict(rows):
    return next(f for f in findings.findings(rows) if f["env_id"] == AAA and f["column"] == "rms_error_deg")


def test_separate_intervals_name_the_better_side_and_overlapping_ones_do_not():
    pid = _row("pid", "baseline", 0.02, 0.018, 0.022)
    assert _rms_verdict([pid, _row("residual-ppo", "residual", 0.07, 0.05, 0.09, 5)])["verdict"] == "classical"
    assert _rms_verdict([pid, _row("residual-ppo", "residual", 0.01, 0.008, 0.012, 5)])["verdict"] == "learned"
    assert _rms_verdict([pid, _row("residual-ppo", "residual", 0.03, 0.021, 0.04, 5)])["verdict"] == "overlap"


def test_the_best_of_each_side_is_compared_and_a_preview_is_never_ranked():
    rows = [_row("pd", "baseline", 1.0, 0.9, 1.1), _row("pid", "baseline", 0.02, 0.018, 0.022),
            _row("ppo", "rl", 0.001, 0.0009, 0.0011, 1, 1), _row("sac", "rl", 0.5, 0.4, 0.6, 5)]
    f = _rms_verdict(rows)
    assert f["classical"]["policy"] == "pid" and f["learned"]["policy"] == "sac" and f["verdict"] == "classical"
    assert _rms_verdict(rows[:3])["verdict"] == "no recipe yet"  # only the (far better) preview: no ranking
    table = findings.to_markdown(rows)
    assert ("| UArmII-AAA-v1 | RMS error (°) | `pid`: 0.02 [0.018, 0.022] | `sac`, 5 seeds: 0.5 [0.4, 0.6] | classical "
            "| `ppo`, 1 seed: 0.001 [0.0009, 0.0011] |") in table
    # without a preview the table has no preview column: it would be dashes on every line
    lines = findings.to_markdown([rows[1], rows[3]]).splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("| id |"))
    assert lines[header] == ("| id | number | best classical row | best learned recipe | better (95 % intervals apart) |")
    assert lines[header + 1] == "|---|---|---|---|---|"
    assert ("| UArmII-AAA-v1 | RMS error (°) | `pid`: 0.02 [0.018, 0.022] | `sac`, 5 seeds: 0.5 [0.4, 0.6] | classical |"
            in lines)


def test_a_number_without_an_interval_counts_as_its_point():
    pid = {**_row("pid", "baseline", 0.02, "nan", "nan")}
    assert _rms_verdict([pid, _row("r", "residual", 0.07, 0.05, 0.09, 5)])["verdict"] == "classical"
    assert _rms_verdict([pid, _row("r", "residual", 0.07, 0.01, 0.09, 5)])["verdict"] == "overlap"


def test_the_summary_counts_what_the_table_says():
    rows = [_row("pid", "baseline", 0.02, 0.018, 0.022), _row("ppo", "rl", 0.001, 0.0009, 0.0011, 1, 1),
            _row("sac", "rl", 0.5, 0.4, 0.6, 5)]
    text = findings.summary(rows)
    assert "The v1 rows: 3, of which 2 learned (1 recipe of >= 5 training seeds, 1 single-seed preview)" in text
    assert "Ids with a learned recipe: UArmII-AAA-v1." in text
    # only RMS has numbers in these rows: the other four numbers have no row on either side
    assert "Of their 1 (id, number) comparisons the best classical row is better with the intervals apart in 1" in text
    assert "RMS error (°): 1 classical, 0 learned, 0 overlap" in text
    assert findings.to_markdown(rows).startswith(text)
    no_preview = findings.summary([r for r in rows if r["policy"] != "ppo"])
    assert "The v1 rows: 2, of which 1 learned (every one a recipe of >= 5 training seeds)." in no_preview


def test_the_readme_headline_holds_on_the_committed_leaderboard():
    """README's headline — on every UArm II id with a learned recipe but PPA a classical law's RMS interval
    is clear of (below) the recipe's, on PPA they overlap — checked against leaderboard.csv, so a new
    recipe that moves a verdict fails here until the sentence is rewritten."""
    from pathlib import Path

    from robustarms.eval import results

    root = Path(__file__).resolve().parents[1]
    assert "**Headline.** On every UArm II id with a learned recipe but PPA, a classical law" in (root / "README.md").read_text()
    rows = results.read(str(root / "leaderboard.csv"))
    rms = [f for f in findings.findings(rows) if f["column"] == "rms_error_deg" and "UArmII" in f["env_id"]
           and f["learned"] is not None]
    verdicts = {f["env_id"]: f["verdict"] for f in rms}
    assert len(rms) >= 4 and verdicts.pop("robustarms/UArmII-PPA-v1") == "overlap", verdicts
    assert all(v == "classical" for v in verdicts.values()), verdicts
    won = [(f["env_id"], f["column"]) for f in findings.findings(rows) if f["verdict"] == "learned"]
    assert won == [("robustarms/UArmII-AAP-v1", "l2_gain_worst")], won  # "the one number a learned recipe wins"
