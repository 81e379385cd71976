"""How far `robustarms recipe walls`' estimate of a recipe (five times its preview's one run, scaled to the
recipe's steps: eval/recipes.py ``scaled_wall``) was from the recipe's measured walls, for every shipped recipe
that replaced a preview.

The preview's ``train.json`` and ``config.yml`` are read from git, at the commit before the one that added the
recipe's ``recipe.json`` (or at HEAD for a recipe shipped but not committed yet), and estimated as `recipe walls`
estimates a preview (with the package's budgets as they are now). Scores and trains nothing.

    python experiments/preview_check/walls.py
"""

from __future__ import annotations

import json
import statistics
import subprocess
from pathlib import Path

import yaml

from robustarms.eval.recipes import scaled_wall
from robustarms.seeds import RECIPE_SEEDS
from robustarms.train.commands import recipe_budget  # the package command's steps, as `recipe walls` takes them

ROOT = Path(__file__).resolve().parents[2]


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True).stdout


def _estimate(commit: str, folder: str) -> float | None:
    """`recipe walls`' estimate (h) of the preview in ``folder`` as it stood at ``commit``; None without one."""
    info, config = (_git("show", f"{commit}:{folder}/{name}") for name in ("train.json", "config.yml"))
    if not info or not config or json.loads(info).get("wall_s") is None:
        return None   # no preview (or no wall) before the recipe
    return RECIPE_SEEDS * scaled_wall(json.loads(info), yaml.safe_load(config), recipe_budget)["wall_s"] / 3600


def ratios() -> list[tuple[str, float, float]]:
    """``(recipe folder, estimate h, measured h)`` for each recipe whose preview's run record is in git."""
    rows = []
    for recipe in sorted((ROOT / "models").glob("*/*/recipe.json")):
        folder = recipe.parent.relative_to(ROOT).as_posix()
        added = _git("log", "--diff-filter=A", "--format=%H", "--", f"{folder}/recipe.json").split()
        estimate = _estimate(f"{added[-1]}^" if added else "HEAD", folder)
        if estimate is not None:
            measured = json.loads(recipe.read_text(encoding="utf-8"))["train_wall_s"]
            rows.append((folder, estimate, sum(measured.values()) / 3600))
    return rows


def main() -> None:
    rows = ratios()
    for folder, estimate, measured in rows:
        print(f"{folder:42s} estimate {estimate:5.2f} h  measured {measured:5.2f} h  ratio {measured / estimate:.2f}")
    r = [m / e for _, e, m in rows]
    print(f"{len(rows)} recipes: measured / estimate median {statistics.median(r):.2f}, range {min(r):.2f}-{max(r):.2f}; "
          f"in all {sum(e for _, e, _ in rows):.1f} h estimated, {sum(m for _, _, m in rows):.1f} h measured")


if __name__ == "__main__":
    main()
