"""Exit 0 when every run folder named is trained to its budget (``train.json``'s steps at least
``config.yml``'s timesteps), 1 otherwise. A run stopped by a signal also writes a ``train.json``, at
the steps it reached; ``robustarms recipe ship`` refuses such a run (eval/recipes.py)."""

import json
import sys
from pathlib import Path

import yaml


def finished(run: Path) -> bool:
    try:
        steps = json.loads((run / "train.json").read_text(encoding="utf-8"))["steps"]
        return steps >= yaml.safe_load((run / "config.yml").read_text(encoding="utf-8"))["timesteps"]
    except (OSError, KeyError, TypeError, ValueError):
        return False


if __name__ == "__main__":
    sys.exit(0 if sys.argv[1:] and all(finished(Path(r)) for r in sys.argv[1:]) else 1)
