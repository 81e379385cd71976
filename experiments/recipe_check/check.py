"""Does a new seed of a shipped recipe land inside its leaderboard row's 95 % interval? (issue 34)

    python experiments/recipe_check/check.py ENV_ID NAME RUN [RUN ...] --out results.csv

Each RUN (a finished run folder of the recipe's command with another --seed) is scored with the
leaderboard's settings on the test seeds, and each headline number is compared with the row of NAME on
ENV_ID in leaderboard.csv: inside its [lo, hi] or not. Writes one row per (run, number).

The row's interval is the uncertainty of the IQM over the recipe's seeds, not a range for one new seed.
Beside it each number is compared with the recipe's own seeds' range (their min and max in seeds.csv):
for exchangeable draws a new seed lands inside the range of 5 with probability 4/6, a distribution-free
prediction interval at that level (a 95 % one needs 39 seeds). `--values CSV` reuses the values of an
earlier output instead of scoring again.
"""

import argparse
import csv
import math
import sys
from pathlib import Path

from robustarms.eval import results
from robustarms.eval.evaluate import evaluate
from robustarms.eval.intervals import INTERVAL_METRICS
from robustarms.eval.recipes import SETTINGS, check_runs, read_recipe, recipe_folder


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("env_id")
    p.add_argument("name")
    p.add_argument("runs", nargs="+")
    p.add_argument("--leaderboard", default="leaderboard.csv")
    p.add_argument("--out", required=True)
    p.add_argument("--values", help="an earlier output of this script: its values, not a new scoring")
    a = p.parse_args(argv)
    row = next(r for r in results.read(a.leaderboard) if r["env_id"] == a.env_id and r["policy"] == a.name)
    if int(row["n_seeds"]) < 5:
        raise SystemExit(f"{a.name} on {a.env_id} is not a recipe (n_seeds {row['n_seeds']})")
    record = read_recipe(a.env_id, a.name)
    shipped = [recipe_folder(a.env_id, a.name) / "seeds" / f"seed{s}" for s in record["seeds"]]
    check_runs(a.env_id, shipped + [Path(r) for r in a.runs])  # the recipe's configuration, seeds it has not
    settings = {"episodes": int(row["episodes"]), "seed": int(row["seed"]), "population": 8, "iterations": 3, "repetitions": 2}
    assert set(settings) == set(SETTINGS)
    earlier = read_values(a.values, a.runs) if a.values else {}
    own = list(csv.DictReader(open(recipe_folder(a.env_id, a.name) / "seeds.csv")))
    ranges = {m: (min(float(o[m]) for o in own), max(float(o[m]) for o in own)) for m in INTERVAL_METRICS}
    out = []
    for run in a.runs:
        if a.values:
            r = earlier[Path(run).name]
        else:
            r = evaluate(a.env_id, str(Path(run) / "model.zip"), progress=False, **settings)
        for m in INTERVAL_METRICS:
            lo, hi, v = float(row[f"{m}_lo"]), float(row[f"{m}_hi"]), float(r[m])
            smin, smax = ranges[m]
            out.append({"run": run, "metric": m, "value": v, "row": float(row[m]), "lo": lo, "hi": hi,
                        "inside": within(v, lo, hi), "seed_min": smin, "seed_max": smax,
                        "in_seed_range": within(v, smin, smax)})
        print(run, {o["metric"]: o["inside"] for o in out if o["run"] == run}, flush=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]))
        w.writeheader()
        w.writerows(out)
    for m in INTERVAL_METRICS:
        hits = [o["inside"] for o in out if o["metric"] == m and o["inside"]]
        spread = [o["in_seed_range"] for o in out if o["metric"] == m and o["in_seed_range"]]
        print(f"{m}: {hits.count('True')} of {len(hits)} inside the row's interval, "
              f"{spread.count('True')} of {len(spread)} inside the recipe's seed range")
    return 0


def within(v: float, lo: float, hi: float) -> str:
    """'True'/'False', or '' where there is no bound; the CSVs round to 6 significant digits: compare within that."""
    if math.isnan(lo) or math.isnan(hi):
        return ""
    return str(lo - 1e-6 * abs(lo) <= v <= hi + 1e-6 * abs(hi))


def read_values(path: str, runs: list) -> dict:
    """{run folder's name: {metric: value}} from an earlier output (by name: the runs may have moved since)."""
    values: dict = {}
    for o in csv.DictReader(open(path)):
        values.setdefault(Path(o["run"]).name, {})[o["metric"]] = float(o["value"])
    missing = [r for r in runs if Path(r).name not in values]
    if missing:
        raise SystemExit(f"--values {path} has no values for {missing}; it has {sorted(values)}")
    return values


if __name__ == "__main__":
    sys.exit(main())
