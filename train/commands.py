"""The training subcommands of ``robustarms``: train and sweep (added to the front door by
:func:`add_commands`)."""

from __future__ import annotations

from robustarms.arguments import HELP, check_address, positive_int, seed
from robustarms.extras import require


def cmd_train(args) -> int:
    require("rl", "robustarms train")
    from .train import parse_params, train

    params = parse_params(args.params)
    run = train(args.algo, args.env, args.timesteps, args.seed, args.residual, args.scale, args.device, args.out,
                args.resume, args.checkpoint_freq, args.hyperparams, progress=not args.quiet, eval_freq=args.eval_freq,
                eval_episodes=args.eval_episodes, robust=args.robust, override=args.override,
                params=params, torch_threads=args.torch_threads)
    print(f"trained {args.algo}{' residual over ' + args.residual if args.residual else ''} on {args.env}: {run}")
    return 0


def cmd_sweep(args) -> int:
    require("rl", "robustarms sweep")
    check_address(args.backend, args.address)
    from .sweep import sweep

    rows = sweep(args.file, args.backend, args.workers, args.address, progress=not args.quiet, refresh=args.refresh)
    for r in rows:
        print(f"{r['env_id']:<28} {r['policy']:<22} {'reused ' if r.get('reused') else 'trained'} "
              f"rms {r['rms_error_deg']:.3g}° final {r['final_error_deg']:.3g}° success {r['success_rate']:.2f}")
    return 0


def recipe_budget(config: dict) -> int:
    """``robustarms recipe walls``' recipe steps (the front door registers it): the total the package's
    command (train/hyperparams) trains a run of ``config``, a run's config.yml, for; a residual run's
    command gives its --timesteps, so its own total (as the shipped-config test plans it)."""
    from .train import plan

    return plan(config["algo"], config["env_id"], timesteps=config["timesteps"] if config.get("residual") else None,
                residual=config.get("residual"), robust=config.get("robust") is not None).timesteps


def train_speed(tiny: bool):
    """``robustarms bench``'s training section (the front door registers it): steps per second of training."""
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        return None  # the rl extra is not installed: no training figures
    from .bench import train_steps_per_s

    return train_steps_per_s(tiny)


def add_commands(sub, policy_list) -> None:
    """Add train and sweep to the subparsers ``sub``; ``policy_list(sep=", ", **filters)`` gives the registered
    policies' names for the help texts."""
    from . import ALGOS

    p = sub.add_parser("train", help="train a stable-baselines3 agent (PPO, SAC, TD3; residual over an analytic law)",
                       formatter_class=HELP)
    p.add_argument("--algo", required=True, help=", ".join(ALGOS))
    p.add_argument("--env", required=True, help="environment id (e.g. robustarms/UArmII-AAA-v1)")
    p.add_argument("--timesteps", type=positive_int, default=None,
                   help="agent steps (decisions: action_repeat control steps each); default: the hyperparameter "
                        "file's n_timesteps")
    p.add_argument("--seed", type=seed, default=0, help="seed of the agent and of the training episodes")
    p.add_argument("--residual", default=None,
                   help=f"learn a bounded residual over this registered policy ({policy_list(residual_base=True)})")
    p.add_argument("--scale", type=float, default=None,
                   help="bound of the learned action, a fraction of the torque limits (default: the hyperparameter "
                        "file's residual_scale, else 0.2, with --residual; its action_scale, else 1, without)")
    p.add_argument("--device", default="auto", help="torch device: auto, cpu, cuda, cuda:N")
    p.add_argument("--out", default="runs", help="run folders go to OUT/<name>/<env>_<seed>/")
    p.add_argument("--robust", action="store_true",
                   help="the robust kind (robust-<algo>): train under randomized plant and perturbations and against "
                        "the worst-case disturbance search (the hyperparameter file's robust: entry)")
    p.add_argument("--resume", action="store_true", help="continue from the last checkpoint to the same total steps")
    p.add_argument("--override", action="store_true",
                   help="with --resume: continue with hyperparameters that differ from the run's config.yml (applied "
                        "to the loaded model and recorded there); without it a changed configuration is refused")
    p.add_argument("--checkpoint-freq", type=positive_int, default=10000, help="env steps between checkpoints")
    p.add_argument("--eval-freq", type=int, default=50000,
                   help="steps between learning-curve points (learning_curve.csv/.png in the run folder; 0: only the end)")
    p.add_argument("--eval-episodes", type=positive_int, default=3, help="fixed-seed episodes per learning-curve point")
    p.add_argument("--hyperparams", default=None, help="a YAML file instead of train/hyperparams/<algo>.yml")
    p.add_argument("--params", "-params", nargs="+", default=None, metavar="KEY:VALUE",
                   help="hyperparameters over the file's entry, each value read as YAML (rl-baselines3-zoo's "
                        "-params): e.g. --params n_envs:8 train_freq:1 'policy_kwargs:{net_arch: [256, 256]}'")
    p.add_argument("--torch-threads", type=positive_int, default=1,
                   help="torch threads of this run (recorded in train.json; 1 suits the small MLPs and runs side by "
                        "side; a lone run of 256x256 networks gains from 2)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_train)

    from .sweep import __doc__ as sweep_doc

    p = sub.add_parser("sweep", help="a grid of train-and-evaluate jobs from a YAML file, locally or on Ray",
                       formatter_class=HELP, description="A grid of train-and-evaluate jobs. The sweep file's format "
                       "(example: examples/sweep.yml):\n\n" + sweep_doc.split("::", 1)[1].split('"""')[0].rstrip())
    p.add_argument("file", help="the sweep file (YAML)")
    p.add_argument("--backend", default="local", help="local (process pool) or ray")
    p.add_argument("--address", default=None, help="Ray cluster address (default: start a local instance)")
    p.add_argument("--workers", type=positive_int, default=None, help="parallel jobs (default: the CPU count)")
    p.add_argument("--refresh", action="store_true",
                   help="retrain finished runs whose stored configuration differs (else they are refused)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=cmd_sweep)
