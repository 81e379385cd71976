"""Measurement and actuation perturbations of the robustness suite, for one env and for a batch.

The single-env classes are Gymnasium wrappers that work with any policy. Each seeded one draws
from its own generator, seeded by ``reset(seed=s)`` (``np.random.default_rng([s, tag])``, so two
wrappers never share a stream and a seed replays an episode exactly); a reset without a seed
continues the stream. Noise is drawn for the whole episode at reset (one table of
``episode_steps + 1`` rows), so a step only reads a row.

:class:`BatchedPerturbations` applies the same perturbations to a
:class:`~robustarms.envs.batched.BatchedArmEnv`, each instance at its own level (0 = off), with the
same streams: instance i reset with seed s gives what ``perturb(gym.make(id), ...)`` reset with s
gives, through autoreset too (the tests check it). Order, when several act at once: torque noise,
then the actuator lag, on the action; velocity noise, then the delay, on the observation.
"""

from __future__ import annotations

import collections

import gymnasium as gym
import numpy as np

from robustarms.envs.disturbances import TorquePulses

_TAGS = {"velocity_std": 1, "torque_std": 2, "pulses": 3}


def _nonneg(name: str, x) -> float:
    x = float(x)
    if not (np.isfinite(x) and x >= 0):
        raise ValueError(f"{name} must be a finite number >= 0, found {x!r}")
    return x


def _lag_alpha(tau, dt):
    tau = np.asarray(tau, float)
    return np.where(tau == 0, 1.0, 1.0 - np.exp(-dt / np.where(tau == 0, 1.0, tau)))


def _delay_steps(delay, dt):
    delay = np.asarray(delay, float)
    return np.where(delay == 0, 0, np.maximum(1, np.round(delay / dt))).astype(int)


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

    def _table(self, width: int) -> np.ndarray:
        """Standard normal noise for a whole episode, ``width`` values a step: row k is used after k
        steps (the same stream as drawing ``width`` values at every step)."""
        return self.rng.standard_normal((self.env.unwrapped.episode_steps + 1, width))


class VelocityNoise(_Seeded):
    """Gaussian noise of ``std`` rad/s on the measured joint velocities in the observation."""

    TAG = _TAGS["velocity_std"]

    def __init__(self, env, std: float):
        super().__init__(env)
        self.std, self._sl = _nonneg("std", std), env.unwrapped.obs_slices["qd"]
        self._noise, self._k = None, 0

    def _noisy(self, obs):
        obs = np.array(obs, float)
        obs[self._sl] += self.std * self._noise[min(self._k, len(self._noise) - 1)]
        return obs

    def _reset(self, seed, options):
        obs, info = self.env.reset(seed=seed, options=options)
        self._noise, self._k = self._table(self.env.unwrapped.n), 0
        return self._noisy(obs), info

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        self._k += 1
        return self._noisy(obs), r, term, trunc, info


class TorqueNoise(_Seeded):
    """Gaussian noise on the commanded torques, ``std`` as a fraction of each joint's torque limit."""

    TAG = _TAGS["torque_std"]

    def __init__(self, env, std: float):
        super().__init__(env)
        self.std = _nonneg("std", std)
        self._noise, self._k = None, 0

    def _reset(self, seed, options):
        out = self.env.reset(seed=seed, options=options)
        self._noise, self._k = self._table(self.env.action_space.shape[0]), 0  # one value per active joint
        return out

    def step(self, action):
        a = np.asarray(action, float) + self.std * self._noise[min(self._k, len(self._noise) - 1)]
        self._k += 1
        return self.env.step(a.astype(np.float32))


class ActuatorLag(gym.Wrapper):
    """First-order actuator: the applied action follows the command with time constant ``tau`` s,
    a ← a + (1 − e^{−dt/τ})(a_cmd − a), starting from 0 at each reset (deterministic)."""

    def __init__(self, env, tau: float):
        super().__init__(env)
        self.tau = _nonneg("tau", tau)
        self.alpha = float(_lag_alpha(self.tau, env.unwrapped.dt))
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
        self.steps = int(_delay_steps(self.delay, env.unwrapped.dt))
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

    TAG = _TAGS["pulses"]

    def __init__(self, env, amplitude: float, rate: float = 1.0, width: float = 0.05):
        super().__init__(env)
        self.amplitude, self.rate, self.width = _nonneg("amplitude", amplitude), float(rate), float(width)

    def _reset(self, seed, options):
        options = dict(options or {})
        options["disturbance"] = TorquePulses(self.env.unwrapped.disturbance, self.amplitude, self.rate, self.width,
                                              pulse_rng=self.rng)
        return self.env.reset(seed=seed, options=options)


# The perturbations by name → wrapper, in the order perturb() nests them: torque noise acts before
# the lag (on the action), velocity noise before the delay (on the observation). Each wrapper takes
# (env, level); the robustness suite's categories (robustness.CATEGORIES) name these keys.
WRAPPERS = {"pulses": RandomTorquePulses, "lag_tau": ActuatorLag, "velocity_std": VelocityNoise,
            "torque_std": TorqueNoise, "delay": ObservationDelay}
PERTURBATIONS = tuple(WRAPPERS)


def check_perturbation(spec: dict) -> dict:
    """``spec`` with every key among ``PERTURBATIONS`` and every level a finite number >= 0."""
    bad = set(spec) - set(PERTURBATIONS)
    if bad:
        raise ValueError(f"unknown perturbations {sorted(bad)}; allowed: {', '.join(PERTURBATIONS)}")
    return {k: _nonneg(k, v) for k, v in spec.items()}


def perturb(env: gym.Env, spec: dict) -> gym.Env:
    """``env`` wrapped with the perturbations of ``spec`` (e.g. ``{"velocity_std": 0.03}``), nested as
    ``WRAPPERS`` lists them; a level of 0 adds no wrapper."""
    spec = check_perturbation(spec)
    for key, wrapper in WRAPPERS.items():
        if spec.get(key):
            env = wrapper(env, spec[key])
    return env


class BatchedPerturbations(gym.vector.VectorWrapper):
    """:func:`perturb` on a :class:`~robustarms.envs.batched.BatchedArmEnv`, one level per instance.

    Parameters
    ----------
    venv : BatchedArmEnv
        The batch to perturb.
    specs : sequence of dict
        One :func:`perturb` spec per instance (``{}``: unperturbed).
    """

    def __init__(self, venv, specs):
        super().__init__(venv)
        specs = [check_perturbation(s) for s in specs]
        N, u = venv.num_envs, venv.task_spec
        if len(specs) != N:
            raise ValueError(f"specs: expected {N} (one per instance), found {len(specs)}")
        self.levels = {k: np.array([s.get(k, 0.0) for s in specs]) for k in PERTURBATIONS}
        self._alpha = _lag_alpha(self.levels["lag_tau"], u.dt)[:, None]
        self._lag = self.levels["lag_tau"] > 0
        self._delay = _delay_steps(self.levels["delay"], u.dt)
        self._rngs = {k: [None] * N for k in _TAGS}
        self._T, self._active = u.episode_steps, np.asarray(u.active)
        self._width = {"velocity_std": u.n, "torque_std": int(self._active.sum())}  # joints, active joints
        self._noise = {k: np.zeros((N, self._T + 1, w)) for k, w in self._width.items()}
        self._k, self._rows = np.zeros(N, int), np.arange(N)
        self._noised = self.levels["torque_std"] > 0
        self._a = np.zeros((N, int(self._active.sum())))
        self._buf = np.zeros((int(self._delay.max()) + 1, N, venv.single_observation_space.shape[0]))
        self._ptr = 0
        self._autoreset = np.zeros(N, bool)
        self._pulsed = np.flatnonzero(self.levels["pulses"] > 0)
        for i in self._pulsed:  # every reset of these instances, autoresets included, adds pulses
            venv.set_disturbance(i, TorquePulses(venv.disturbance(i), self.levels["pulses"][i]))

    def _derive_streams(self, idx, seeds) -> None:
        """Streams of an instance's first unseeded reset, derived from its own generator as the single
        wrappers derive theirs from the env's (``_Seeded``): one draw each, outermost wrapper first, so
        an instance whose generator is in the state of a single env's gives that env's streams."""
        base = self.env.unwrapped
        for i in idx:
            if seeds[i] is not None:
                continue
            for k in reversed(PERTURBATIONS):  # perturb() nests in WRAPPERS order: the last is outermost
                if k in _TAGS and self.levels[k][i] > 0 and self._rngs[k][i] is None:
                    self._rngs[k][i] = np.random.default_rng(int(base.instance_np_random(i).integers(2**31)) + _TAGS[k])

    def _start(self, idx, seeds, obs) -> np.ndarray:
        """New episodes of instances ``idx``: streams, noise tables, lag and delay state; returns
        ``obs`` with those rows noised."""
        for i in idx:
            for k in ("velocity_std", "torque_std"):  # the pulses' stream lives in their disturbance
                tag = _TAGS[k]
                if seeds[i] is not None:
                    self._rngs[k][i] = np.random.default_rng([int(seeds[i]), tag])
                if self.levels[k][i] > 0:
                    self._noise[k][i] = self._rngs[k][i].standard_normal((self._T + 1, self._width[k]))
        self._k[idx], self._a[idx] = 0, 0.0
        obs = np.array(obs, float)
        obs[idx] = self._noisy(obs)[idx]
        self._buf[:, idx] = obs[idx]
        return obs

    def _noisy(self, obs) -> np.ndarray:
        obs = np.array(obs, float)
        use = self.levels["velocity_std"] > 0
        if use.any():
            sl = self.env.obs_slices["qd"]
            rows = self._noise["velocity_std"][self._rows, np.minimum(self._k, self._T)]
            obs[use, sl] += self.levels["velocity_std"][use, None] * rows[use]
        return obs

    def reset(self, *, seed=None, options=None):
        options = dict(options or {})
        if len(self._pulsed) and options.get("disturbance") is not None:
            d = options["disturbance"]
            per = d if isinstance(d, (list, tuple)) and len(d) == self.num_envs else [d] * self.num_envs
            if any(per[i] is not None for i in self._pulsed):  # the others' may be set (eval/batch.py)
                raise ValueError("reset option 'disturbance' cannot be combined with pulses (they set the disturbance) "
                                 "on a pulsed instance")
        mask = np.asarray(options.get("reset_mask", np.ones(self.num_envs, bool)), bool)
        seeds = [None] * self.num_envs if seed is None else (
            [seed + i for i in range(self.num_envs)] if np.ndim(seed) == 0 else list(seed))
        idx = np.flatnonzero(mask)
        self._derive_streams(idx, seeds)
        for i in self._pulsed:  # the pulses' own stream, seeded like RandomTorquePulses'
            if mask[i] and seeds[i] is not None:
                self._rngs["pulses"][i] = np.random.default_rng([int(seeds[i]), _TAGS["pulses"]])
            self.env.disturbance(i).pulse_rng = self._rngs["pulses"][i]
        obs, info = self.env.reset(seed=seed, options=options)
        self._autoreset[idx] = False
        return self._delayed(self._start(idx, seeds, obs)), info

    def step(self, actions):
        N = self.num_envs
        a = np.asarray(actions, float)
        if self._noised.any():  # float32 after the noise and after the lag, as TorqueNoise and ActuatorLag hand it on
            rows = self._noise["torque_std"][self._rows, np.minimum(self._k, self._T)]
            noisy = (a + self.levels["torque_std"][:, None] * rows).astype(np.float32).astype(float)
            a = np.where(self._noised[:, None], noisy, a)
        self._a = np.where(self._lag[:, None], self._a + self._alpha * (a - self._a), a)
        sent = np.where(self._lag[:, None], self._a.astype(np.float32).astype(float), self._a)
        raw, r, term, trunc, info = self.env.step(sent)
        restarted = np.flatnonzero(self._autoreset)  # NEXT_STEP: these instances returned a reset observation
        self._k += 1
        self._ptr = (self._ptr + 1) % len(self._buf)
        obs = self._noisy(raw)
        self._buf[self._ptr] = obs
        if len(restarted):
            obs[restarted] = self._start(restarted, [None] * N, raw)[restarted]
        self._autoreset = term | trunc
        return self._delayed(obs), r, term, trunc, info

    def _delayed(self, obs) -> np.ndarray:
        rows = (self._ptr - self._delay) % len(self._buf)
        out = self._buf[rows, self._rows]
        return np.where((self._delay > 0)[:, None], out, obs)
