"""The ``robustarms`` command: a small front door dispatching to each package's own subcommands.

  robustarms compare      several policies on one environment: table, compare.csv, figures
  robustarms eval         one (environment, policy) pair: every metric, optionally as JSON
  robustarms leaderboard  every environment × every policy into leaderboard.csv (+ Markdown)
  robustarms bench        speed against Gymnasium and raw MuJoCo, into bench.json
  robustarms train        train a stable-baselines3 agent (PPO, SAC, TD3, residual over H∞)
  robustarms sweep        a grid of train-and-evaluate jobs, locally or on Ray

compare, eval, leaderboard and bench are robustarms.eval.commands; train and sweep are
robustarms.train.commands. Building the parser imports only the standard library (the commands' own
modules are imported when they run), so ``--help`` works in any Python; a command run in one that lacks
robustarms' core dependencies is refused with the line that installs them.
"""

from __future__ import annotations

import argparse
import signal
import sys

from robustarms import __version__
from robustarms.environment import missing_core, require_core
from robustarms.eval import commands as eval_commands
from robustarms.train import commands as train_commands


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="robustarms", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"robustarms {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    eval_commands.add_commands(sub, policy_list)
    train_commands.add_commands(sub, policy_list)
    return parser


def policy_list(sep: str = ", ", **filters) -> str:
    """The registered policies' names (``policy_names(**filters)``) for a help text; in a Python without the
    core dependencies, where only ``--help`` can run, a note naming what is missing instead."""
    missing = missing_core()
    if missing:
        return f"the registered policies [not listed: this Python lacks {' '.join(missing)}]"
    from robustarms.baselines import policy_names

    return sep.join(policy_names(**filters))


def connect_layers() -> None:
    """Give eval/ the train/ functions it reports on (eval/ may not import train/); run before a command."""
    from robustarms.eval import bench, recipes

    bench.add_section("train_steps_per_s", train_commands.train_speed)  # training's figures in bench.json
    recipes.add_budget(train_commands.recipe_budget)  # recipe walls: a preview's recipe at the package's steps


class Terminated(KeyboardInterrupt):
    """SIGTERM (a ``timeout``, a cancelled job) raised where the program is, as Ctrl-C is: every handler
    of KeyboardInterrupt (stopping workers, saving a model) runs for it too."""


def _raise_terminated(signum, frame):
    raise Terminated()


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        require_core()
    except ModuleNotFoundError as e:  # a Python robustarms' dependencies were not installed into: where to install
        print(f"robustarms {args.command}: error: {e}", file=sys.stderr)
        return 2
    connect_layers()
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        return args.func(args)
    except ValueError as e:  # bad input: one clear line, no traceback
        print(f"robustarms {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:  # Ctrl-C or SIGTERM: what finished is written (results are merged as they finish)
        how, code = ("terminated", 143) if isinstance(e, Terminated) else ("interrupted", 130)
        print(f"robustarms {args.command}: {how}; results finished before it are kept", file=sys.stderr)
        return code
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    raise SystemExit(main())
