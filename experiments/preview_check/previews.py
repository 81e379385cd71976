"""How far a single-seed preview was from the recipe that replaced it (issue 34).

For every shipped recipe, the last committed leaderboard row of the same (id, agent) that was a
single-seed preview scored with the recipe's settings (test seeds from 2 000 000, 30 episodes), beside
the recipe's row (IQM over seeds, 95 % interval) and its five seeds' own numbers (``seeds.csv``), and
where the preview falls among them, and whether the preview's configuration is the recipe's (the seed
aside). If the preview were one more draw of the recipe, the number of recipe seeds below it would be
0, 1, …, 5 with probability 1/6 each. Reads git history; scores nothing.

    python experiments/preview_check/previews.py [--out experiments/preview_check/previews.csv]
"""

from __future__ import annotations

import argparse
import csv
import io
import subprocess
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
NUMBERS = ("rms_error_deg", "final_error_deg", "success_rate", "l2_gain_worst")


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True, text=True).stdout


def _rows(text: str) -> dict:
    return {(r["env_id"], r["policy"]): r for r in csv.DictReader(io.StringIO(text))}


def last_previews(keys: set) -> dict:
    """The newest committed row of each key that was a preview at the recipe's settings."""
    found = {}
    for commit in _git("log", "--format=%h", "--", "leaderboard.csv").split():
        rows = _rows(_git("show", f"{commit}:leaderboard.csv"))
        for key in keys - set(found):
            r = rows.get(key)
            if r and r.get("preview") == "1" and r.get("seed") == "2000000" and r.get("episodes") == "30":
                found[key] = {**r, "commit": commit}
        if found.keys() == keys:
            break
    return found


def _same_config(env: str, name: str, commit: str) -> bool:
    from robustarms.train.sweep import _differences  # the rule `recipe ship` and `sweep` compare runs by

    preview = yaml.safe_load(_git("show", f"{commit}:models/{env.split('/')[1]}/{name}/config.yml"))
    seed0 = yaml.safe_load((ROOT / "models" / env.split("/")[1] / name / "seeds" / "seed0" / "config.yml").read_text())
    return _differences({**preview, "seed": 0}, {**seed0, "seed": 0}) == []


def _summary(out: list[dict], label: str) -> str:
    below = [r["rms_error_deg_seeds_below_preview"] for r in out]
    return (f"{label}: {len(out)}; RMS inside the recipe's interval {sum(r['rms_error_deg_preview_in_interval'] for r in out)}; "
            f"recipe seeds below the preview 0..5: {[below.count(k) for k in range(6)]}")


def groups(rows: list[dict]) -> dict[str, list[dict]]:
    """The previews with their recipe's configuration, split as docs/seeds.md's table splits them."""
    same = [r for r in rows if int(r["same_config"])]
    return {"plain ppo / sac": [r for r in same if r["policy"] in ("ppo", "sac")],
            "residual": [r for r in same if r["policy"] not in ("ppo", "sac")]}


def flattered(rows: list[dict]) -> tuple[int, float]:
    """How many previews had a lower test RMS than four or five of their recipe's five seeds, and the binomial
    tail of that many or more were each preview one more draw (probability 2/6 per preview)."""
    from scipy.stats import binom

    k = sum(int(r["rms_error_deg_seeds_below_preview"]) <= 1 for r in rows)
    return k, float(binom.sf(k - 1, len(rows), 1 / 3))


def markdown_rows(rows: list[dict]) -> list[str]:
    """docs/seeds.md's table rows: per group the previews per bin of recipe seeds below them, and how many
    previews' RMS lies inside the recipe's interval."""
    lines = []
    for label, group in groups(rows).items():
        below = [int(r["rms_error_deg_seeds_below_preview"]) for r in group]
        inside = sum(int(r["rms_error_deg_preview_in_interval"]) for r in group)
        lines.append(f"| {label} ({len(group)}) | " + " | ".join(str(below.count(k)) for k in range(6))
                     + f" | {inside} of {len(group)} |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "experiments" / "preview_check" / "previews.csv"))
    args = ap.parse_args()
    now = _rows((ROOT / "leaderboard.csv").read_text())
    recipes = {k: r for k, r in now.items() if r.get("n_seeds") not in ("", None) and int(float(r["n_seeds"])) >= 5}
    previews = last_previews(set(recipes))
    out = []
    for key in sorted(previews):
        env, name = key
        seeds = list(csv.DictReader(open(ROOT / "models" / env.split("/")[1] / name / "seeds.csv")))
        row = {"env_id": env, "policy": name, "preview_commit": previews[key]["commit"],
               "same_config": int(_same_config(env, name, previews[key]["commit"]))}
        for m in NUMBERS:
            vals = sorted(float(s[m]) for s in seeds)
            p = float(previews[key][m])
            lo, hi = (float(recipes[key][f"{m}_{end}"] or "nan") for end in ("lo", "hi"))
            row |= {f"{m}_preview": p, f"{m}_recipe": float(recipes[key][m]), f"{m}_lo": lo, f"{m}_hi": hi,
                    f"{m}_seed_min": vals[0], f"{m}_seed_max": vals[-1], f"{m}_seeds": len(vals),
                    f"{m}_seeds_below_preview": sum(v < p for v in vals), f"{m}_preview_in_interval": int(lo <= p <= hi)}
        out.append(row)
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]))
        w.writeheader()
        w.writerows(out)
    for r in out:
        print(f"{r['env_id'].split('/')[1]:14s} {r['policy']:20s} RMS preview {r['rms_error_deg_preview']:.3g} "
              f"recipe {r['rms_error_deg_recipe']:.3g} [{r['rms_error_deg_lo']:.3g}, {r['rms_error_deg_hi']:.3g}] "
              f"seeds {r['rms_error_deg_seed_min']:.3g}-{r['rms_error_deg_seed_max']:.3g} "
              f"({r['rms_error_deg_seeds_below_preview']} of {r['rms_error_deg_seeds']} below)")
    print(_summary(out, "recipes with a preview"))
    print(_summary([r for r in out if r["same_config"]], "of them the same configuration"))
    for label, group in groups(out).items():
        print(_summary(group, f"  {label}"))
    print("docs/seeds.md's table rows:", *markdown_rows(out), sep="\n")
    for label, group in groups(out).items():
        k, tail = flattered(group)
        print(f"{label}: lower than four or five recipe seeds in {k} of {len(group)}, binomial tail {tail:.3g}")
    print(f"wrote {args.out} ({len(out)} recipes with a preview at the recipe's settings)")


if __name__ == "__main__":
    main()
