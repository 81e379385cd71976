"""How far `robustarms recipe walls`' estimate of a recipe (five times its preview's one run, scaled to the
recipe's steps) was from the recipe's measured walls, for every shipped recipe that replaced a preview.

The preview's ``train.json`` is read from git, at the commit before the one that added the recipe's
``recipe.json`` (or at HEAD for a recipe shipped but not committed yet). Scores and trains nothing.

    python experiments/preview_check/walls.py
"""

from __future__ import annotations

import json
import statistics
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True).stdout


def ratios() -> list[tuple[str, float, float]]:
    """``(recipe folder, estimate h, measured h)`` for each recipe whose preview's run record is in git."""
    rows = []
    for recipe in sorted((ROOT / "models").glob("*/*/recipe.json")):
        folder = recipe.parent.relative_to(ROOT).as_posix()
        added = _git("log", "--diff-filter=A", "--format=%H", "--", f"{folder}/recipe.json").split()
        before = f"{added[-1]}^" if added else "HEAD"
        shown = _git("show", f"{before}:{folder}/train.json")
        if not shown:
            continue   # no preview before the recipe
        preview = json.loads(shown)
        measured = json.loads(recipe.read_text(encoding="utf-8"))
        steps = json.loads((recipe.parent / "seeds" / f"seed{measured['seeds'][0]}" / "train.json").read_text())["steps"]
        estimate = 5 * preview["wall_s"] * steps / preview["steps"] / 3600
        rows.append((folder, estimate, sum(measured["train_wall_s"].values()) / 3600))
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
