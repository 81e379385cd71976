"""Training-only choices of the hyperparameter files: the agent's input features, the training reward
and how often the agent decides.

The first two are SB3 ``VecEnvWrapper``\\ s over the training VecEnv (the batched adapter or a ``DummyVecEnv``),
inside ``VecNormalize``:

- :class:`FeatureVecEnv` turns the raw observation into the features of
  :class:`robustarms.baselines.agent_inputs.AgentInputs` (``features:`` in the file); evaluation applies
  the same object (saved as ``inputs.json``) through ``load_policy``.
- :class:`TrainingReward` adds precision terms to the environment's reward (``reward:`` in the file).
  The environment's own reward, −w·Σe² in rad², has almost no slope below a few degrees (1° of error
  costs 3e-3 per step at the default weight), so an agent gains little for the last degree. The terms,
  from the observation after the step (e = q − q_ref in degrees):

  ===================  ===================================================================
  ``abs_weight`` c     −c · Σ_controlled |e| / 1°: a constant slope at every error
  ``bonus_weight`` b   +b · Σ_controlled exp(−(e / w)²), ``bonus_width_deg`` w (default 1°): a
                       reward for being inside the success band
  ``locked_weight`` l  −l · Σ_locked |e| / 1°: the error a phase leaves on a joint whose brake then
                       holds it (its reference stays at the phase's target), charged every step
                       it stays locked. The environment's reward counts controlled joints only,
                       so a passive joint's end-of-phase error, which the final error keeps,
                       costs nothing after its phase
  ===================  ===================================================================

The environment's reward (and so ``VecMonitor``'s episode returns) is unchanged; evaluation scores
metrics, never a reward.

:class:`ActionRepeat` (``action_repeat:`` k in the file) is a single env's wrapper: the agent's action
is played for k control steps and their rewards summed, so the agent decides at a k times longer
period; :class:`~robustarms.baselines.agent_inputs.AgentPolicy` holds the action the same way in
evaluation. The precision terms above are then charged k times on each decision's last observation.

``nominal_fraction:`` p in the file puts each training episode, with probability p, at the nominal
conditions the benchmark's nominal command scores (:data:`NOMINAL`: no load, no disturbance) instead
of the environment's own draw (load uniform on [0, 1], a random disturbance). Those conditions are an
edge of the draw: 2 % of the episodes have a load below 0.02, and the agents trained on the draw alone
tracked worst there (APP PPO: 1.69° RMS at load 0, 0.82° at 0.02, 0.40° at 0.05, 0.25° at 0.5, with no
disturbance). :func:`nominal_choice` draws it per episode from a generator per env seeded by its reset
seed (:func:`nominal_rng`), so :class:`NominalEpisodes` on single envs and
:class:`~robustarms.train.vec_env.BatchedVecEnv` on its instances make the same choices.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnvWrapper

from robustarms.baselines.agent_inputs import FEATURES, AgentInputs, check_action_repeat

NOMINAL = {"load": 0.0, "disturbance": "none"}  # the nominal command's --env-kwarg values
REWARD_KEYS = {"abs_weight": 0.0, "bonus_weight": 0.0, "bonus_width_deg": 1.0, "locked_weight": 0.0}


def check_entry(name: str, spec, defaults: dict) -> dict:
    """A mapping entry of a hyperparameter file (``reward:``, ``robust:``) over its ``defaults``;
    refuses a non-mapping and unknown keys, naming the entry and the valid keys."""
    spec = {} if spec is None else spec
    if not isinstance(spec, dict):
        raise ValueError(f"{name} must be a mapping of {', '.join(defaults)}, found {spec!r}")
    unknown = sorted(set(spec) - set(defaults))
    if unknown:
        raise ValueError(f"{name}: unknown keys {unknown}; valid: {', '.join(defaults)}")
    return {**defaults, **spec}


def check_reward(spec) -> dict:
    """The ``reward:`` entry of a hyperparameter file, with defaults; errors name the key."""
    out = check_entry("reward", spec, REWARD_KEYS)
    for k, v in out.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < 0:
            raise ValueError(f"reward: {k} must be a finite number >= 0, found {v!r}")
        out[k] = float(v)
    if out["bonus_width_deg"] <= 0:
        raise ValueError(f"reward: bonus_width_deg must be > 0, found {out['bonus_width_deg']!r}")
    return out


def check_features(value) -> str:
    if value not in FEATURES:
        raise ValueError(f"features must be one of {', '.join(FEATURES)}, found {value!r}")
    return value


def check_nominal_fraction(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
        raise ValueError(f"hyperparameter nominal_fraction must be a number in [0, 1], found {value!r}")
    return float(value)


def nominal_rng(seed) -> np.random.Generator:
    """The generator of the nominal choices, seeded from the env's reset seed (a stream apart from the env's)."""
    return np.random.default_rng(None if seed is None else [int(seed), 0x6E6F6D])


def nominal_choice(rng: np.random.Generator, fraction: float) -> dict:
    """The reset options of one new episode: :data:`NOMINAL` with probability ``fraction``, else none
    (the environment's own draw)."""
    return dict(NOMINAL) if rng.random() < fraction else {}


class NominalEpisodes(gym.Wrapper):
    """A single env whose episodes run at :data:`NOMINAL` with probability ``fraction`` (module docstring);
    reset options given by the caller win."""

    def __init__(self, env, fraction: float):
        super().__init__(env)
        self.fraction, self._rng = check_nominal_fraction(fraction), nominal_rng(None)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = nominal_rng(seed)
        return self.env.reset(seed=seed, options={**nominal_choice(self._rng, self.fraction), **(options or {})} or None)


class ActionRepeat(gym.Wrapper):
    """The action played for ``repeat`` control steps (fewer where the episode ends first), their
    rewards summed; the info is the last step's."""

    def __init__(self, env, repeat: int):
        super().__init__(env)
        self.repeat = check_action_repeat(repeat)

    def step(self, action):
        total = 0.0
        for _ in range(self.repeat):
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, info


class TrainingReward(VecEnvWrapper):
    """The environment's reward plus the precision terms of ``spec`` (see the module docstring), times
    ``repeat`` (the control steps of one agent step, whose rewards the environment's reward sums)."""

    def __init__(self, venv, n: int, spec: dict, repeat: int = 1):
        super().__init__(venv)
        self.spec, self.inputs, self.repeat = check_reward(spec), AgentInputs(n, "error"), int(repeat)

    def extra(self, obs: np.ndarray) -> np.ndarray:
        obs, sl, s = np.asarray(obs, float), self.inputs.slices, self.spec
        e = np.degrees(np.abs(self.inputs.errors(obs)[0]))  # controlled joints (0 elsewhere)
        ctrl = obs[:, sl["controlled"]] > 0.5
        bonus = np.where(ctrl, np.exp(-(e / s["bonus_width_deg"]) ** 2), 0.0).sum(axis=1)
        locked = np.where(obs[:, sl["locked"]] > 0.5, np.degrees(np.abs(obs[:, sl["q"]] - obs[:, sl["q_ref"]])), 0.0)
        return s["bonus_weight"] * bonus - s["abs_weight"] * e.sum(axis=1) - s["locked_weight"] * locked.sum(axis=1)

    def reset(self):
        return self.venv.reset()

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        after = np.array(obs, float)
        for i in np.flatnonzero(dones):  # the step's own last observation, not the next episode's first
            after[i] = infos[i]["terminal_observation"]
        return obs, (rewards + self.repeat * self.extra(after)).astype(np.float32), dones, infos


class FeatureVecEnv(VecEnvWrapper):
    """Observations as :class:`AgentInputs` features (``terminal_observation`` too)."""

    def __init__(self, venv, inputs: AgentInputs):
        self.inputs = inputs
        box = spaces.Box(-np.inf, np.inf, (inputs.size,), np.float32)
        super().__init__(venv, observation_space=box)

    def reset(self):
        return self.inputs.transform(self.venv.reset(), None).astype(np.float32)

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        done = np.flatnonzero(dones)
        if len(done):
            last = np.stack([infos[i]["terminal_observation"] for i in done])
            for i, f in zip(done, self.inputs.transform(last, done), strict=True):
                infos[i]["terminal_observation"] = f.astype(np.float32)
        return self.inputs.transform(obs).astype(np.float32), rewards, dones, infos
