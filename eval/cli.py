"""The ``robustarms`` command line.

  robustarms compare      several policies on one environment: table, compare.csv, figures
  robustarms eval         one (environment, policy) pair: every metric, optionally as JSON
  robustarms leaderboard  every environment × every policy into leaderboard.csv (+ Markdown)
  robustarms train        train a stable-baselines3 agent (PPO, SAC, TD3, residual over H∞)
  robustarms sweep        a grid of train-and-evaluate jobs, locally or on Ray
  robustarms bench        speed against Gymnasium and raw MuJoCo, into bench.json
"""

from __future__ import annotations

import argparse
import ast
import json
import math
import os
import sys
import time

from . import leaderboard as lb

ANALYTIC = ("hinf", "lin-brandt", "pd")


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


def _jsonable(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    return v.item() if hasattr(v, "item") else v


def cmd_compare(args) -> int:
    from .compare import compare, format_table

    res = compare(args.env, [p.strip() for p in args.policies.split(",") if p.strip()], args.episodes, args.seed,
                  args.out, dict(args.env_kwarg), full=args.full, progress=not args.quiet)
    print(f"{args.env}: {args.episodes} episodes per policy, seeds {args.seed}..{args.seed + args.episodes - 1}")
    print(format_table(res["rows"]))
    print("wrote " + ", ".join(res["files"]))
    return 0


def cmd_eval(args) -> int:
    from .evaluate import evaluate

    row = evaluate(args.env, args.policy, args.episodes, args.seed, dict(args.env_kwarg), worst_case=not args.no_worst_case,
                   robustness=not args.no_robustness, repetitions=args.repetitions, progress=not args.quiet)
    width = max(len(k) for k in row)
    for k, v in row.items():
        if k != "robustness_detail":
            print(f"{k:<{width}}  {v:.6g}" if isinstance(v, float) else f"{k:<{width}}  {v}")
    if args.json:
        lb.atomic_write(args.json, json.dumps(_jsonable(row), indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def _job(spec):
    from .evaluate import evaluate

    env_id, policy, kw = spec
    return evaluate(env_id, policy, progress=False, **kw)


def cmd_leaderboard(args) -> int:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from tqdm.auto import tqdm

    import robustarms.envs as E

    from .evaluate import check_env_id

    lb.read(args.out)  # a malformed file is refused before any work
    envs = args.envs.split(",") if args.envs else list(E.ENV_IDS)
    for e in envs:
        check_env_id(e)
    from .load_policy import shipped_agents

    names = args.policies.split(",") if args.policies else list(ANALYTIC) + ["agents"]
    kw = dict(episodes=args.episodes, seed=args.seed, repetitions=args.repetitions,
              population=args.population, iterations=args.iterations)
    jobs = []
    for e in envs:
        for p in names:
            if p == "agents":  # every shipped agent of this environment
                jobs += [(e, a, kw) for a in shipped_agents(e)]
            elif p in ANALYTIC or p in shipped_agents(e):
                jobs.append((e, p, kw))
            elif not any(p in shipped_agents(x) for x in envs):
                raise ValueError(f"unknown policy {p!r}; valid: {', '.join(ANALYTIC)}, agents, or a shipped agent's name")
    # longest first (the SCARA's 80 s episodes) so the pool ends together
    jobs.sort(key=lambda j: "SCARA" not in j[0])
    start = time.perf_counter()
    workers = max(1, min(args.workers or os.cpu_count() or 1, len(jobs)))
    # spawn, not fork: a forked child inherits mujoco.rollout's thread pool without its threads and hangs
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=ctx) as pool, tqdm(total=len(jobs), desc="leaderboard", unit="pair",
                                                    disable=args.quiet) as bar:
        futures = {pool.submit(_job, j): j for j in jobs}
        for f in as_completed(futures):
            row = f.result()
            row["episodes"] = args.episodes
            lb.update(args.out, [{k: v for k, v in row.items() if k in lb.COLUMNS}], args.markdown)
            bar.update(1)
            bar.set_postfix_str(f"{row['env_id'].split('/')[-1]} {row['policy']}")
    rows = lb.read(args.out)
    wall = time.perf_counter() - start
    from .bench import machine

    meta = {"wall_s": wall, "workers": workers, "pairs": len(jobs), "rows": len(rows), "machine": machine(),
            "command": "robustarms " + " ".join(sys.argv[1:] if argv_is_cli() else ["leaderboard", "--out", args.out]),
            "finished_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    if args.envs is None and args.policies is None:  # only a whole run says how long the whole leaderboard takes
        lb.atomic_write(args.out + ".meta.json", json.dumps(meta, indent=2) + "\n")
    if args.readme:
        _write_readme_table(args.readme, lb.to_markdown(rows))
    print(f"wrote {args.out} ({len(rows)} rows) in {wall:.0f} s with {workers} workers"
          + (f"; {args.markdown}" if args.markdown else ""))
    return 0


def argv_is_cli() -> bool:
    return os.path.basename(sys.argv[0]).startswith("robustarms")


def cmd_bench(args) -> int:
    from .bench import bench

    out = bench(tiny=args.tiny, leaderboard_meta=args.leaderboard_meta, run_leaderboard=args.run_leaderboard,
                progress=not args.quiet)
    lb.atomic_write(args.out, json.dumps(_jsonable(out), indent=2) + "\n")
    print(f"{'environment':<28}{'steps/s':>12}")
    for k, v in out["env_steps_per_s"].items():
        print(f"{k:<28}{v:>12.0f}")
    print(f"{'Reacher-v5':<28}{out['reacher_v5_steps_per_s']:>12.0f}")
    print(f"{'raw mj_step (1 ms)':<28}{out['raw_mj_step_per_s']:>12.0f}")
    print("batched steps/s " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["batched_steps_per_s"].items()))
    print("SyncVectorEnv " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["sync_vector_steps_per_s"].items())
          + "; AsyncVectorEnv " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["async_vector_steps_per_s"].items()))
    print(f"predict: H∞ {out['hinf_predict_us']:.0f} µs, Lin–Brandt {out['lin_brandt_predict_us']:.0f} µs (one observation)")
    print(f"leaderboard wall: {out['leaderboard_wall_s']} s; wrote {args.out}")
    return 0


def cmd_train(args) -> int:
    from robustarms.train.train import train

    run = train(args.algo, args.env, args.timesteps, args.seed, args.residual, args.scale, args.device, args.out,
                args.resume, args.checkpoint_freq, args.hyperparams, progress=not args.quiet)
    print(f"trained {args.algo}{' residual over ' + args.residual if args.residual else ''} on {args.env}: {run}")
    return 0


def cmd_sweep(args) -> int:
    from robustarms.train.sweep import sweep

    rows = sweep(args.file, args.backend, args.workers, args.address, progress=not args.quiet)
    for r in rows:
        print(f"{r['env_id']:<28} {r['policy']:<22} rms {r['rms_error_deg']:.3g}° final {r['final_error_deg']:.3g}° "
              f"success {r['success_rate']:.2f}")
    return 0


README_BEGIN, README_END = "<!-- leaderboard:begin -->", "<!-- leaderboard:end -->"


def _write_readme_table(path: str, table: str) -> None:
    text = open(path, encoding="utf-8").read()
    if README_BEGIN not in text or README_END not in text:
        raise ValueError(f"{path}: no {README_BEGIN} … {README_END} markers to put the table between")
    head, rest = text.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    lb.atomic_write(path, f"{head}{README_BEGIN}\n{table}{README_END}{tail}")


def _common(p, episodes: int):
    p.add_argument("--episodes", type=_positive_int, default=episodes)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--quiet", action="store_true", help="no progress bars")


def build_parser() -> argparse.ArgumentParser:
    from .compare import DEFAULT_ENV, DEFAULT_POLICIES

    parser = argparse.ArgumentParser(prog="robustarms", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    kwarg = dict(type=_kwarg, action="append", default=[], metavar="KEY=VALUE",
                 help="environment keyword argument, repeatable (e.g. load=0.0, disturbance=paper)")

    p = sub.add_parser("compare", help="several policies on one environment: table, compare.csv, figures")
    p.add_argument("--env", default=DEFAULT_ENV)
    p.add_argument("--policies", default=",".join(DEFAULT_POLICIES), help="comma-separated names or model paths")
    p.add_argument("--out", default="compare", help="output folder")
    p.add_argument("--full", action="store_true", help="add the worst-case L2 gain and the robustness suite")
    p.add_argument("--env-kwarg", **kwarg)
    _common(p, 5)
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("eval", help="every metric of one (environment, policy) pair")
    p.add_argument("--env", required=True)
    p.add_argument("--policy", required=True, help="hinf, lin-brandt, pd or the path of a saved SB3 model")
    p.add_argument("--json", help="write the metrics to this JSON file")
    p.add_argument("--repetitions", type=_positive_int, default=2, help="robustness runs per level")
    p.add_argument("--no-worst-case", action="store_true")
    p.add_argument("--no-robustness", action="store_true")
    p.add_argument("--env-kwarg", **kwarg)
    _common(p, 10)
    p.set_defaults(func=cmd_eval)

    p = sub.add_parser("leaderboard", help="every environment × every policy into a CSV")
    p.add_argument("--out", default="leaderboard.csv")
    p.add_argument("--markdown", default=None, help="also write the Markdown table here")
    p.add_argument("--readme", default=None, help="put the Markdown table between the README's leaderboard markers")
    p.add_argument("--envs", default=None, help="comma-separated ids (default: all)")
    p.add_argument("--policies", default=None,
                   help="comma-separated names: analytic ones, shipped agents (sac, residual-sac, …) or 'agents' for "
                        "every shipped agent (default: all analytic and all agents)")
    p.add_argument("--workers", type=_positive_int, default=None, help="processes (default: CPU count)")
    p.add_argument("--repetitions", type=_positive_int, default=2)
    p.add_argument("--population", type=_positive_int, default=8)
    p.add_argument("--iterations", type=_positive_int, default=3)
    _common(p, 10)
    p.set_defaults(func=cmd_leaderboard)

    p = sub.add_parser("train", help="train a stable-baselines3 agent (PPO, SAC, TD3; residual over H∞)")
    p.add_argument("--algo", required=True, help="ppo, sac or td3")
    p.add_argument("--env", required=True)
    p.add_argument("--timesteps", type=_positive_int, default=None, help="default: the hyperparameter file's n_timesteps")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--residual", default=None, help="learn a bounded residual over this analytic policy (hinf)")
    p.add_argument("--scale", type=float, default=None,
                   help="bound of the learned action, a fraction of the torque limits (default: the hyperparameter "
                        "file's residual_scale, else 0.2, with --residual; its action_scale, else 1, without)")
    p.add_argument("--device", default="auto")
    p.add_argument("--out", default="runs")
    p.add_argument("--resume", action="store_true", help="continue from the last checkpoint to the same total steps")
    p.add_argument("--checkpoint-freq", type=_positive_int, default=10000)
    p.add_argument("--hyperparams", default=None, help="a YAML file instead of train/hyperparams/<algo>.yml")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("sweep", help="a grid of train-and-evaluate jobs from a YAML file, locally or on Ray")
    p.add_argument("file")
    p.add_argument("--backend", default="local", help="local (process pool) or ray")
    p.add_argument("--address", default=None, help="Ray cluster address (default: start a local instance)")
    p.add_argument("--workers", type=_positive_int, default=None)
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("bench", help="speed against Gymnasium and raw MuJoCo, written to bench.json")
    p.add_argument("--out", default="bench.json")
    p.add_argument("--tiny", action="store_true", help="token budget (for tests and smoke runs)")
    p.add_argument("--leaderboard-meta", default="leaderboard.csv.meta.json",
                   help="where the leaderboard command recorded its wall time")
    p.add_argument("--run-leaderboard", action="store_true", help="time a full leaderboard run (minutes)")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ValueError as e:  # bad input: one clear line, no traceback
        print(f"robustarms {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
