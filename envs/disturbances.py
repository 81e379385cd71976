"""Exogenous joint torques w(t), entering the plant as ``qfrc_applied``.

A disturbance maps time (s, scalar or array) to joint torques (N·m) of shape ``t.shape + (n,)``.
``"paper"`` is the Siqueira–Terra signal, ``"random"`` a seeded mix under an amplitude bound, and a
user callable ``w(t) -> (n,)`` is accepted too.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

KINDS = ("none", "paper", "random")


class Disturbance:
    """Base class: ``w(t)``; ``reset(rng, horizon)`` draws a new realisation for an episode."""

    def __init__(self, n: int):
        self.n = n

    def reset(self, rng: np.random.Generator, horizon: float) -> None:  # noqa: B027 - optional hook
        pass

    def __call__(self, t) -> np.ndarray:
        raise NotImplementedError


class NoDisturbance(Disturbance):
    def __call__(self, t):
        return np.zeros(np.shape(t) + (self.n,))


PAPER_JOINTS = ("active", "ends")


def paper_joints(active, rule: str) -> tuple[int, int | None]:
    """The joints the paper's w1 and w3 act on: ``(j1, j3)``, ``j3`` None when w3 has no joint.

    ``"active"`` (the paper's reading: it injects them "in the active joints 1 and 3", through the
    motors): w1 on the first active joint, w3 on the last active joint; with a single active joint
    only w1 acts, on it (PAP: joint 2, PPA: joint 3). ``"ends"``: w1 on the first joint and w3 on
    the last, whether active or not (the v0 ids).
    """
    active = np.asarray(active, bool)
    if rule not in PAPER_JOINTS:
        raise ValueError(f"paper_joints must be one of {', '.join(PAPER_JOINTS)}, found {rule!r}")
    if rule == "ends":
        return 0, len(active) - 1
    idx = np.flatnonzero(active)
    if len(idx) == 0:
        raise ValueError("paper_joints='active' needs at least one active joint")
    return int(idx[0]), (int(idx[-1]) if len(idx) > 1 else None)


class PaperDisturbance(Disturbance):
    """Siqueira & Terra, Section 5: with s = t − 0.3 s and s ≥ 0,
    w1 = −0.5 e^{−4s} sin(4πs) and w3 = 0.5 e^{−6s} sin(4πs), on the joints ``joints = (j1, j3)``
    (default the first and the last; ``j3`` None drops w3; see :func:`paper_joints`).

    ``amplitude`` (N·m) replaces the paper's 0.5, so the same shape can drive a smaller arm.
    """

    def __init__(self, n: int, amplitude: float = 0.5, start: float = 0.3, joints: tuple | None = None):
        super().__init__(n)
        self.amplitude, self.start = amplitude, start
        self.joints = (0, n - 1) if joints is None else tuple(joints)

    def __call__(self, t):
        t = np.asarray(t, float)
        s = t - self.start
        on = s >= 0
        s = np.where(on, s, 0.0)
        w = np.zeros(t.shape + (self.n,))
        j1, j3 = self.joints
        w[..., j1] = np.where(on, -self.amplitude * np.exp(-4 * s) * np.sin(4 * np.pi * s), 0.0)
        if j3 is not None:
            w[..., j3] += np.where(on, self.amplitude * np.exp(-6 * s) * np.sin(4 * np.pi * s), 0.0)
        return w


class RandomDisturbance(Disturbance):
    """A seeded mix on every joint: a decaying sinusoid, a step, a smooth pulse and band-limited
    noise (a sum of sinusoids below ``max_frequency``). Each component's peak is a share of
    ``amplitude`` and the shares sum to at most 1, so ``|w_j(t)| ≤ amplitude`` always.
    """

    N_NOISE = 6

    def __init__(self, n: int, amplitude: float, max_frequency: float = 5.0):
        super().__init__(n)
        self.amplitude, self.max_frequency = amplitude, max_frequency
        self.reset(np.random.default_rng(0), 5.0)

    def reset(self, rng, horizon):
        n, k = self.n, self.N_NOISE
        share = rng.dirichlet(np.ones(4), size=n) * rng.uniform(0.3, 1.0, size=(n, 1))
        peak = self.amplitude * share * rng.choice([-1.0, 1.0], size=(n, 4))
        self._peak = peak  # (n, 4): sinusoid, step, pulse, noise
        self._t_sin = rng.uniform(0, 0.6 * horizon, n)
        self._f_sin = rng.uniform(0.5, 3.0, n)
        self._decay = rng.uniform(1.0, 6.0, n)
        t_on = rng.uniform(0, horizon, n)
        self._step = np.stack([t_on, t_on + rng.uniform(0.1, 0.5, n) * horizon], axis=-1)
        self._t_pulse = rng.uniform(0, horizon, n)
        self._w_pulse = rng.uniform(0.05, 0.3, n)
        a = rng.uniform(0, 1, (n, k))
        self._noise_a = a / a.sum(axis=1, keepdims=True)
        self._noise_f = rng.uniform(0.1, self.max_frequency, (n, k))
        self._noise_phase = rng.uniform(0, 2 * np.pi, (n, k))

    def __call__(self, t):
        t = np.asarray(t, float)[..., None]  # (..., 1) against per-joint (n,)
        s = np.maximum(t - self._t_sin, 0.0)
        sin = np.where(t >= self._t_sin, np.exp(-self._decay * s) * np.sin(2 * np.pi * self._f_sin * s), 0.0)
        step = ((t >= self._step[:, 0]) & (t < self._step[:, 1])).astype(float)
        pulse = np.exp(-(((t - self._t_pulse) / self._w_pulse) ** 2))
        noise = np.sum(self._noise_a * np.sin(2 * np.pi * self._noise_f * t[..., None] + self._noise_phase), axis=-1)
        p = self._peak
        return p[:, 0] * sin + p[:, 1] * step + p[:, 2] * pulse + p[:, 3] * noise


class CallableDisturbance(Disturbance):
    """Wraps a user function ``w(t) -> (n,)`` and checks what it returns."""

    def __init__(self, n: int, fn: Callable):
        super().__init__(n)
        self.fn = fn

    def __call__(self, t):
        if np.ndim(t) == 0:
            w = np.asarray(self.fn(float(t)), float)
            if w.shape != (self.n,) or not np.all(np.isfinite(w)):
                raise ValueError(f"disturbance callable must return {self.n} finite torques (N·m), "
                                 f"found shape {w.shape} at t={float(t):.3f}")
            return w
        return np.stack([self(ti) for ti in np.ravel(t)]).reshape(np.shape(t) + (self.n,))


class PiecewiseConstant(Disturbance):
    """w_j(t) = values[j, k] on the k-th of K equal segments of [0, horizon) (the last value after it).

    The adversarial L2-gain search optimises ``values`` under the bound max |values| ≤ A.
    """

    def __init__(self, values, horizon: float):
        values = np.asarray(values, float)
        if values.ndim != 2 or not np.all(np.isfinite(values)):
            raise ValueError(f"values: expected a finite (n_joints, n_segments) array but found shape {values.shape}")
        if not (np.isfinite(horizon) and horizon > 0):
            raise ValueError(f"horizon must be > 0, found {horizon!r}")
        super().__init__(values.shape[0])
        self.values, self.horizon = values, float(horizon)

    def __call__(self, t):
        k = np.clip((np.asarray(t, float) / self.horizon * self.values.shape[1]).astype(int), 0, self.values.shape[1] - 1)
        return np.moveaxis(self.values[:, k], 0, -1)


class TorquePulses(Disturbance):
    """Random torque pulses added to a base disturbance: a Poisson train (``rate`` per second) of
    rectangular pulses of ``width`` seconds and ±``amplitude`` N·m, each on one random joint.

    ``reset(rng, horizon)`` redraws the base from ``rng`` and the pulses from ``pulse_rng`` when given
    (a wrapper's own stream), else from ``rng`` too.
    """

    def __init__(self, base: Disturbance, amplitude: float, rate: float = 1.0, width: float = 0.05,
                 pulse_rng: np.random.Generator | None = None):
        super().__init__(base.n)
        self.pulse_rng = pulse_rng
        if not all(np.isfinite(x) and x >= 0 for x in (amplitude, rate)) or not width > 0:
            raise ValueError(f"need amplitude >= 0, rate >= 0 and width > 0; found {amplitude}, {rate}, {width}")
        self.base, self.amplitude, self.rate, self.width = base, float(amplitude), float(rate), float(width)
        self._t = np.zeros(0)
        self._joint = np.zeros(0, int)
        self._sign = np.zeros(0)

    def reset(self, rng, horizon):
        self.base.reset(rng, horizon)
        rng = self.pulse_rng if self.pulse_rng is not None else rng
        k = rng.poisson(self.rate * horizon)
        self._t = np.sort(rng.uniform(0, horizon, k))
        self._joint = rng.integers(0, self.n, k)
        self._sign = rng.choice([-1.0, 1.0], k)

    def __call__(self, t):
        t = np.asarray(t, float)
        w = np.array(self.base(t), float)
        on = (t[..., None] >= self._t) & (t[..., None] < self._t + self.width)  # (..., k)
        for j in range(self.n):  # a handful of joints
            w[..., j] += self.amplitude * np.sum(on * (self._sign * (self._joint == j)), axis=-1)
        return w


def make_disturbance(spec, n: int, amplitude: float | None, paper_amplitude: float = 0.5,
                     random_amplitude: float = 0.1, joints: tuple | None = None) -> Disturbance:
    """``spec`` is "none", "paper", "random", a callable w(t), or a Disturbance.

    ``amplitude`` (N·m) overrides the robot's default scale of "paper" or bound of "random";
    ``joints`` are the paper signals' joints (:func:`paper_joints`; default the first and last).
    """
    if isinstance(spec, Disturbance):
        return spec
    if callable(spec):
        return CallableDisturbance(n, spec)
    number = isinstance(amplitude, (int, float, np.integer, np.floating)) and not isinstance(amplitude, bool)
    if amplitude is not None and not (number and np.isfinite(amplitude) and amplitude >= 0):
        raise ValueError(f"disturbance_amplitude must be a finite number >= 0, found {amplitude!r}")
    if spec == "none" or spec is None:
        return NoDisturbance(n)
    if spec == "paper":
        return PaperDisturbance(n, paper_amplitude if amplitude is None else float(amplitude), joints=joints)
    if spec == "random":
        return RandomDisturbance(n, random_amplitude if amplitude is None else float(amplitude))
    raise ValueError(f"unknown disturbance {spec!r}; valid: {', '.join(KINDS)}, or a callable w(t) -> torques")
