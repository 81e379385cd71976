"""Exit 0 when every run folder named is trained to its budget (``train.json``'s steps at least
``config.yml``'s timesteps), 1 otherwise, 2 in a Python without robustarms' dependencies: the check
``robustarms recipe ship`` makes (eval/recipes.py ``check_trained_to_budget``). A run stopped by a signal
also writes a ``train.json``, at the steps it reached."""

import sys
from pathlib import Path

try:
    import yaml
    from checkout_cli import use_checkout

    use_checkout(Path(__file__).resolve().parents[2])   # this checkout's check, as queue.sh trains with its code
    from robustarms.eval.recipes import check_trained_to_budget
except ModuleNotFoundError as e:  # exit 2, not a traceback's 1, which carry.sh would read as "not trained"
    print(f"{__file__}: {e} (this Python: {sys.executable}; activate robustarms' environment)", file=sys.stderr)
    sys.exit(2)


def finished(run: Path) -> bool:
    try:
        check_trained_to_budget(run, yaml.safe_load((run / "config.yml").read_text(encoding="utf-8")) or {})
        return True
    except (OSError, ValueError, KeyError):
        return False


if __name__ == "__main__":
    sys.exit(0 if sys.argv[1:] and all(finished(Path(r)) for r in sys.argv[1:]) else 1)
