"""The evaluation subcommands of ``robustarms``: compare, eval, leaderboard, tune, site, bench.

:func:`add_commands` adds them to the front door's subparsers (``robustarms.cli``); each ``cmd_*``
runs one from its parsed arguments and returns the exit code. The argument types shared with the
training commands are :mod:`robustarms.arguments`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

from robustarms.arguments import (
    HELP,
    check_address,
    check_distinct,
    check_writable,
    env_kwarg,
    kwargs_of,
    names,
    positive_int,
    seed,
)
from robustarms.seeds import TEST, VALIDATION

# The environment `compare` runs when none is named (here, not in compare.py: building the parser imports only
# the standard library, so that --help works in a Python without the core dependencies)
DEFAULT_ENV = "robustarms/UArmII-APA-v1"


def jsonable(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, dict):
        return {k: jsonable(x) for k, x in v.items()}
    return v.item() if hasattr(v, "item") else v


def population(text: str) -> int:
    value = positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2 (the search refits to its 2 best candidates), found {text!r}")
    return value


def command_line() -> str:
    """The command as typed, for provenance files."""
    return " ".join(["robustarms"] + sys.argv[1:])


def cmd_compare(args) -> int:
    from robustarms.baselines import policy_names

    from .compare import compare, format_table

    check_writable(args.out, "--out", folder=True)
    chosen = args.policies if args.policies is not None else ",".join(policy_names(default=True, env_id=args.env))
    res = compare(args.env, names(chosen, "--policies", allow_empty=True), args.episodes, args.seed,
                  args.out, kwargs_of(args.env_kwarg), full=args.full, progress=not args.quiet, force=args.force,
                  video=args.video, fps=args.fps)
    n = args.episodes
    print(f"{args.env}: {n} episode{'s' if n != 1 else ''} per policy, seeds {args.seed}..{args.seed + n - 1}")
    print(format_table(res["rows"]))
    print("wrote " + ", ".join(res["files"]))
    return 0


def cmd_eval(args) -> int:
    from .evaluate import evaluate

    check_writable(args.json, "--json")
    if args.video is not None:
        from .video import check_fps, check_video

        check_writable(args.video, "--video")
        if not args.video.endswith(".mp4"):
            raise ValueError(f"--video names an .mp4 file, found {args.video!r}")
        check_video()
        check_fps(args.fps)
    row = evaluate(args.env, args.policy, args.episodes, args.seed, kwargs_of(args.env_kwarg), worst_case=not args.no_worst_case,
                   robustness=not args.no_robustness, repetitions=args.repetitions, progress=not args.quiet,
                   force=args.force)
    width = max(len(k) for k in row)
    for k, v in row.items():
        if k != "robustness_detail":
            print(f"{k:<{width}}  {v:.6g}" if isinstance(v, float) else f"{k:<{width}}  {v}")
    if args.json:
        from .results import atomic_write

        atomic_write(args.json, json.dumps(jsonable(row), indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.video is not None:
        _eval_video(args)
    return 0


def _eval_video(args) -> None:
    """``eval --video``: episode ``--seed`` of the policy rendered to an MP4, with a progress bar."""
    import gymnasium as gym
    from tqdm.auto import tqdm

    from .load_policy import load_policy
    from .video import record, write_mp4

    kwargs = kwargs_of(args.env_kwarg)
    env = gym.make(args.env, **kwargs)
    policy = load_policy(args.policy, env, args.force)
    with tqdm(total=env.unwrapped.episode_steps, desc="video", unit="step", disable=args.quiet, leave=False) as bar:
        frames = record(args.env, policy, args.seed, kwargs, args.fps, title=policy.name, progress=bar)
    write_mp4(args.video, frames, args.fps)
    print(f"wrote {args.video}")


def cmd_leaderboard(args) -> int:
    from .leaderboard import run_leaderboard

    for path, what in ((args.out, "--out"), (args.markdown, "--markdown"), (args.readme, "--readme")):
        check_writable(path, what)
    check_distinct({"--out": args.out, "--out's meta file": args.out + ".meta.json", "--markdown": args.markdown,
                    "--readme": args.readme})
    check_address(args.backend, args.address)
    res = run_leaderboard(args.out, names(args.envs, "--envs") if args.envs is not None else None,
                          names(args.policies, "--policies") if args.policies is not None else None, args.episodes, args.seed,
                          args.repetitions, args.population, args.iterations, args.workers, args.markdown, args.readme,
                          command=command_line(), progress=not args.quiet, backend=args.backend, address=args.address)
    print(f"wrote {args.out} ({len(res['rows'])} rows) in {res['wall_s']:.0f} s with {res['workers']} workers"
          + (f"; {args.markdown}" if args.markdown else ""))
    return 0


def cmd_recipe(args) -> int:
    from tqdm.auto import tqdm

    import robustarms.envs as E

    from . import recipes

    if args.action == "ship":
        E.check_id(args.env)
        record = recipes.ship(args.env, args.name, args.runs)
        print(f"shipped {args.name} on {args.env}: seeds {record['seeds']}, the shipped model is seed "
              f"{record['shipped_seed']} ({record['shipped_because']}); now run robustarms recipe score")
        return 0
    envs = names(args.envs, "--envs") if args.envs is not None else list(E.ENV_IDS)
    for e in envs:
        E.check_id(e)
    if args.action == "walls":
        table = recipes.walls_markdown(recipes.walls(envs))
        if args.update:
            recipes.update_walls_block(args.update, table)
            print(f"updated the recipe walls table in {args.update}")
        else:
            print(table, end="")
        return 0
    todo = [(e, n) for e, n in recipes.recipes(envs) if args.names is None or n in names(args.names, "--names")]
    if not todo:
        raise ValueError(f"no recipe (models/<id>/<name>/{recipes.RECIPE}) on {', '.join(envs)}"
                         + (f" named {args.names}" if args.names else ""))
    settings = dict(episodes=args.episodes, seed=args.seed, repetitions=args.repetitions, population=args.population,
                    iterations=args.iterations)
    from .evaluate import seeds_used

    TEST.check(*seeds_used(**settings), "recipe score")
    total = sum(len(recipes.read_recipe(e, n)["seeds"]) for e, n in todo)
    with tqdm(total=total, desc="recipe seeds", unit="seed", disable=args.quiet) as bar:
        for e, n in todo:
            rows = recipes.score(e, n, settings, bar)
            print(f"{e} {n}: {len(rows)} seeds scored into {recipes.seeds_path(e, n)}")
    return 0


def cmd_figures(args) -> int:
    from .result_figures import figures

    if not os.path.isfile(args.leaderboard):
        raise ValueError(f"--leaderboard {args.leaderboard!r} is not a file (robustarms leaderboard writes one)")
    check_writable(args.out, "--out", folder=True)
    for path in figures(args.leaderboard, args.out):
        print(f"wrote {path}")
    return 0


def cmd_tune(args) -> int:
    from robustarms.envs.task_spec import TaskSpec

    from .tune import SEARCH, store, tune

    envs = names(args.env, "--env")
    laws = names(args.policy, "--policy")
    for law in laws:
        if law not in SEARCH:
            raise ValueError(f"--policy: no search for {law!r}; tunable: {', '.join(SEARCH)}")
    if args.out is not None:
        check_writable(args.out, "--out")
    from .evaluate import check_env_id
    from .tune import check_budget

    kwargs = kwargs_of(args.env_kwarg)
    for law in laws:  # every refusal before the first search
        check_budget(law, args.budget, args.population, args.search_episodes)
    for e in envs:
        check_env_id(e)
        TaskSpec.make(e, **kwargs)  # bad keywords fail here
    for e in envs:
        for law in laws:
            r = tune(e, law, args.budget, args.population, args.search_episodes, args.seed, kwargs, progress=not args.quiet)
            if args.out is None:
                store(r)
            else:
                store(r, args.out)
            print(f"{e} {law}: {r['key']} = {r['value']:.4g} (default {r['default']:.4g}), return "
                  f"{r['validation_return']:.4g} over validation seeds {r['validation_seeds'][0]}..{r['validation_seeds'][1]}, "
                  f"{r['budget_episodes']} episodes")
    return 0


def cmd_site(args) -> int:
    from .site import build

    check_writable(args.out, "--out", folder=True)
    if not os.path.isfile(args.leaderboard):
        raise ValueError(f"--leaderboard {args.leaderboard!r} is not a file (robustarms leaderboard writes one)")
    pages = build(args.out, args.leaderboard, args.compare)
    print(f"wrote {len(pages)} files under {args.out}; open {os.path.join(args.out, 'index.html')} in a browser")
    return 0


def cmd_bench(args) -> int:
    from .bench import bench
    from .results import atomic_write

    check_writable(args.out, "--out")
    check_distinct({"--out": args.out}, {"--leaderboard-meta": args.leaderboard_meta})
    out = bench(tiny=args.tiny, leaderboard_meta=args.leaderboard_meta, run_leaderboard=args.run_leaderboard,
                progress=not args.quiet)
    atomic_write(args.out, json.dumps(jsonable(out), indent=2) + "\n")
    print(f"{'environment':<28}{'steps/s':>12}")
    for k, v in out["env_steps_per_s"].items():
        print(f"{k:<28}{v:>12.0f}")
    print(f"{'Reacher-v5':<28}{out['reacher_v5_steps_per_s']:>12.0f}")
    print(f"{'raw control steps (mj_step)':<28}{out['raw_control_steps_per_s']:>12.0f}")
    print("batched steps/s " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["batched_steps_per_s"].items()))
    print("SyncVectorEnv " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["sync_vector_steps_per_s"].items())
          + "; AsyncVectorEnv " + ", ".join(f"N={n}: {v:.0f}" for n, v in out["async_vector_steps_per_s"].items()))
    print(f"predict: H∞ {out['hinf_predict_us']:.0f} µs, Lin–Brandt {out['lin_brandt_predict_us']:.0f} µs (one observation)")
    for algo, v in (out.get("train_steps_per_s") or {}).items():
        print(f"train {algo}: DummyVecEnv {v['dummy']:.0f}, batched {v['batched']:.0f} env steps/s ({v['speed_up']:.2f}x)")
    wall, source = out["leaderboard_wall_s"], out["leaderboard_wall_source"]
    print((f"leaderboard wall: {wall:.0f} s ({source})" if wall is not None else "leaderboard wall: not measured")
          + f"; wrote {args.out}")
    return 0


def force_option(p) -> None:
    p.add_argument("--force", action="store_true",
                   help="evaluate a saved agent on an environment other than the one its config.yml names")


def common(p, episodes: int, first_seed: int = 0, seed_help: str = "") -> None:
    p.add_argument("--episodes", type=positive_int, default=episodes, help="episodes per policy")
    p.add_argument("--seed", type=seed, default=first_seed,
                   help=f"seed of the first episode (episode i uses seed + i){seed_help}")
    p.add_argument("--quiet", action="store_true", help="no progress bars")


def kwarg_option(p) -> None:
    p.add_argument("--env-kwarg", type=env_kwarg, action="append", default=[], metavar="KEY=VALUE",
                   help="environment keyword argument, repeatable (e.g. load=0.0, disturbance=paper)")


def _add_compare(sub, names: str, policy_list) -> None:
    p = sub.add_parser("compare", help="several policies on one environment: table, compare.csv, figures",
                       formatter_class=HELP)
    p.add_argument("--env", default=DEFAULT_ENV, help="environment id")
    p.add_argument("--policies", default=None,
                   help=f"comma-separated names ({names}, a shipped agent's) or model paths (default: the registry's "
                        f"defaults defined on --env: {policy_list(',', default=True, env_id=DEFAULT_ENV)} "
                        f"on {DEFAULT_ENV})")
    p.add_argument("--out", default="compare",
                   help="output folder; the results go into a subfolder named after the environment")
    p.add_argument("--full", action="store_true", help="add the worst-case L2 gain and the robustness suite")
    p.add_argument("--video", action="store_true",
                   help="also write <policy>.mp4 of episode --seed and side_by_side.mp4 (needs the video extra)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second of the videos")
    force_option(p)
    kwarg_option(p)
    common(p, 5)
    p.set_defaults(func=cmd_compare)


def _add_eval(sub, names: str) -> None:
    p = sub.add_parser("eval", help="every metric of one (environment, policy) pair", formatter_class=HELP)
    p.add_argument("--env", required=True, help="environment id (e.g. robustarms/UArmII-AAA-v1)")
    p.add_argument("--policy", required=True, help=f"{names}, a shipped agent's name or the path of a saved SB3 model")
    p.add_argument("--json", help="write the metrics to this JSON file")
    p.add_argument("--video", default=None, metavar="MP4", help="also write episode --seed rendered to this MP4 (video extra)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second of --video")
    p.add_argument("--repetitions", type=positive_int, default=2, help="robustness runs per level")
    p.add_argument("--no-worst-case", action="store_true", help="skip the worst-case disturbance search")
    p.add_argument("--no-robustness", action="store_true", help="skip the robustness suite")
    force_option(p)
    kwarg_option(p)
    common(p, 10, VALIDATION.start, "; the default is the validation range, where choices are made (docs/seeds.md: "
                                    f"the leaderboard scores the test range from {TEST.start})")
    p.set_defaults(func=cmd_eval)


def _add_leaderboard(sub, names: str) -> None:
    p = sub.add_parser("leaderboard", help="every environment × every policy into a CSV", formatter_class=HELP)
    p.add_argument("--out", default="leaderboard.csv", help="the CSV (rows of the same key are replaced)")
    p.add_argument("--markdown", default=None, help="also write the Markdown table here")
    p.add_argument("--readme", default=None,
                   help="write the findings between this README's findings markers (and the whole table between its "
                        "leaderboard markers, where it has them)")
    p.add_argument("--envs", default=None, help="comma-separated ids (default: all)")
    p.add_argument("--policies", default=None,
                   help=f"comma-separated names: registered ones ({names}), shipped agents (sac, residual-sac, …) or "
                        f"'agents' for every shipped agent (default: the registry's defaults and all agents)")
    p.add_argument("--workers", type=positive_int, default=None, help="processes (default: CPU count)")
    p.add_argument("--backend", default="local", choices=("local", "ray"),
                   help="local: a process pool; ray: Ray tasks (a cluster at --address, or a local instance)")
    p.add_argument("--address", default=None, help="Ray cluster address (with --backend ray)")
    p.add_argument("--repetitions", type=positive_int, default=2, help="robustness runs per level")
    p.add_argument("--population", type=population, default=8, help="worst-case search: candidates per iteration")
    p.add_argument("--iterations", type=positive_int, default=3, help="worst-case search: iterations")
    common(p, 30, TEST.start, f"; every seed a row uses must lie in the test range [{TEST.start}, {TEST.stop}), "
                              "which no choice has seen (docs/seeds.md)")
    p.set_defaults(func=cmd_leaderboard)


def _add_recipe(sub) -> None:
    p = sub.add_parser("recipe", help="a learned kind trained from >= 5 seeds: ship its runs, score its seeds",
                       formatter_class=HELP, description=(
                           "A recipe is one configuration trained from >= 5 seeds (docs/seeds.md); the leaderboard's\n"
                           "row for it is the IQM over its seeds, each scored on the test seeds."))
    actions = p.add_subparsers(dest="action", required=True, metavar="{ship,score,walls}",
                               help="ship: runs into a recipe folder; score: its seeds on the test seeds; "
                                    "walls: what the recipes cost to train")
    q = actions.add_parser("ship", help="copy >= 5 finished runs of one configuration into models/<id>/<name>/seeds/",
                           formatter_class=HELP, description=(
                               "Copy >= 5 finished runs of one configuration (only --seed differs) into\n"
                               "models/<id>/<name>/seeds/; the seed of median validation RMS is the shipped model."))
    q.add_argument("runs", nargs="+", help="the finished run folders")
    q.add_argument("--env", required=True, help="the environment id")
    q.add_argument("--name", required=True, help="the agent's name (models/<id>/<name>/)")
    q.set_defaults(func=cmd_recipe)
    q = actions.add_parser("score", help="every seed of every recipe on the test seeds, with the leaderboard's settings",
                           formatter_class=HELP)
    q.add_argument("--envs", default=None, help="comma-separated ids (default: all)")
    q.add_argument("--names", default=None, help="comma-separated recipe names (default: all)")
    q.add_argument("--repetitions", type=positive_int, default=2, help="robustness runs per level")
    q.add_argument("--population", type=population, default=8, help="worst-case search: candidates per iteration")
    q.add_argument("--iterations", type=positive_int, default=3, help="worst-case search: iterations")
    common(q, 30, TEST.start, "; the leaderboard's test seeds")
    q.set_defaults(func=cmd_recipe)
    q = actions.add_parser("walls", help="the training wall of every shipped learned agent's recipe (Markdown)",
                           formatter_class=HELP, description=(
                               "Each recipe's summed training walls (recipe.json); a single-seed preview's run, scaled to\n"
                               "the package command's steps where it ran others, times 5 as the estimate of its recipe;\n"
                               "the totals. docs/seeds.md shows this table."))
    q.add_argument("--envs", default=None, help="comma-separated ids (default: all)")
    q.add_argument("--update", default=None, metavar="MD",
                   help="replace the table between the recipe-walls markers of this Markdown file (docs/seeds.md)")
    q.set_defaults(func=cmd_recipe)


def _add_figures(sub) -> None:
    p = sub.add_parser("figures", help="the leaderboard's interval (forest) plot and performance profile",
                       formatter_class=HELP)
    p.add_argument("--leaderboard", default="leaderboard.csv", help="the leaderboard CSV")
    p.add_argument("--out", default="docs/figures", help="folder for forest.png and profile.png")
    p.set_defaults(func=cmd_figures)


def _add_tune(sub) -> None:
    p = sub.add_parser("tune", help="search a classical law's gain on validation seeds within a budget of episodes",
                       formatter_class=HELP, description=(
                           f"A cross-entropy search over the law's bandwidth ω on validation seeds {VALIDATION.start} onwards\n"
                           "(disjoint from the test seeds the leaderboard scores; docs/seeds.md), maximising the\n"
                           "environment's return (the agents' training objective). The result is stored as tuning\n"
                           "data and scored as <law>-tuned."))
    p.add_argument("--env", required=True, help="environment id(s), comma-separated")
    p.add_argument("--policy", required=True, help="law(s) to tune, comma-separated: pid, hinf-i, adaptive")
    p.add_argument("--budget", type=positive_int, default=160, help="episodes the search may spend per (env, law)")
    p.add_argument("--population", type=positive_int, default=8, help="candidates per iteration")
    p.add_argument("--search-episodes", type=positive_int, default=5, help="validation episodes per candidate")
    p.add_argument("--seed", type=int, default=0, help="the search's own random seed")
    p.add_argument("--out", default=None, help="tuning data file (default: the package's baselines/tuned.json)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    kwarg_option(p)
    p.set_defaults(func=cmd_tune)


def _add_site(sub) -> None:
    p = sub.add_parser("site", help="a static leaderboard site (sortable table, a page per id and per agent)",
                       formatter_class=HELP)
    p.add_argument("--out", default="site", help="the site's folder")
    p.add_argument("--leaderboard", default="leaderboard.csv", help="the leaderboard CSV (and its .meta.json)")
    p.add_argument("--compare", default=None, help="a robustarms compare --out folder whose figures and videos to include")
    p.set_defaults(func=cmd_site)


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="speed against Gymnasium and raw MuJoCo, written to bench.json",
                       formatter_class=HELP)
    p.add_argument("--out", default="bench.json", help="where the figures are written (JSON)")
    p.add_argument("--tiny", action="store_true", help="token budget (for tests and smoke runs)")
    p.add_argument("--leaderboard-meta", default="leaderboard.csv.meta.json",
                   help="where the leaderboard command recorded its wall time")
    p.add_argument("--run-leaderboard", action="store_true", help="time a full leaderboard run (minutes)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_bench)


def add_commands(sub, policy_list) -> None:
    """Add compare, eval, leaderboard, recipe, figures, tune, site and bench to the subparsers ``sub``;
    ``policy_list(sep=", ", **filters)`` gives the registered policies' names for the help texts."""
    names = policy_list()
    _add_compare(sub, names, policy_list)
    _add_eval(sub, names)
    _add_leaderboard(sub, names)
    _add_recipe(sub)
    _add_figures(sub)
    _add_tune(sub)
    _add_site(sub)
    _add_bench(sub)
