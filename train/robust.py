"""The robust kind (``robustarms train --robust``, agents named ``robust-<algo>``): training under
randomization of what the robustness suite perturbs, and against the worst-case disturbance search.

Randomization (:class:`RandomizedEnv`): at every reset each perturbation is drawn, independently, with
probability ``probability``, uniformly within its declared range (:data:`RANGES`: the span of the
robustness suite's levels, ``eval/robustness.py``), else left at its nominal value; the plant keywords
rebuild the environment for the episode and the others wrap it through
:func:`robustarms.eval.perturbations.perturb`, exactly as the suite applies them. Every draw comes from
the env's ``np_random``, so a seeded reset replays the episode; ``info["perturbation"]`` says what was
drawn.

Adversary (:func:`adversary_callback`): every ``adversary_every`` steps the worst-case search of
``l2_gain_worst`` (:func:`robustarms.eval.worst_case.worst_case_gain`) is run on the current policy, as
it is evaluated, and the disturbance it finds replaces the environment's own draw in a fraction
``adversary_fraction`` of the following episodes: the policy is trained on what hurts it most, then the
search looks again.

The ``robust:`` entry of a hyperparameter file::

    robust: {probability: 0.5, adversary_every: 100000, adversary_fraction: 0.25, population: 8, iterations: 2}
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from robustarms.envs.task_spec import TaskSpec
from robustarms.eval.perturbations import perturb
from robustarms.eval.robustness import CATEGORIES

# name → (low, high, what it is): plant keywords (multiplying the nominal values) and perturb() levels, read
# from the robustness suite's categories (each spans its levels); PER_ROBOT ones in multiples of the robot's
# random-disturbance bound (N·m)
RANGES = {k: v for c in CATEGORIES for k, v in c.ranges.items()}
PER_ROBOT = {k for c in CATEGORIES if c.per_robot for k in c.ranges}
ROBUST_KEYS = {"probability": 0.5, "adversary_every": 100000, "adversary_fraction": 0.25, "population": 8,
               "iterations": 2}


def check_robust(spec) -> dict:
    """The ``robust:`` entry of a hyperparameter file, with defaults; errors name the key."""
    from .shaping import check_entry

    out = check_entry("robust", spec, ROBUST_KEYS)
    for k in ("probability", "adversary_fraction"):
        v = out[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v <= 1:
            raise ValueError(f"robust: {k} must be a number in [0, 1], found {v!r}")
    for k, low in (("adversary_every", 0), ("population", 2), ("iterations", 1)):
        v = out[k]
        if isinstance(v, bool) or not isinstance(v, int) or v < low:
            raise ValueError(f"robust: {k} must be an integer >= {low}, found {v!r}")
    return out


def draw_perturbation(rng: np.random.Generator, probability: float, random_amplitude: float) -> tuple[dict, dict]:
    """One episode's ``(plant keywords, perturb() spec)``: each entry of :data:`RANGES` with probability
    ``probability``, uniform in its range (pulses in N·m: times ``random_amplitude``). Always the same
    number of draws, in the same order, whatever is chosen."""
    plant, spec = {}, {}
    for name, (low, high, what) in RANGES.items():
        chosen, u = rng.random() < probability, rng.uniform(low, high)
        if chosen:
            value = float(u * random_amplitude) if name in PER_ROBOT else float(u)
            (plant if what == "plant" else spec)[name] = value
    return plant, spec


class RandomizedEnv(gym.Env):
    """``env_id`` with a fresh draw of :func:`draw_perturbation` at every reset (see the module docstring).

    ``set_adversary(disturbance)`` makes a fraction ``adversary_fraction`` of the following episodes
    use that disturbance instead of the environment's own draw.
    """

    metadata = {"render_modes": []}

    def __init__(self, env_id: str, env_kwargs: dict | None = None, probability: float = 0.5,
                 adversary_fraction: float = 0.25):
        self.env_id, self.env_kwargs = env_id, dict(env_kwargs or {})
        self.probability, self.adversary_fraction = float(probability), float(adversary_fraction)
        self.env = gym.make(env_id, **self.env_kwargs)
        self.observation_space, self.action_space = self.env.observation_space, self.env.action_space
        self.random_amplitude = float(self.env.unwrapped.robot.random_amplitude)
        self.adversary = None
        self._nominal = self.env

    def set_adversary(self, disturbance) -> None:
        self.adversary = disturbance

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        rng = self.np_random
        plant, spec = draw_perturbation(rng, self.probability, self.random_amplitude)
        use_adversary = rng.random() < self.adversary_fraction
        inner_seed = int(rng.integers(2**31))
        base = gym.make(self.env_id, **self.env_kwargs, **plant) if plant else self._nominal
        self.env = perturb(base, spec)
        options = dict(options or {})
        if use_adversary and self.adversary is not None and "pulses" not in spec:
            options["disturbance"] = self.adversary
        obs, info = self.env.reset(seed=inner_seed, options=options or None)
        info["perturbation"] = {**plant, **spec, "adversary": "disturbance" in options}
        return obs, info

    def step(self, action):
        return self.env.step(action)


def adversary_callback(env_id: str, env_kwargs: dict, every: int, population: int, iterations: int, policy_fn,
                       seed: int = 0, folder=None):
    """An SB3 callback: every ``every`` steps, the worst-case search on ``policy_fn()`` (the current
    policy as evaluated); its disturbance goes to every training env's ``set_adversary``. Each search's
    steps and gain are appended to ``folder/adversary.json``."""
    import json
    from pathlib import Path

    from stable_baselines3.common.callbacks import BaseCallback

    from robustarms.envs.disturbances import PiecewiseConstant
    from robustarms.eval.worst_case import worst_case_gain

    class Adversary(BaseCallback):
        def _on_training_start(self) -> None:
            self.next, self.found = (self.num_timesteps // every + 1) * every if every else 2**62, []

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next:
                self.next += every
                res = worst_case_gain(env_id, policy_fn(), env_kwargs, population=population, iterations=iterations,
                                      seed=seed + len(self.found))
                probe = TaskSpec.make(env_id, **env_kwargs)
                signal = PiecewiseConstant(res["values"], probe.episode_steps * probe.dt)
                self.training_env.env_method("set_adversary", signal)
                self.found.append({"steps": int(self.num_timesteps), "gain": float(res["gain"])})
                if folder is not None:
                    path = Path(folder) / "adversary.json"
                    old = json.loads(path.read_text()) if path.exists() else []
                    path.write_text(json.dumps(old + self.found[-1:], indent=1) + "\n")
            return True

    return Adversary()
