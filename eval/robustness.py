"""Robustness suite (DESIGN.md §6): perturbation wrappers and the category sweep.

The measurement and actuation perturbations are Gymnasium wrappers that work with any policy. Each
draws from its own generator, seeded by ``reset(seed=s)`` (``np.random.default_rng([s, tag])``, so
two wrappers never share a stream and a seed replays an episode exactly); a reset without a seed
continues the stream. Levels of each category (``SUITE``) are swept with ``repetitions`` seeds on
the nominal load with no other disturbance; a run succeeds when it ends within 1° of the targets
without diverging. A category's score is its fraction of successes, ``robustness_score`` their mean.
"""

from __future__ import annotations

import collections

import gymnasium as gym
import numpy as np

from robustarms.envs.disturbances import TorquePulses

from .metrics import episode_metrics
from .rollout import make_envs, rollout


class _Seeded(gym.Wrapper):
    TAG = 0

    def __init__(self, env):
        super().__init__(env)
        self.rng = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng([int(seed), self.TAG])
        elif self.rng is None:
            self.rng = np.random.default_rng(int(self.env.unwrapped.np_random.integers(2**31)) + self.TAG)
        return self._reset(seed, options)

    def _reset(self, seed, options):
        return self.env.reset(seed=seed, options=options)


class VelocityNoise(_Seeded):
    """Gaussian noise of ``std`` rad/s on the measured joint velocities in the observation."""

    TAG = 1

    def __init__(self, env, std: float):
        super().__init__(env)
        self.std, self._sl = _nonneg("std", std), env.unwrapped.obs_slices["qd"]

    def _noisy(self, obs):
        obs = np.array(obs, float)
        obs[self._sl] += self.std * self.rng.standard_normal(obs[self._sl].shape)
        return obs

    def _reset(self, seed, options):
        obs, info = self.env.reset(seed=seed, options=options)
        return self._noisy(obs), info

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        return self._noisy(obs), r, term, trunc, info


class TorqueNoise(_Seeded):
    """Gaussian noise on the commanded torques, ``std`` as a fraction of each joint's torque limit."""

    TAG = 2

    def __init__(self, env, std: float):
        super().__init__(env)
        self.std = _nonneg("std", std)

    def step(self, action):
        a = np.asarray(action, float)
        return self.env.step((a + self.std * self.rng.standard_normal(a.shape)).astype(np.float32))


class ActuatorLag(gym.Wrapper):
    """First-order actuator: the applied action follows the command with time constant ``tau`` s,
    a ← a + (1 − e^{−dt/τ})(a_cmd − a), starting from 0 at each reset (deterministic)."""

    def __init__(self, env, tau: float):
        super().__init__(env)
        self.tau = _nonneg("tau", tau)
        self.alpha = 1.0 if self.tau == 0 else 1.0 - np.exp(-env.unwrapped.dt / self.tau)
        self._a = np.zeros(env.action_space.shape)

    def reset(self, **kwargs):
        self._a = np.zeros(self.env.action_space.shape)
        return self.env.reset(**kwargs)

    def step(self, action):
        self._a = self._a + self.alpha * (np.asarray(action, float) - self._a)
        return self.env.step(self._a.astype(np.float32))


class ObservationDelay(gym.Wrapper):
    """The policy sees the observation of ``delay`` seconds ago (rounded to whole control steps, at
    least one when ``delay`` > 0); before that, the first observation."""

    def __init__(self, env, delay: float):
        super().__init__(env)
        self.delay = _nonneg("delay", delay)
        self.steps = 0 if self.delay == 0 else max(1, int(round(self.delay / env.unwrapped.dt)))
        self._buf = collections.deque(maxlen=self.steps + 1)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._buf = collections.deque([obs] * (self.steps + 1), maxlen=self.steps + 1)
        return self._buf[0], info

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        self._buf.append(obs)
        return self._buf[0], r, term, trunc, info


class RandomTorquePulses(_Seeded):
    """Adds a Poisson train of ±``amplitude`` N·m pulses (``rate`` per s, ``width`` s, one random joint
    each) to the environment's own disturbance, through ``reset(options={"disturbance": ...})``."""

    TAG = 3

    def __init__(self, env, amplitude: float, rate: float = 1.0, width: float = 0.05):
        super().__init__(env)
        self.amplitude, self.rate, self.width = _nonneg("amplitude", amplitude), float(rate), float(width)

    def _reset(self, seed, options):
        options = dict(options or {})
        options["disturbance"] = TorquePulses(self.env.unwrapped.disturbance, self.amplitude, self.rate, self.width,
                                              pulse_rng=self.rng)
        return self.env.reset(seed=seed, options=options)


def _nonneg(name: str, x) -> float:
    x = float(x)
    if not (np.isfinite(x) and x >= 0):
        raise ValueError(f"{name} must be a finite number >= 0, found {x!r}")
    return x


# Category → list of settings: (env kwargs, wrapper factory or None, label). Levels in physical units;
# torque noise as a fraction of the torque limit; pulse amplitudes in multiples of the robot's
# ``random`` disturbance bound.
def suite(robot) -> dict[str, list[tuple[dict, object, str]]]:
    A = robot.random_amplitude
    model = [({f"{k}_scale": s}, None, f"{k}_scale={s}") for k in ("mass", "inertia", "friction") for s in (0.75, 1.25)]
    model += [({"load": e}, None, f"load={e}") for e in (0.0, 0.5, 1.0)]
    return {
        "model": model,
        "velocity_noise": [({}, lambda env, s=s: VelocityNoise(env, s), f"std={s} rad/s") for s in (0.01, 0.03, 0.1)],
        "torque_noise": [({}, lambda env, s=s: TorqueNoise(env, s), f"std={s} of limit") for s in (0.01, 0.03, 0.1)],
        "actuator_lag": [({}, lambda env, t=t: ActuatorLag(env, t), f"tau={t} s") for t in (0.005, 0.01, 0.02)],
        "delay": [({}, lambda env, d=d: ObservationDelay(env, d), f"delay={d} s") for d in (0.005, 0.01, 0.02)],
        "perturbation": [({}, lambda env, a=a: RandomTorquePulses(env, a), f"pulses {a:g} N·m")
                         for a in (A, 2 * A, 4 * A)],
    }


CATEGORIES = ("model", "velocity_noise", "torque_noise", "actuator_lag", "delay", "perturbation")


def robustness_suite(env_id: str, policy, env_kwargs: dict | None = None, repetitions: int = 2, seed: int = 0,
                     progress=None) -> dict:
    """Scores per category (``robustness_<category>``), ``robustness_score`` and the per-setting successes.

    Every setting runs ``repetitions`` episodes (seeds ``seed``, ``seed + 1``, …) in one lockstep batch per
    category, on the nominal load with ``disturbance="none"`` unless the category sets them.
    """
    if int(repetitions) < 1:
        raise ValueError(f"repetitions must be >= 1, found {repetitions!r}")
    base = dict(env_kwargs or {})
    probe = make_envs(env_id, 1, base)[0].unwrapped
    base.setdefault("load", probe.nominal_load)
    base["disturbance"] = "none"
    out, detail = {}, {}
    for cat in CATEGORIES:
        envs, labels = [], []
        for kwargs, wrap, label in suite(probe.robot)[cat]:
            envs += make_envs(env_id, repetitions, {**base, **kwargs}, (lambda e, i, w=wrap: w(e)) if wrap else None)
            labels += [label] * repetitions
        seeds = [seed + i % repetitions for i in range(len(envs))]
        ok = episode_metrics(rollout(envs, policy, seeds, progress=progress))["success"]
        out[f"robustness_{cat}"] = float(np.mean(ok))
        detail[cat] = {lab: float(np.mean(ok[[j for j, x in enumerate(labels) if x == lab]])) for lab in dict.fromkeys(labels)}
    out["robustness_score"] = float(np.mean([out[f"robustness_{c}"] for c in CATEGORIES]))
    out["robustness_detail"] = detail
    return out


def suite_size(repetitions: int = 2) -> int:
    """Episodes one suite runs (for progress bars)."""
    from robustarms.envs import UARM2

    return sum(len(v) for v in suite(UARM2).values()) * int(repetitions)
