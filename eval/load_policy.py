"""One resolver for every command: a registered policy by name, a shipped agent by name, or a saved
SB3 model by path."""

from __future__ import annotations

import json
import os
import zipfile

import numpy as np

from robustarms.baselines import make_policy, policy_entry, policy_names, sb3_predict
from robustarms.baselines.agent_inputs import AgentInputs, AgentPolicy
from robustarms.baselines.registry import refuse_non_finite
from robustarms.baselines.residual import ResidualPolicy
from robustarms.envs.task_spec import task_of
from robustarms.extras import require

SB3_ALGOS = ("PPO", "SAC", "TD3")


class LoadedPolicy:
    """A policy with SB3's ``predict`` plus the ``name`` and ``kind`` a leaderboard row needs."""

    def __init__(self, policy, name: str, kind: str):
        self.policy, self.name, self.kind = policy, name, kind

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        refuse_non_finite(observation, f"policy {self.name!r}")
        return sb3_predict.predict(self.policy, observation, deterministic, state, episode_start)

    def __getattr__(self, item):  # design_signals, designs, … of the analytic policies
        return getattr(self.policy, item)


def models_folder() -> str:
    """Where shipped agents live: ``$ROBUSTARMS_MODELS``, else ``models/`` of the source tree, else ./models."""
    if os.environ.get("ROBUSTARMS_MODELS"):
        return os.environ["ROBUSTARMS_MODELS"]
    here = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "models")
    return here if os.path.isdir(here) else "models"


def shipped_agents(env_id: str) -> list[str]:
    """Names of the shipped agents of ``env_id`` (``models/<env>/<name>/model.zip``)."""
    d = os.path.join(models_folder(), env_id.split("/")[-1])
    return sorted(n for n in os.listdir(d) if os.path.isfile(os.path.join(d, n, "model.zip"))) if os.path.isdir(d) else []


def _read(folder: str, name: str) -> str | None:
    path = os.path.join(folder, name)
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return f.read().strip()


def load_policy(name_or_path: str, env, force: bool = False) -> LoadedPolicy:
    """Resolve a registered policy (``hinf``, ``lin-brandt``, ``pd``, …), a shipped agent's name (``sac``,
    ``ppo``, ``residual-sac``, …, from ``models/<env>/<name>/``) or the path of a saved SB3 model (``.zip``)
    for ``env`` (a :class:`~robustarms.envs.task_spec.TaskSpec` or a robustarms environment).

    A model's algorithm is read from ``algo.txt`` beside it (written by ``robustarms train``) or found by
    trying PPO, SAC and TD3; ``residual.json`` beside it makes it the residual over that analytic policy.
    A run folder (``runs/ppo/UArmII-AAA-v1_0``) stands for its ``model.zip``; an agent loaded by path is
    named ``<name>@<run folder>`` (``ppo@UArmII-AAA-v1_0``), so that it never takes a shipped agent's name.
    Raises ``ValueError`` — before any work starts — for an unknown name, an unreadable file, a model
    whose observation or action space does not match the environment, or one whose ``config.yml`` says
    it was trained on another environment id (spaces can fit across configurations and versions: an
    AAP agent on APA, a v0 agent on v1) unless ``force``.
    """
    if name_or_path in policy_names():
        return LoadedPolicy(make_policy(name_or_path, env), name_or_path, policy_entry(name_or_path).kind)
    task = task_of(env)
    path = str(name_or_path)
    env_id = task.env_id or ""
    shipped = path in shipped_agents(env_id)
    if shipped:
        path = os.path.join(models_folder(), env_id.split("/")[-1], path, "model.zip")
    elif os.path.isdir(path):
        path = os.path.join(path, "model.zip")
    if not (path.endswith(".zip") or os.path.sep in path or os.path.exists(path)):
        agents = shipped_agents(env_id)
        raise ValueError(f"unknown policy {name_or_path!r}; valid: {', '.join(policy_names())}"
                         + (f", the shipped agents {', '.join(agents)}" if agents else "")
                         + ", or the path of a saved stable-baselines3 model (.zip)")
    if not os.path.isfile(path):
        raise ValueError(f"policy file {path!r} does not exist")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"policy file {path!r} is not a stable-baselines3 model (not a zip archive)")
    folder = os.path.dirname(os.path.abspath(path))
    _check_trained_on(folder, env_id, path, force)
    model, algo = _load_sb3(path)
    inputs = _read(folder, "inputs.json")
    if inputs:
        try:
            model = AgentPolicy(model, AgentInputs.from_dict(json.loads(inputs)))
        except (ValueError, KeyError, TypeError) as e:
            raise ValueError(f"{os.path.join(folder, 'inputs.json')} does not describe this model's inputs: {e}") from None
    _check_spaces(model, task, path)
    kind = _read(folder, "kind.txt") or "rl"
    if kind not in AGENT_KINDS:
        raise ValueError(f"{os.path.join(folder, 'kind.txt')} says {kind!r}; an agent's kind is one of {', '.join(AGENT_KINDS)}")
    given = _read(folder, "name.txt")
    name = given if shipped else (f"{given}@{os.path.basename(folder)}" if given else os.path.basename(folder) or algo.lower())
    if not name.isprintable() or "," in name:  # it names CSV rows and figure files
        raise ValueError(f"model {path!r}: its name {name!r} (from name.txt or its folder) holds a comma or a "
                         f"control character; rename the folder or name.txt")
    residual = _read(folder, "residual.json")
    if residual:
        spec = _residual_spec(os.path.join(folder, "residual.json"), residual)
        model = ResidualPolicy(model, make_policy(spec["base"], task) if spec["base"] else None, spec["scale"])
        kind = "residual" if spec["base"] and kind == "rl" else kind  # a robust residual stays robust
    return LoadedPolicy(model, name, kind)


AGENT_KINDS = ("rl", "residual", "robust")  # what kind.txt may say (robustarms train writes one of them)


def _residual_spec(path: str, text: str) -> dict:
    """residual.json: ``{"base": a registered base law or null, "scale": a number}``, refused otherwise."""
    bases = policy_names(residual_base=True)
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path} is not valid JSON ({e})") from None
    ok = (isinstance(spec, dict) and set(spec) == {"base", "scale"} and (spec["base"] is None or spec["base"] in bases)
          and isinstance(spec["scale"], (int, float)) and not isinstance(spec["scale"], bool))
    if not ok:
        raise ValueError(f"{path}: expected {{\"base\": null or one of {', '.join(bases)}, \"scale\": a number}}, "
                         f"found {text!r}")
    return spec


def _check_trained_on(folder: str, env_id: str, path: str, force: bool) -> None:
    """Refuse, unless ``force``, a model whose config.yml names another id, or that has none to say (spaces
    can fit across configurations: an AAP agent scored on APA ended 721° off)."""
    if force:
        return
    text = _read(folder, "config.yml")
    import yaml

    try:
        config = yaml.safe_load(text) if text is not None else None
    except yaml.YAMLError as e:
        raise ValueError(f"{os.path.join(folder, 'config.yml')} is not valid YAML ({' '.join(str(e).split())}); "
                         f"pass --force (force=True) to evaluate the model anyway") from None
    trained = config.get("env_id") if isinstance(config, dict) else None
    if not trained:
        raise ValueError(f"model {path!r} has no config.yml naming the id it was trained on (robustarms train writes "
                         f"one); pass --force (force=True) to evaluate it on {env_id} anyway")
    if env_id and trained != env_id:
        raise ValueError(f"model {path!r} was trained on {trained}, not {env_id} (its config.yml says so); "
                         f"pass --force (force=True) to evaluate it there anyway")


def _load_sb3(path: str):
    require("rl", f"loading the saved model {path!r}")
    import stable_baselines3 as sb3

    hint = _read(os.path.dirname(path), "algo.txt")
    algos = [hint.upper()] if hint else list(SB3_ALGOS)
    errors = []
    for algo in algos:
        cls = getattr(sb3, algo, None)
        if cls is None:
            errors.append(f"{algo}: not an SB3 algorithm")
            continue
        try:
            return cls.load(path, device="cpu"), algo
        except Exception as e:  # noqa: BLE001 - report every attempt below
            errors.append(f"{algo}: {type(e).__name__}: {e}")
    raise ValueError(f"cannot load {path!r} as a stable-baselines3 model ({'; '.join(errors)})")


def _check_spaces(model, task, path: str) -> None:
    # an agent behind AgentInputs reads the env's raw observation (its inputs' raw size)
    seen = (model.inputs.raw_size,) if isinstance(model, AgentPolicy) else tuple(model.observation_space.shape)
    for what, mine, theirs in (("action", (task.action_size,), model.action_space.shape),
                               ("observation", (task.observation_size,), seen)):
        if tuple(mine) != tuple(theirs):
            raise ValueError(f"model {path!r} does not fit {task.env_id or 'this task'}: {what} shape expected "
                             f"{tuple(mine)} but found {tuple(theirs)}")
    if hasattr(model.action_space, "low") and not np.allclose(model.action_space.low, -1.0):  # every id acts in [-1, 1]
        raise ValueError(f"model {path!r}: action bounds differ from the environment's")
