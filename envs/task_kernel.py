"""One control step of the task, compiled (numba): what :class:`~robustarms.envs.task.Task` computes
around the physics, for N instances in one call each side.

Measured on the 2-core machine (AAA, one instance): the numpy task step spent about 40 µs in numpy's
per-call overhead (outcome 29 µs, controls 5 µs, info 6 µs) around a 7 µs RK4 physics step, so the
single env ran at a third of Reacher-v5's rate. These kernels do the same arithmetic with scalar
loops: :func:`controls` (finite check, clip, torques, the disturbance's row) before the physics,
:func:`advance` (step count, time, phase ends) and :func:`outcome` (reference, observation,
divergence, reward terms, truncation) after it. The
reference uses the package's one quintic (:func:`~robustarms.envs.plans.quintic_profile`, compiled
from the same source). ``Task.outcome_numpy`` is the reference implementation; tests check these
against it to 1e-12 on every id, with and without divergence.

Without numba (it is a dependency) :data:`AVAILABLE` is False and the task uses numpy.
"""

from __future__ import annotations

import os

import numpy as np

from robustarms.environment import settle_numba_cache

from .observation import CONTROLLED, PHASE, Q_REF, QD, QD_REF, QDD_REF, Q
from .plans import departure_profile, quintic_profile
from .reward import DIVERGED, ERROR, ERROR_RATE

try:
    from numba import njit
except ImportError:  # pragma: no cover - numba is a dependency; without it the task uses numpy
    njit = None

AVAILABLE = njit is not None
# params of outcome(): the divergence bound, the reference mode, the horizon (the reward's weights are the
# term table's, envs/reward.py)
MAX_SPEED, MEASURED, EPISODE_STEPS = range(3)
# what controls() returns
OK, NOT_FINITE, PAST_END = range(3)
# columns of the timing table: phase start (s), duration (s), 1.0 where the profile is a step
START, DURATION, STEP = range(3)


def _controls(a, active_idx, limits, w_table, step_count, torque, w_now) -> int:
    """Clip the actions (N, n_active) in place, write the joint torques (N, n) and each instance's
    disturbance row (N, n); returns :data:`OK`, or with nothing written :data:`NOT_FINITE` if an action
    is not finite, :data:`PAST_END` if an instance's step count is outside its disturbance table (an
    ended episode stepped without a reset: numba does not check indices, so it would read past the
    table's end)."""
    N, m = a.shape
    for i in range(N):
        if step_count[i] < 0 or step_count[i] >= w_table.shape[1]:
            return PAST_END
        for j in range(m):
            if not np.isfinite(a[i, j]):
                return NOT_FINITE
    n = torque.shape[1]
    for i in range(N):
        for j in range(n):
            torque[i, j] = 0.0
            w_now[i, j] = w_table[i, step_count[i], j]
        for j in range(m):
            x = min(max(a[i, j], -1.0), 1.0)
            a[i, j] = x
            torque[i, active_idx[j]] = x * limits[j]
    return OK


def _advance(run, step_count, time, dt, ends):
    """Count a step for the instances ``run``; returns the instances whose phase ends now."""
    due = np.empty(len(run), np.int64)
    k = 0
    for i in range(len(run)):
        if run[i]:
            step_count[i] += 1
        time[i] = step_count[i] * dt  # exact multiples, free of floating accumulation
        if run[i] and time[i] >= ends[i]:
            due[k] = i
            k += 1
    return due[:k]


def _outcome(q, qd, a, stable, run, time, step_count, phase, masks, ref, timing, params, reward_table, obs, terms,
             flags, e, ed):
    """After a physics step, per instance ``i``: the observation row (q, q̇, q_ref, q̇_ref, q̈_ref,
    masks, phase, progress), ``flags[:, i] = (diverged, truncated)``, the tracking error ``e[i]`` and
    the reward terms of ``reward_table = (signal, power, weight)`` (envs/reward.py) and their sum
    ``terms[:, i] = (term 0, …, term K−1, reward)``; ``ed`` (n,) is scratch for one instance's error rate
    (passed in rather than allocated on every call). As ``Task.outcome_numpy``."""
    N, n = q.shape
    measured = params[MEASURED] > 0.5
    for i in range(N):
        T = timing[i, DURATION]
        tau = min(max((time[i] - timing[i, START]) / T, 0.0), 1.0)
        if timing[i, STEP] > 0.5:
            s, ds, dds = 1.0, 0.0, 0.0
        else:
            s, ds, dds = _quintic(tau, T)
        g, dg, ddg = _departure(tau, T) if measured else (0.0, 0.0, 0.0)
        bad = not stable[i]
        top = 0.0
        for j in range(n):
            if not (np.isfinite(q[i, j]) and np.isfinite(qd[i, j])):
                bad = True
            top = max(top, abs(qd[i, j]))
        diverged = run[i] and (bad or not top <= params[MAX_SPEED])
        row = obs[i]
        for j in range(n):
            base, span, v = ref[i, 0, j], ref[i, 1, j], ref[i, 2, j]
            row[Q * n + j], row[QD * n + j] = q[i, j], qd[i, j]
            row[Q_REF * n + j], row[QD_REF * n + j], row[QDD_REF * n + j] = base + span * s, span * ds, span * dds
            if measured:
                row[Q_REF * n + j] += v * g
                row[QD_REF * n + j] += v * dg
                row[QDD_REF * n + j] += v * ddg
        for j in range(2 * n):  # the controlled, then the locked mask
            row[CONTROLLED * n + j] = masks[i, j]
        row[PHASE * n], row[PHASE * n + 1] = phase[i], tau  # the phase index, its progress
        if diverged:
            for j in range(row.shape[0]):
                x = row[j]
                row[j] = 0.0 if np.isnan(x) else (1e6 if x == np.inf else (-1e6 if x == -np.inf else x))
        for j in range(n):
            on = masks[i, j] > 0.5
            e[i, j] = row[Q * n + j] - row[Q_REF * n + j] if on else 0.0
            ed[j] = row[QD * n + j] - row[QD_REF * n + j] if on else 0.0
        _reward_terms(reward_table, e[i], ed, a[i], diverged, terms, i)
        flags[0, i] = diverged
        flags[1, i] = run[i] and not diverged and step_count[i] >= params[EPISODE_STEPS]


def _reward_terms(reward_table, e, ed, a, diverged, terms, i):
    """``terms[k, i]`` of every term k of the table and their sum in ``terms[K, i]`` (as reward.terms_numpy)."""
    signal, power, weight = reward_table
    total = 0.0
    for k in range(len(signal)):
        if signal[k] == DIVERGED:
            value = -weight[k] if diverged else 0.0
        else:
            x = e if signal[k] == ERROR else (ed if signal[k] == ERROR_RATE else a)
            acc = 0.0
            for j in range(len(x)):
                acc += x[j] ** 2 if power[k] == 2 else abs(x[j])
            value = -weight[k] * acc
        terms[k, i] = value
        total = value if k == 0 else total + value
    terms[len(signal), i] = total  # the reward


if AVAILABLE:
    settle_numba_cache(os.path.dirname(os.path.abspath(__file__)))
    _quintic = njit(cache=True)(quintic_profile)
    _departure = njit(cache=True)(departure_profile)
    _reward_terms = njit(cache=True)(_reward_terms)
    controls = njit(cache=True)(_controls)
    advance = njit(cache=True)(_advance)
    outcome = njit(cache=True)(_outcome)
else:  # pragma: no cover
    controls = advance = outcome = None
