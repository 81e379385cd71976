"""Train a stable-baselines3 agent on a robustarms environment (``robustarms train``).

Read top to bottom: hyperparameters from ``hyperparams/<algo>.yml`` (the env's entry over
``default``), a vectorised training environment with the environment's own randomization (load,
disturbance), optionally the residual wrapper over an analytic policy, the SB3 model, periodic
checkpoints, and the run folder ``<out>/<name>/<env>_<seed>/`` holding ``model.zip``, ``config.yml``,
``command.txt``, ``train.json`` (steps, wall time), ``checkpoints/`` and TensorBoard logs in ``tb/``.
``resume=True`` continues from the last checkpoint to the same total number of steps.
"""

from __future__ import annotations

import contextlib
import copy
import json
import os
import re
import shlex
import sys
import time
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

import robustarms.envs as E
from robustarms.baselines import policy_names
from robustarms.baselines.agent_inputs import AgentInputs
from robustarms.envs.observation import ObsLayout
from robustarms.envs.task_spec import TaskSpec

from . import ALGOS
from .config import RunConfig
from .residual import DEFAULT_SCALE, check_scale
from .robust import check_robust
from .shaping import (
    ActionRepeat,
    FeatureVecEnv,
    NominalEpisodes,
    TrainingReward,
    check_features,
    check_nominal_fraction,
    check_reward,
)
from .speedups import apply_all as apply_speedups

SB3_LEARNING_STARTS = 100  # SB3's default for SAC and TD3
HYPERPARAMS = Path(__file__).with_name("hyperparams")


def load_hyperparams(algo: str, env_id: str, path: str | os.PathLike | None = None) -> dict:
    """The env's entry of ``<algo>.yml`` over its ``default`` entry (a shallow merge); a missing,
    unreadable or malformed file is refused with its name."""
    if algo not in ALGOS:
        raise ValueError(f"unknown algorithm {algo!r}; valid: {', '.join(ALGOS)}")
    path = Path(path) if path is not None else HYPERPARAMS / f"{algo}.yml"
    if not path.is_file():
        raise ValueError(f"hyperparameter file {str(path)!r} does not exist")
    try:
        with open(path, encoding="utf-8") as f:
            table = yaml.safe_load(f) or {}
    except (yaml.YAMLError, UnicodeDecodeError) as e:
        raise ValueError(f"hyperparameter file {str(path)!r} is not valid YAML: {' '.join(str(e).split())}") from None
    if not isinstance(table, dict):
        raise ValueError(f"hyperparameter file {str(path)!r}: expected a mapping of env ids (and 'default') to "
                         f"hyperparameters, found a {type(table).__name__}")
    if env_id not in table and "default" not in table:
        raise ValueError(f"{path}: no entry for {env_id!r} and no 'default' entry")
    for key in ("default", env_id):
        if table.get(key) is not None and not isinstance(table[key], dict):
            raise ValueError(f"{path}: the entry {key!r} must be a mapping of hyperparameters, found {table[key]!r}")
    hp = dict(table.get("default") or {})
    hp.update(table.get(env_id) or {})
    return hp


def parse_params(items: list[str] | None) -> dict:
    """``--params`` items (rl-baselines3-zoo's ``-params``): ``key:value``, each value read as YAML, so
    ``train_freq:1``, ``ent_coef:auto_0.01`` and ``policy_kwargs:{net_arch: [256, 256]}`` are what the file
    would say. A malformed or repeated item is refused naming it."""
    params = {}
    for item in items or []:
        key, sep, text = item.partition(":")
        key = key.strip()
        if not sep or not key or not text.strip():
            raise ValueError(f"--params items are key:value (e.g. train_freq:1), found {item!r}")
        if key in params:
            raise ValueError(f"--params gives {key!r} twice ({item!r}); give each key once")
        try:
            params[key] = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise ValueError(f"--params {item!r}: the value is not valid YAML: {' '.join(str(e).split())}") from None
        if isinstance(params[key], str) and re.fullmatch(r"[-+]?\d+(\.\d*)?[eE][-+]?\d+", params[key].strip()):
            params[key] = float(params[key])  # PyYAML (YAML 1.1) reads 3e-4 as a string; typed here it means the number
    return params


def check_params(params: dict | None) -> dict:
    """Keys over the hyperparameter file's entry (``--params``; a sweep's ``params``): string keys, and not
    ``residual`` (a residual run's own keys are given as plain keys here, they apply over it too)."""
    if params is None:
        return {}
    if not isinstance(params, dict) or not all(isinstance(k, str) and k for k in params):
        raise ValueError(f"params must be a mapping of hyperparameter names to values, found {params!r}")
    if "residual" in params:
        raise ValueError("params cannot hold 'residual' (the file's residual-run entry): give its keys as plain "
                         "keys, they apply over the entry of whichever run this is")
    return dict(params)


def _typed(hp: dict, key: str, default, kind: str):
    """``hp[key]`` (popped) checked as ``kind`` (bool, positive int, number >= 0, mapping)."""
    v = hp.pop(key, default)
    ok = {"bool": isinstance(v, bool),
          "positive int": isinstance(v, int) and not isinstance(v, bool) and v >= 1,
          "number": v is None or (isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) and v >= 0),
          "mapping": v is None or isinstance(v, dict)}[kind]
    if not ok:
        raise ValueError(f"hyperparameter {key} must be a {'number >= 0' if kind == 'number' else kind}, found {v!r}")
    return v


def _entry(algo: str, env_id: str, hyperparams: str | None, residual: str | None, params: dict | None) -> dict:
    """The run's hyperparameters before they are split: the file's entry, its ``residual`` keys over it
    for a residual run, and ``params`` over both."""
    params = check_params(params)
    hp = load_hyperparams(algo, env_id, hyperparams)
    # keys under residual: replace the entry's own for residual runs (a residual's inputs can differ)
    overrides = _typed(hp, "residual", None, "mapping") or {}
    if residual:
        hp.update(overrides)
    hp.update(params)  # last: an A/B arm is the package entry with these keys changed, nothing else
    return hp


def plan(algo: str, env_id: str, timesteps: int | None = None, seed: int = 0, residual: str | None = None,
         scale: float | None = None, device: str = "auto", hyperparams: str | None = None,
         stored: dict | None = None, robust: bool = False, params: dict | None = None) -> RunConfig:
    """The whole configuration of a run (``config.yml``), resolved and checked before anything is built:
    the hyperparameter file's entry (``params`` over it) split into the environment, action, input and reward
    choices and the algorithm's own arguments. ``stored`` (a resumed run's config) gives the total when
    ``timesteps`` is None."""
    E.check_id(env_id)
    bases = policy_names(residual_base=True)
    if residual is not None and residual not in bases:
        raise ValueError(f"--residual must name a registered policy ({', '.join(bases)}), found {residual!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, found {seed!r}")
    hp = _entry(algo, env_id, hyperparams, residual, params)
    n_timesteps = _typed(hp, "n_timesteps", 100000, "positive int")
    # a resumed run keeps its own total unless --timesteps extends it (not the hyperparameter file's)
    total = timesteps if timesteps is not None else stored["timesteps"] if stored else n_timesteps
    if isinstance(total, bool) or not isinstance(total, (int, np.integer)) or total < 1:
        raise ValueError(f"timesteps must be an integer >= 1, found {total!r}")
    robust_spec = check_robust(hp.pop("robust", None))  # the robust kind's settings: checked always, used with --robust
    config = {"algo": algo, "env_id": env_id, "seed": int(seed), "timesteps": int(total), "residual": residual,
              "device": device,
              "n_envs": _typed(hp, "n_envs", 1, "positive int"),
              "stagger": _typed(hp, "stagger", False, "bool"),
              "action_noise_std": _typed(hp, "action_noise_std", None, "number"),
              "normalize_reward": _typed(hp, "normalize_reward", False, "bool"),
              "normalize_obs": _typed(hp, "normalize_obs", False, "bool"),
              "features": check_features(hp.pop("features", "raw")),
              "progress_input": _typed(hp, "progress_input", True, "bool"),
              "action_repeat": _typed(hp, "action_repeat", 1, "positive int"),
              "nominal_fraction": check_nominal_fraction(hp.pop("nominal_fraction", 0.0)),
              "reward": check_reward(hp.pop("reward", None)),
              "robust": robust_spec if robust else None,
              # reward weights etc. for training only (evaluation scores metrics, not the reward)
              "env_kwargs": dict(_typed(hp, "env_kwargs", None, "mapping") or {})}
    # the learned action's bound as a fraction of the torque limits: of the residual, or of a plain agent
    hp_scale = _typed(hp, "residual_scale", None, "number")
    action_scale = _typed(hp, "action_scale", 1.0, "number")
    if not residual:
        scale = action_scale if scale is None else scale
    elif scale is None:
        scale = hp_scale if hp_scale is not None else DEFAULT_SCALE
    config["scale"] = check_scale(scale)
    try:  # the env keywords are the env's to check (unknown or bad values name themselves)
        TaskSpec.make(env_id, **config["env_kwargs"])
    except TypeError as e:
        raise ValueError(f"hyperparameter env_kwargs for {env_id}: {e}") from None
    if config["stagger"] and (config["n_envs"] < 2 or config["robust"] is not None or config["action_repeat"] > 1):
        raise ValueError(f"hyperparameter stagger needs the batched env: n_envs >= 2, no --robust and action_repeat 1 "
                         f"(found n_envs={config['n_envs']}, robust={config['robust'] is not None}, "
                         f"action_repeat={config['action_repeat']})")
    if config["robust"] is not None:  # the robust kind draws every episode's perturbation itself
        config["nominal_fraction"] = 0.0
    schedules(hp)  # a malformed lin_<value> is refused here
    config["hyperparameters"] = hp
    return RunConfig(**config)


SCHEDULED = ("learning_rate", "clip_range")


def schedules(hp: dict) -> dict:
    """``hp`` with rl-baselines3-zoo's linear schedules made callables: ``lin_3e-4`` is 3e-4 at the start
    falling linearly to 0 at the end of training (SB3 calls it with the progress remaining, 1 → 0)."""
    out = dict(hp)
    for key in SCHEDULED:
        v = out.get(key)
        if isinstance(v, str):
            m = re.fullmatch(r"lin_([0-9.]+(?:[eE][-+]?\d+)?)", v)
            if m is None or not np.isfinite(float(m.group(1))) or float(m.group(1)) <= 0:
                raise ValueError(f"hyperparameter {key} must be a number or lin_<number > 0> (a linear schedule), "
                                 f"found {v!r}")
            out[key] = _Linear(float(m.group(1)))
    return out


class _Linear:
    """A linear schedule (picklable, so SB3 can save it with the model)."""

    def __init__(self, start: float):
        self.start = start

    def __call__(self, progress_remaining: float) -> float:
        return self.start * progress_remaining


def policy_name(algo: str, residual: str | None, robust: bool = False) -> str:
    return ("robust-" if robust else "") + (f"residual-{algo}" if residual else algo)


def run_folder(out: str, algo: str, env_id: str, seed: int, residual: str | None = None, robust: bool = False) -> Path:
    return Path(out) / policy_name(algo, residual, robust) / f"{env_id.split('/')[-1]}_{seed}"


def latest_checkpoint(folder: Path) -> Path | None:
    """The readable checkpoint with the most steps (``model_<steps>_steps.zip``), or None. A newer one
    that is not a whole zip archive (a write cut short by a crash or a full disk) is passed over with a
    warning naming it and the one used instead."""
    found = sorted(((int(m.group(1)), p) for p in folder.glob("model_*_steps.zip")
                    if (m := re.match(r"model_(\d+)_steps", p.stem))), reverse=True)
    bad = []
    for _, p in found:
        if _readable_zip(p):
            if bad:
                warnings.warn(f"checkpoint{'s' if len(bad) > 1 else ''} {', '.join(map(str, bad))} "
                              f"{'are' if len(bad) > 1 else 'is'} unreadable (cut short?); resuming from {p}", stacklevel=2)
            return p
        bad.append(p)
    if bad:
        warnings.warn(f"no readable checkpoint in {folder}: {', '.join(map(str, bad))} are unreadable", stacklevel=2)
    return None


def _readable_zip(path: Path) -> bool:
    import zipfile

    try:
        with zipfile.ZipFile(path) as z:
            return z.testzip() is None
    except (OSError, zipfile.BadZipFile):
        return False


def make_train_env(config: RunConfig, n_envs: int | None = None, vec_env: str = "auto"):
    """The training VecEnv of ``config`` (``n_envs``: another count of instances, for the bench): with
    ``n_envs > 1`` (``vec_env="auto"``) the batched env
    (:class:`~robustarms.train.vec_env.BatchedVecEnv` under ``VecMonitor``, the N instances in one
    physics call), else a ``DummyVecEnv`` of monitored single envs (``vec_env="dummy"`` forces it; they
    give the same transitions). ``normalize_reward`` wraps it in VecNormalize on rewards only (the
    tracking reward reaches −1e6 per episode early on). ``reward`` adds the precision terms of
    :class:`~robustarms.train.shaping.TrainingReward`; ``features`` and ``normalize_obs`` make what the
    agent sees (:mod:`robustarms.baselines.agent_inputs`; VecNormalize on observations; ``progress_input=False``
    holds the phase progress at 0). ``robust``
    (the robust kind's settings) trains on :class:`~robustarms.train.robust.RandomizedEnv` instances, always
    single envs (each episode may rebuild its plant). ``stagger`` spreads the batched env's instances
    over the episode (:class:`~robustarms.train.vec_env.BatchedVecEnv`); it needs the batched env.
    ``action_repeat`` > 1 (:class:`~robustarms.train.shaping.ActionRepeat`) plays each action for that many
    control steps, on single envs: an instance of the batched env cannot stop mid-repeat where its
    episode ends. ``nominal_fraction`` runs that share of the episodes at the benchmark's nominal conditions
    (:class:`~robustarms.train.shaping.NominalEpisodes`; not with ``robust``)."""
    from stable_baselines3.common.vec_env import VecNormalize

    c = config
    n_envs = c.n_envs if n_envs is None else n_envs
    if vec_env not in ("auto", "dummy", "batched"):
        raise ValueError(f"vec_env must be auto, dummy or batched, found {vec_env!r}")
    if c.action_repeat > 1 and vec_env == "batched":
        raise ValueError(f"action_repeat {c.action_repeat} needs single envs (vec_env auto or dummy), found vec_env='batched'")
    batched = c.robust is None and c.action_repeat == 1 and (vec_env == "batched" or (vec_env == "auto" and n_envs > 1))
    if c.nominal_fraction and c.robust is not None:
        raise ValueError(f"nominal_fraction {c.nominal_fraction} cannot be used with robust randomization")
    if c.stagger and not batched:
        raise ValueError("stagger needs the batched env: n_envs > 1, no robust randomization and action_repeat 1 "
                         f"(found n_envs={n_envs}, vec_env={vec_env!r}, robust={c.robust is not None}, "
                         f"action_repeat={c.action_repeat})")
    venv = _instances(c, n_envs, batched)
    venv.seed(c.seed)
    n = ObsLayout.of_size(venv.observation_space.shape[0]).n
    if c.reward is not None and any(v for k, v in check_reward(c.reward).items() if k != "bonus_width_deg"):
        venv = TrainingReward(venv, n, c.reward, c.action_repeat)
    if c.features != "raw" or not c.progress_input:
        dt = TaskSpec.make(c.env_id, **(c.env_kwargs or {})).dt
        venv = FeatureVecEnv(venv, AgentInputs(n, check_features(c.features), dt, progress=c.progress_input,
                                               action_repeat=c.action_repeat))
    if c.normalizing:
        venv = VecNormalize(venv, norm_obs=bool(c.normalize_obs), norm_reward=bool(c.normalize_reward), gamma=c.gamma)
    return venv


def _instances(c: RunConfig, n_envs: int, batched: bool):
    """The training instances before the input and reward wrappers: the batched env (under VecMonitor), or
    a DummyVecEnv of monitored single envs (the robust kind's randomized ones, or plain)."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    from robustarms.baselines import make_policy

    from .residual import ResidualWrapper
    from .vec_env import BatchedVecEnv

    env_id, residual, scale, env_kwargs = c.env_id, c.residual, c.scale, c.env_kwargs

    def single(env, plant):
        """One training env: the nominal episodes, the residual (or scaled) action over ``plant``'s base law,
        the repeat, the monitor."""
        if c.nominal_fraction:
            env = NominalEpisodes(env, c.nominal_fraction)
        if residual or scale != 1.0:
            env = ResidualWrapper(env, make_policy(residual, plant) if residual else None, scale)
        return Monitor(ActionRepeat(env, c.action_repeat) if c.action_repeat > 1 else env)

    if c.robust is not None:
        from .robust import RandomizedEnv

        def make():
            env = RandomizedEnv(env_id, env_kwargs, c.robust["probability"], c.robust["adversary_fraction"])
            return single(env, env.env)

        return DummyVecEnv([make] * n_envs)
    if batched:
        base = make_policy(residual, TaskSpec.make(env_id, **(env_kwargs or {}))) if residual else None
        return VecMonitor(BatchedVecEnv(env_id, n_envs, base, scale, env_kwargs, stagger=c.stagger,
                                        nominal_fraction=c.nominal_fraction))

    def make():
        env = gym.make(env_id, **(env_kwargs or {}))
        return single(env, env)

    return DummyVecEnv([make] * n_envs)


def agent_inputs(venv, env_id: str, env_kwargs: dict, features: str, normalize_obs: bool, progress_input: bool = True,
                 action_repeat: int = 1):
    """The :class:`AgentInputs` of a training VecEnv: its features and (``normalize_obs``) the current
    VecNormalize statistics, as evaluation will apply them."""
    from stable_baselines3.common.vec_env import VecNormalize

    env = TaskSpec.make(env_id, **(env_kwargs or {}))
    stats = venv.obs_rms if normalize_obs and isinstance(venv, VecNormalize) else None
    return AgentInputs(env.n, features, env.dt, None if stats is None else stats.mean.copy(),
                       None if stats is None else stats.var.copy(),
                       venv.clip_obs if stats is not None else 10.0, venv.epsilon if stats is not None else 1e-8,
                       progress_input, action_repeat)


def _stored_config(run: Path) -> dict | None:
    path = run / "config.yml"
    if not path.exists():
        return None
    try:
        config = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except yaml.YAMLError as e:
        raise ValueError(f"{path} is not a readable run configuration ({e}); not resuming over it") from None
    return config if isinstance(config.get("timesteps"), int) else None


def _resume_point(run: Path):
    """``(steps, model path, VecNormalize statistics or None)`` of the newest saved state of a run: its
    newest checkpoint, or its finished ``model.zip`` when that has at least as many steps (a run shorter
    than the checkpoint frequency has only that). None when there is neither.

    An off-policy checkpoint with its replay buffer beside it wins over a newer ``model.zip``, which never has
    one: a run stopped by a signal writes ``model.zip`` at the steps it reached, and resuming from it would
    refill the buffer from scratch (another algorithm from there on; measured 2026-12-21: an APA-v1 SAC run
    stopped at 73 144 steps resumed from its model.zip and warned so, its 70 000-step checkpoint's buffer unused).
    At most one checkpoint interval of steps is trained again."""
    found = []
    ckpt = latest_checkpoint(run / "checkpoints") if (run / "checkpoints").exists() else None
    if ckpt is not None:
        steps = int(re.match(r"model_(\d+)_steps", ckpt.stem).group(1))
        stats = ckpt.with_name(f"model_vecnormalize_{steps}_steps.pkl")
        found.append((steps, ckpt, stats if stats.exists() else None))
        if ckpt.with_name(f"model_replay_buffer_{steps}_steps.pkl").exists():
            return found[0]
    if (run / "model.zip").exists() and (run / "train.json").exists():
        steps = int(json.loads((run / "train.json").read_text())["steps"])
        stats = run / "vecnormalize.pkl"
        found.append((steps, run / "model.zip", stats if stats.exists() else None))
    return max(found, key=lambda f: f[0]) if found else None


class _Wall:
    """A run's training wall: this process's time since ``done`` steps, plus ``prior``, the wall that trained
    the state it resumed from (None: not recorded, so the wall counts from ``done``)."""

    def __init__(self, done: int, prior: float | None):
        self.done, self.prior, self.start = done, prior, time.perf_counter()

    def now(self) -> float:
        return (self.prior or 0.0) + time.perf_counter() - self.start


WALLS = "wall.json"  # in checkpoints/: {steps: the wall that trained that checkpoint}, so a resumed run's wall is whole


def _prior_wall(run: Path, latest) -> float | None:
    """The wall that trained ``latest`` (a :func:`_resume_point`): 0 for a new run; ``train.json``'s for the
    finished run's last state (``model.zip``, or a checkpoint at its last step: that wall also counts the
    run's finishing work); else the checkpoint's own record in ``checkpoints/wall.json`` (None if none)."""
    if latest is None:
        return 0.0
    path = run / "train.json"
    finished = json.loads(path.read_text()) if path.exists() else {}
    if finished.get("steps") == latest[0]:
        return float(finished.get("wall_s", 0.0))
    path = run / "checkpoints" / WALLS
    recorded = json.loads(path.read_text()) if path.exists() else {}
    return recorded.get(str(latest[0]))


def _checkpoints(save_freq: int, folder: Path, buffers: bool, vecnormalize: bool = False, wall: _Wall | None = None):
    """SB3's CheckpointCallback (with the VecNormalize statistics of each checkpoint when the run
    normalises rewards), keeping only the newest replay buffer (each is tens of MB), and each checkpoint's
    training wall in ``wall.json`` (written after the model, so a checkpoint may lack it, never the reverse
    with a wrong number)."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    class Checkpoints(CheckpointCallback):
        def _on_step(self) -> bool:
            """SB3's checkpoint, each file written to a temporary name and renamed (a crash mid-write
            leaves the older checkpoints whole), the model last: a model_<n>_steps.zip implies its
            buffer and statistics are complete."""
            if self.n_calls % self.save_freq != 0:
                return True
            if buffers and self.model.replay_buffer is not None:
                _saved(Path(self._checkpoint_path("replay_buffer_", extension="pkl")), self.model.save_replay_buffer)
                old = sorted(folder.glob("model_replay_buffer_*_steps.pkl"), key=lambda p: int(re.findall(r"\d+", p.stem)[0]))
                for p in old[:-1]:
                    p.unlink()
            if vecnormalize and self.model.get_vec_normalize_env() is not None:
                _saved(Path(self._checkpoint_path("vecnormalize_", extension="pkl")), self.model.get_vec_normalize_env().save)
            _saved(Path(self._checkpoint_path(extension="zip")), self.model.save)
            if wall is not None:
                path = folder / WALLS
                recorded = json.loads(path.read_text()) if path.exists() else {}
                recorded[str(self.num_timesteps)] = wall.now()
                _atomic(path, json.dumps(recorded))
            return True

    return Checkpoints(save_freq=save_freq, save_path=str(folder), name_prefix="model", save_replay_buffer=buffers,
                       save_vecnormalize=vecnormalize)


def _saved(path: Path, save) -> None:
    """``save(path)`` through a temporary file in the same folder (same suffix: SB3 adds none) renamed over it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".tmp-{path.name}")
    save(str(tmp))
    os.replace(tmp, path)


class _Progress:
    """A tqdm bar as an SB3 callback (SB3's own bar needs ``rich``)."""

    def __new__(cls, total: int, initial: int, enabled: bool):
        from stable_baselines3.common.callbacks import BaseCallback
        from tqdm.auto import tqdm

        class Bar(BaseCallback):
            def _on_training_start(self):
                self.bar = tqdm(total=total, initial=initial, unit="step", disable=not enabled, desc="train")

            def _on_step(self):
                self.bar.update(self.num_timesteps - self.bar.n)
                return True

            def _on_training_end(self):
                self.bar.close()

        return Bar()


def train(algo: str, env_id: str, timesteps: int | None = None, seed: int = 0, residual: str | None = None,
          scale: float | None = None, device: str = "auto", out: str = "runs", resume: bool = False,
          checkpoint_freq: int = 10000, hyperparams: str | None = None, progress: bool = True,
          eval_freq: int = 50000, eval_episodes: int = 3, robust: bool = False, override: bool = False,
          params: dict | None = None, torch_threads: int = 1) -> Path:
    """Train (or resume) one agent; returns its run folder. Every ``eval_freq`` steps (0: only at the
    end) the agent is scored on ``eval_episodes`` fixed seeds into the run's learning curve
    (:mod:`.curves`). Everything is checked before a run folder is made; Ctrl-C saves the model as it
    is (``model.zip``, a resumable end state) and then stops.

    The run folder is locked while it trains (:func:`run_lock`): a second process training into it is
    refused. ``resume`` refuses a configuration that differs from the stored one (the total steps
    aside) unless ``override``, which applies the new values to the loaded model. A finished run
    resumed with no new total is reported complete and left as it is. ``params`` are hyperparameters over
    the file's entry (``--params``, :func:`parse_params`), resolved into ``config.yml`` like the file's.
    ``torch_threads`` is where the run computes, not what it learns (only the order of float sums changes), so it
    is recorded in ``train.json`` (the finishing process's), not in ``config.yml``."""
    for name, v, low in (("eval_freq", eval_freq, 0), ("eval_episodes", eval_episodes, 1),
                         ("checkpoint_freq", checkpoint_freq, 1), ("torch_threads", torch_threads, 1)):
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise ValueError(f"{name} must be an integer >= {low}, found {v!r}")
    check_device(device)
    run = run_folder(out, algo, env_id, seed, residual, robust) if algo in ALGOS else None
    stored = _stored_config(run) if resume and run is not None else None
    config = plan(algo, env_id, timesteps, seed, residual, scale, device, hyperparams, stored, robust, params)
    with run_lock(run):
        changed = _check_unchanged(run, stored, config, override) if resume else []
        latest = _check_resumable(run, config.timesteps, resume, explicit=timesteps is not None)
        if resume and timesteps is None and latest[0] >= config.timesteps:
            print(f"{run} is complete: {latest[0]} steps of the {config.timesteps} planned; nothing to train "
                  f"(--timesteps N extends it)", file=sys.stderr)
            return run
        _say_rounding(config)
        return _train(run, config, latest, changed if override else [], resume, checkpoint_freq, progress,
                      eval_freq, eval_episodes, torch_threads)


def _train(run: Path, config: RunConfig, latest, override: list[str], resume: bool, checkpoint_freq: int,
           progress: bool, eval_freq: int, eval_episodes: int, torch_threads: int) -> Path:
    algo, env_id, device = config.algo, config.env_id, config.device
    learning_starts = int(config.hyperparameters.get("learning_starts", SB3_LEARNING_STARTS))  # off-policy runs only
    if algo in ("sac", "td3") and config.timesteps <= learning_starts:
        warnings.warn(f"{algo}: {config.timesteps} timesteps do not exceed learning_starts="
                      f"{learning_starts}; the run will make no gradient step", stacklevel=2)
    import torch

    # 1 by default: small MLPs gain nothing from more, and side-by-side runs do not oversubscribe; AAP-v1's 256x256
    # SAC alone measured 10.2k decisions/min at 1 thread, 15.1k at 2 (docs/training.md)
    torch.set_num_threads(torch_threads)
    venv = make_train_env(config)
    normalizing = config.normalizing
    if latest is not None and normalizing and latest[2] is not None:  # the statistics saved with that state
        from stable_baselines3.common.vec_env import VecNormalize

        venv = VecNormalize.load(str(latest[2]), venv.venv)
    custom = _overrides(config, override)
    model = (_load_model(algo, latest[1], venv, device, run, learning_starts, custom) if latest
             else _new_model(algo, config, venv, run))
    apply_speedups(model, venv)
    for k, v in custom.items():  # config.yml records these: check that the model took them
        if isinstance(v, (int, float)) and getattr(model, k, v) != v:
            raise ValueError(f"--override: {algo} did not take {k}={v!r} (it kept {getattr(model, k)!r})")
    run.mkdir(parents=True, exist_ok=True)
    _write_config(run, config, resume)
    wall = _Wall(int(model.num_timesteps), _prior_wall(run, latest))
    done = wall.done
    inputs = None if config.plain_inputs else (lambda: agent_inputs(model.get_env(), env_id, config.env_kwargs,
                                                                    config.features, config.normalize_obs,
                                                                    config.progress_input, config.action_repeat))
    callbacks = _callbacks(config, run, checkpoint_freq, hasattr(model, "replay_buffer"), normalizing, progress,
                           wall, eval_freq, eval_episodes, inputs)
    try:
        if config.timesteps > done:
            model.learn(total_timesteps=config.timesteps - done, reset_num_timesteps=False, callback=callbacks,
                        tb_log_name="tb")
    except KeyboardInterrupt:  # keep what was learned: the saved state resumes from here
        _finish(run, model, venv, config, normalizing, inputs, wall, torch_threads)
        raise
    _finish(run, model, venv, config, normalizing, inputs, wall, torch_threads)
    return run


def check_device(device: str) -> None:
    """Refuse a torch device this machine lacks, before any work (torch itself would fall back or fail late)."""
    if not isinstance(device, str) or not re.fullmatch(r"auto|cpu|cuda(:\d+)?|mps", device):
        raise ValueError(f"--device must be auto, cpu, cuda, cuda:N or mps, found {device!r}")
    if device.startswith("cuda") or device == "mps":
        import torch

        if device == "mps" and not torch.backends.mps.is_available():
            raise ValueError("--device mps: this torch has no MPS device; use --device cpu or auto")
        if device.startswith("cuda"):
            count = torch.cuda.device_count() if torch.cuda.is_available() else 0
            index = int(device.split(":")[1]) if ":" in device else 0
            if index >= count:
                raise ValueError(f"--device {device}: this machine has {count} CUDA device{'s' if count != 1 else ''} "
                                 f"visible to torch {torch.__version__}; use --device cpu or auto")


@contextlib.contextmanager
def run_lock(run: Path | None):
    """Hold the run folder's lock while a run trains; a second holder is refused with the holder's pid.
    The lock is an ``flock`` on a file named after the folder's resolved path in the temporary directory
    (not in the run folder: nothing is made there before every check has passed), so it covers the
    processes of one machine. The kernel drops it when the process ends however it ends: no stale lock
    survives a crash."""
    if run is None:
        yield
        return
    import fcntl
    import hashlib
    import tempfile

    key = hashlib.sha1(os.path.realpath(run).encode()).hexdigest()[:16]
    folder = Path(tempfile.gettempdir()) / "robustarms-run-locks"
    folder.mkdir(exist_ok=True)
    fd = os.open(folder / f"{key}.lock", os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise ValueError(f"{run} is being trained by another process (pid {holder}); wait for it to finish, "
                             f"or train into another --out or --seed") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # closing releases the lock


# what --resume may change without --override: the total (to extend a run) and where it runs
RESUMABLE_CHANGES = {"timesteps", "device"}
# keys of config.yml that a loaded model cannot take (its network, its own seed) or that no value overrides
NOT_OVERRIDABLE = {"algo", "env_id", "seed", "residual", "robust", "features", "progress_input", "action_repeat",
                   "normalize_obs", "normalize_reward", "scale"}


def _check_unchanged(run: Path, stored: dict | None, config: RunConfig, override: bool) -> list[str]:
    """The keys of ``config`` that differ from the resumed run's stored configuration (hyperparameters
    key by key). Refused unless ``override``; keys no loaded model can take are refused always."""
    if stored is None:
        return []
    from .sweep import _differences

    config = config.to_dict()
    changed = [k for k in _differences(stored, config) if k not in RESUMABLE_CHANGES]
    if "hyperparameters" in changed:
        old, new = stored.get("hyperparameters") or {}, config["hyperparameters"]
        changed.remove("hyperparameters")
        changed += [f"hyperparameters.{k}" for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k)]
    if not changed:
        return []
    listed = ", ".join(f"{k} ({_get(stored, k)!r} -> {_get(config, k)!r})" for k in changed)
    fixed = [k for k in changed if k in NOT_OVERRIDABLE or k == "hyperparameters.policy_kwargs"]
    if fixed:
        raise ValueError(f"--resume {run}: {', '.join(fixed)} cannot change in a resumed run (the saved model was "
                         f"built with the stored values); changed: {listed}; train a new run instead")
    if not override:
        raise ValueError(f"--resume {run}: the configuration differs from the stored config.yml: {listed}; pass "
                         f"--override to continue with the new values, or resume with the stored ones")
    return changed


def _get(config: dict, dotted: str):
    head, _, key = dotted.partition(".")
    return (config.get(head) or {}).get(key) if key else config.get(head)


def _overrides(config: RunConfig, changed: list[str]) -> dict:
    """SB3 ``custom_objects`` setting the overridden algorithm hyperparameters on the loaded model
    (environment-side keys take effect by the env being built from the new configuration)."""
    hp = schedules(dict(config.hyperparameters))
    return {k.split(".", 1)[1]: hp[k.split(".", 1)[1]] for k in changed
            if k.startswith("hyperparameters.") and k.split(".", 1)[1] in hp}


def _say_rounding(config: RunConfig) -> None:
    """PPO collects whole rollouts of n_steps × n_envs: say so when the total is not a multiple."""
    if config.algo != "ppo":
        return
    rollout = int(config.hyperparameters.get("n_steps", 2048)) * config.n_envs
    total = config.timesteps
    if total % rollout:
        up = -(-total // rollout) * rollout
        print(f"ppo: {total} steps round up to {up}, whole rollouts of n_steps x n_envs = {rollout} steps",
              file=sys.stderr)


def _check_resumable(run: Path, total: int, resume: bool, explicit: bool = True):
    """The state to resume from (see :func:`_resume_point`), or None for a new run; refuses what cannot
    be resumed or would be overwritten. A total below the steps done is refused only where the user gave
    it (``explicit``): the stored total of a finished run can be below them (PPO rounds up to whole rollouts)."""
    latest = _resume_point(run) if resume else None
    if resume and latest is None:
        raise ValueError(f"--resume: no checkpoint in {run / 'checkpoints'} and no finished model.zip in {run}")
    if resume and explicit and total < latest[0]:
        raise ValueError(f"--timesteps {total} is below the {latest[0]} steps {run} has done already; "
                         f"resume to at least {latest[0]}")
    if not resume and (run / "model.zip").exists():
        raise ValueError(f"{run} already holds a trained model; pass --resume, another --seed or another --out")
    return latest


def _load_model(algo: str, path: Path, venv, device: str, run: Path, learning_starts: int, custom: dict | None = None):
    import stable_baselines3 as sb3

    try:
        model = getattr(sb3, algo.upper()).load(path, env=venv, device=device, tensorboard_log=str(run / "tb"),
                                                custom_objects=custom or None)
    except Exception as e:  # noqa: BLE001 - any failure to read it means it is not usable
        raise ValueError(f"checkpoint {path} is corrupted or unreadable ({type(e).__name__}: {e}); "
                         f"not retraining over it") from e
    buffer = path.with_name(path.stem.replace("model_", "model_replay_buffer_") + ".pkl")
    if hasattr(model, "load_replay_buffer") and buffer.exists():
        model.load_replay_buffer(buffer)
    elif hasattr(model, "load_replay_buffer"):
        # no saved buffer (a finished model.zip, as the shipped folders keep): refill learning_starts
        # transitions before the first update, as a new run does, rather than draw each batch from the
        # buffer's first few transitions. Neither keeps a tuned agent: resumed so on a changed training
        # mix, the shipped PAP SAC's curve went 0.41° → 2.97° RMS in 100k steps (3.47° without the refill)
        warnings.warn(f"{algo}: no replay buffer beside {path}; collecting {learning_starts} transitions before "
                      f"the first update", stacklevel=3)
        model.learning_starts = int(model.num_timesteps) + learning_starts
    return model


def _new_model(algo: str, config: RunConfig, venv, run: Path):
    import stable_baselines3 as sb3
    from stable_baselines3.common.noise import NormalActionNoise

    # a copy: SB3 writes into the policy_kwargs it is given (use_sde), and config.yml must stay the plan
    hp, extra = schedules(copy.deepcopy(config.hyperparameters)), {}
    if config.action_noise_std is not None:
        n = venv.action_space.shape[0]
        extra["action_noise"] = NormalActionNoise(np.zeros(n), float(config.action_noise_std) * np.ones(n))
    try:  # bad hyperparameters, types or device fail here, before a run folder exists
        return getattr(sb3, algo.upper())(env=venv, seed=config.seed, device=config.device,
                                          tensorboard_log=str(run / "tb"), verbose=0, **hp, **extra)
    except (TypeError, ValueError, RuntimeError, AssertionError) as e:
        given = ", ".join(f"{k}={v!r}" for k, v in hp.items())
        raise ValueError(f"{algo} cannot be built with these hyperparameters ({given}, device={config.device!r}): "
                         f"{type(e).__name__}: {e}") from None


def _write_config(run: Path, config: RunConfig, resume: bool) -> None:
    _atomic(run / "config.yml", yaml.safe_dump(config.to_dict(), sort_keys=False))
    command = (" ".join(shlex.quote(a) for a in ["robustarms"] + sys.argv[1:])
               if os.path.basename(sys.argv[0]).startswith("robustarms") else f"train({config.to_dict()})")
    history = (run / "command.txt").read_text(encoding="utf-8") if resume and (run / "command.txt").exists() else ""
    _atomic(run / "command.txt", history + command + "\n")  # every command that trained this run, in order


def _callbacks(config: RunConfig, run: Path, checkpoint_freq: int, buffers: bool, normalizing: bool, progress: bool,
               wall: _Wall, eval_freq: int, eval_episodes: int, inputs):
    from stable_baselines3.common.callbacks import CallbackList

    from .curves import learning_curve_callback

    name = policy_name(config.algo, config.residual, config.robust is not None)
    curve = learning_curve_callback(config.env_id, config.env_kwargs, config.residual, config.scale,
                                    eval_freq if eval_freq > 0 else 2**62, eval_episodes, run,
                                    f"{name} on {config.env_id}, seed {config.seed}", inputs)
    callbacks = [_checkpoints(max(1, checkpoint_freq // config.n_envs), run / "checkpoints", buffers, normalizing, wall),
                 _Progress(config.timesteps, wall.done, progress), curve]
    rb = config.robust
    if rb is not None and rb["adversary_every"] > 0 and rb["adversary_fraction"] > 0:
        from .robust import adversary_callback

        callbacks.append(adversary_callback(config.env_id, config.env_kwargs, rb["adversary_every"],
                                            rb["population"], rb["iterations"], lambda: curve.policy(), config.seed,
                                            run))
    return CallbackList(callbacks)


def _finish(run: Path, model, venv, config: RunConfig, normalizing: bool, inputs, wall: _Wall,
            torch_threads: int) -> None:
    """The run folder's end state: model, statistics, inputs, how to load it, and the wall time."""
    tmp = run / ".model.tmp.zip"
    model.save(tmp)
    os.replace(tmp, run / "model.zip")
    if normalizing:  # the statistics, for --resume (evaluation reads inputs.json)
        venv.save(str(run / "vecnormalize.pkl"))
    if inputs is not None:  # what the agent sees, for load_policy
        _atomic(run / "inputs.json", json.dumps(inputs().to_dict()) + "\n")
    residual, scale, robust = config.residual, config.scale, config.robust is not None
    kind = "robust" if robust else "residual" if residual else "rl"
    for name, text in (("algo.txt", config.algo), ("kind.txt", kind),
                       ("name.txt", policy_name(config.algo, residual, robust))):
        _atomic(run / name, text + "\n")
    if residual or scale != 1.0:
        _atomic(run / "residual.json", json.dumps({"base": residual, "scale": scale}) + "\n")
    record = {"steps": int(model.num_timesteps), "wall_s": wall.now(), "resumed_from": wall.done,
              "finished_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "torch_threads": torch_threads}
    if wall.prior is None:  # resumed from a checkpoint written before checkpoints recorded the wall
        record["wall_counts_from"] = wall.done
    _atomic(run / "train.json", json.dumps(record, indent=2))


def _atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)
