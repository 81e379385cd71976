"""The ``robustarms`` command line: ``robustarms rollout`` for now (compare, eval, leaderboard, … to come)."""

from __future__ import annotations

import argparse
import ast
import sys

import gymnasium as gym

import robustarms.envs as E
from robustarms.baselines import POLICIES, make_policy

from .rollout import run_episode, tracking_summary


def _kwarg(text: str) -> tuple[str, object]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--env-kwarg expects key=value, found {text!r}")
    key, value = text.split("=", 1)
    try:
        return key, ast.literal_eval(value)
    except (ValueError, SyntaxError):
        return key, value  # a plain string such as disturbance=paper


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, found {text!r}")
    return value


def cmd_rollout(args) -> int:
    if args.env not in E.ENV_IDS:
        print(f"unknown environment {args.env!r}; valid: {', '.join(E.ENV_IDS)}", file=sys.stderr)
        return 2
    env = gym.make(args.env, **dict(args.env_kwarg))
    policy = make_policy(args.policy, env)
    print(f"{args.env}  policy={args.policy}  episodes={args.episodes}  seed={args.seed}")
    print(f"{'episode':>7} {'load':>6} {'rms_error_deg':>14} {'max_error_deg':>14} {'final_error_deg':>16}")
    for i in range(args.episodes):
        ep = run_episode(env, policy, seed=args.seed + i)
        s = tracking_summary(ep)
        print(f"{i:>7} {env.unwrapped.load:>6.3f} {s['rms_error_deg']:>14.4f} {s['max_error_deg']:>14.4f} "
              f"{s['final_error_deg']:>16.4f}" + ("  DIVERGED" if s["diverged"] else ""))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="robustarms", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("rollout", help="roll out an analytic policy and print its tracking error")
    p.add_argument("--env", default="robustarms/UArmII-AAA-v0", help="environment id")
    p.add_argument("--policy", default="hinf", choices=sorted(POLICIES), help="analytic policy")
    p.add_argument("--episodes", type=_positive_int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env-kwarg", type=_kwarg, action="append", default=[], metavar="KEY=VALUE",
                   help="environment keyword argument, repeatable (e.g. load=0.0, disturbance=paper)")
    p.set_defaults(func=cmd_rollout)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
