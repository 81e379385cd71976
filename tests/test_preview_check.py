"""experiments/preview_check/: previews.csv is the leaderboard's recipes as they are now, and the counts docs/seeds.md
and the README keep by hand about it (how often a single-seed preview flattered its recipe) are its counts.

After a recipe ships: `python experiments/preview_check/previews.py` (it prints the table rows and counts), then
edit docs/seeds.md's table and sentences and the README preamble to match; docs/training.md and the README's
sentence above the findings table say which agents are still previews."""

import csv
import functools
import importlib.util
import json
import re
from pathlib import Path

import pytest

from robustarms.eval.recipes import RECIPE

ROOT = Path(__file__).parents[1]
CSV = ROOT / "experiments" / "preview_check" / "previews.csv"
WORDS = "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen".split()


@functools.cache
def _previews():
    spec = importlib.util.spec_from_file_location("previews", ROOT / "experiments" / "preview_check" / "previews.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _rows():
    return list(csv.DictReader(CSV.open(encoding="utf-8")))


def _flat(path: Path) -> str:
    return " ".join(path.read_text(encoding="utf-8").split())


def test_the_flattery_count_and_its_tail_are_the_binomial_of_a_hand_case():
    previews = _previews()
    # four previews: seeds below each 0, 1, 3, 5 -> two flattered (0 or 1 below) of four
    rows = [{"rms_error_deg_seeds_below_preview": k} for k in (0, 1, 3, 5)]
    k, tail = previews.flattered(rows)
    p = 1 / 3   # 2 of the 6 equally likely bins
    assert k == 2 and tail == pytest.approx(6 * p**2 * (1 - p) ** 2 + 4 * p**3 * (1 - p) + p**4)


def test_the_comparison_is_of_the_leaderboards_recipes_as_they_are_now():
    board = {(r["env_id"], r["policy"]): r for r in csv.DictReader((ROOT / "leaderboard.csv").open(encoding="utf-8"))}
    for r in _rows():
        now = board.get((r["env_id"], r["policy"]))
        assert now is not None and now["n_seeds"] and int(float(now["n_seeds"])) >= 5, (r["env_id"], r["policy"])
        for mine, theirs in (("rms_error_deg_recipe", "rms_error_deg"), ("rms_error_deg_lo", "rms_error_deg_lo"),
                             ("rms_error_deg_hi", "rms_error_deg_hi")):   # stale: rerun previews.py after a ship
            assert float(r[mine]) == pytest.approx(float(now[theirs]), rel=1e-4), (r["env_id"], r["policy"], theirs)


def test_docs_seeds_md_keeps_the_counts_of_previews_csv():
    previews, rows, doc = _previews(), _rows(), _flat(ROOT / "docs" / "seeds.md")
    for line in previews.markdown_rows(rows):
        assert line in doc, f"docs/seeds.md lacks the table row {line!r}"
    same = sum(int(r["same_config"]) for r in rows)
    assert f"Of {len(rows)} such recipes, {same} have the preview's configuration" in doc
    plain, residual = previews.groups(rows).values()
    k, tail = previews.flattered(plain)
    assert (f"better than at least four of their recipe's five seeds in {k} of {len(plain)} (1/3 expected; "
            f"a binomial tail of {tail:.3f} for {k} or more)") in doc
    k, tail = previews.flattered(residual)
    assert f"({k} of {len(residual)} in the two lowest bins, tail {tail:.2f})" in doc


def test_the_readme_preamble_keeps_the_plain_previews_count():
    previews = _previews()
    plain = previews.groups(_rows())["plain ppo / sac"]
    k, _ = previews.flattered(plain)
    said = re.search(r"of the (\w+) plain PPO/SAC previews since replaced by recipes of their configuration, (\w+) had "
                     r"a lower test RMS than four or five", _flat(ROOT / "README.md"))
    assert said and said.groups() == (WORDS[len(plain)], WORDS[k])


def test_docs_seeds_md_keeps_the_measured_wall_of_the_recipes_that_replaced_a_preview():
    rows, doc = _rows(), _flat(ROOT / "docs" / "seeds.md")
    hours = sum(sum(json.loads((ROOT / "models" / r["env_id"].split("/")[1] / r["policy"] / RECIPE).read_text(
        encoding="utf-8"))["train_wall_s"].values()) for r in rows) / 3600
    said = re.search(r"over the (\d+) recipes that replaced a preview, .*?; ([\d.]+) h measured against", doc)
    assert said and int(said[1]) == len(rows) and float(said[2]) == pytest.approx(hours, abs=0.05)


def _still_previews() -> tuple[int, list[str]]:
    """How many learned agents are shipped, and which of them are still single-seed previews ('AAP-v1 sac')."""
    shipped = sorted(p.parent for p in (ROOT / "models").glob("*/*/train.json"))
    return len(shipped), [f"{p.parent.name.removeprefix('UArmII-')} {p.name}" for p in shipped
                          if not (p / RECIPE).is_file()]


def test_the_hand_kept_lines_about_the_remaining_previews_name_the_shipped_ones():
    # these lines are prose, so a ship leaves them stale unless they are edited: after the last preview is
    # replaced, docs/training.md says all are, and the README stops pointing at a preview column it no longer has
    n, left = _still_previews()
    training, readme = _flat(ROOT / "docs" / "training.md"), _flat(ROOT / "README.md")
    if left:
        assert f"{n - len(left)} of the {n} are replaced, {', '.join(left)} " in training
        assert "the last shows the best single-seed preview for reference" in readme
    else:
        assert f"all {n} are replaced" in training
        assert "best single-seed preview (not ranked)" not in readme
        assert "the last shows the best single-seed preview" not in readme
