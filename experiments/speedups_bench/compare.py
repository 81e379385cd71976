"""The training bench (``train_steps_per_s``) with train/speedups.py's speed-ups and without, in one run.

    python experiments/speedups_bench/compare.py [--repeats 5] [--out compare.json]

Until 2026-12-24 the bench built its SB3 models without the speed-ups ``robustarms train`` applies, so
docs/speed.md's training row timed SB3's plain path. This times each of the bench's measurements both ways, interleaved
(``plain`` replaces ``apply_all`` by a no-op; the order flips each repeat), and reports medians, so the two are
compared as ratios within one run on a noisy machine.
"""

import argparse
import json
import statistics

import robustarms.train.bench as B
import robustarms.train.speedups as S


def rate(algo: str, kind: str, fast: bool) -> float:
    """``train_rate`` of the bench's full size, with the speed-ups (``fast``) or with ``apply_all`` a no-op."""
    original = S.apply_all
    if not fast:
        S.apply_all = lambda model, venv: None
    try:
        return B.train_rate(algo, kind, B.bench_steps(algo))
    finally:
        S.apply_all = original


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeats", type=int, default=5, help="measurements of each arm (>= 1; the medians are over them)")
    p.add_argument("--out", default=None)
    a = p.parse_args(argv)
    if a.repeats < 1:
        p.error(f"--repeats must be >= 1, found {a.repeats}")
    runs = {arm: {algo: {kind: [] for kind in B.LAYOUTS[algo]} for algo in B.LAYOUTS} for arm in ("plain", "fast")}
    for i in range(a.repeats):  # interleaved per measurement, the order flipped each repeat: drift hits both arms
        for algo in B.LAYOUTS:
            for kind in B.LAYOUTS[algo]:
                for arm in (("plain", "fast") if i % 2 == 0 else ("fast", "plain")):
                    runs[arm][algo][kind].append(rate(algo, kind, arm == "fast"))
    median = {arm: {algo: {kind: statistics.median(v) for kind, v in by.items()} for algo, by in rs.items()}
              for arm, rs in runs.items()}
    for algo in B.LAYOUTS:
        f, q = median["fast"][algo], median["plain"][algo]
        print(f"{algo}: dummy {q['dummy']:.0f} -> {f['dummy']:.0f} ({f['dummy'] / q['dummy']:.2f}x), "
              f"batched {q['batched']:.0f} -> {f['batched']:.0f} ({f['batched'] / q['batched']:.2f}x); "
              f"batched/dummy {q['batched'] / q['dummy']:.2f} plain, {f['batched'] / f['dummy']:.2f} with the speed-ups")
    if a.out:
        with open(a.out, "w", encoding="utf-8") as fh:
            json.dump({"median": median, "runs": runs, "repeats": a.repeats}, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
