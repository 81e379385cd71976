"""Run a policy on a batched environment for whole episodes and record what the metrics need.

:func:`rollout_batched` steps a :class:`~robustarms.envs.batched.BatchedArmEnv` (under any vector
wrappers) in lockstep and asks the policy for all the actions in one batched ``predict`` call (the
analytic policies and SB3 models both take a leading batch axis). The record holds the *true* state
and reference from the batched env itself — not the observation, which a robustness wrapper may
have corrupted — so the metrics score what the arm did.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np


def rollout_batched(venv, policy, seeds: Sequence[int], options: dict | None = None, progress=None) -> dict:
    """One episode per instance of ``venv``; returns arrays with a leading episode axis.

    ``options`` are the batched env's reset options (e.g. one ``disturbance`` per instance);
    ``progress`` (tqdm-like, optional) gets ``update(k)`` as k episodes end. The record holds
    ``time, q, qd, q_ref, qd_ref, controlled, torque, disturbance, phase`` of shape (B, T, ...) after
    each step, ``valid`` (B, T), ``reward`` (B, T) (the env's reward, the agents' training signal),
    ``diverged`` (B,), ``final_targets`` (B, n), ``load`` (B,),
    ``active`` (n,), ``dt`` and ``steps`` (B,). An instance's steps after its episode ends (when the
    vector env autoresets it) are not recorded.
    """
    base = venv.unwrapped  # the BatchedArmEnv under any vector wrappers: the true state
    B, n = venv.num_envs, base.n
    if len(seeds) != B:
        raise ValueError(f"rollout_batched: expected {B} seeds, found {len(seeds)}")
    T = base.task_spec.episode_steps
    rec = {k: np.zeros((B, T, n)) for k in ("q", "qd", "q_ref", "qd_ref", "torque", "disturbance")}
    rec.update(time=np.zeros((B, T)), phase=np.zeros((B, T), int), controlled=np.zeros((B, T, n), bool),
               valid=np.zeros((B, T), bool), reward=np.zeros((B, T)))
    obs, _ = venv.reset(seed=list(seeds), options=options)
    final_targets, loads = np.repeat(base.task_spec.final_targets[None], B, axis=0), base.load.copy()
    running = np.ones(B, bool)
    diverged, steps = np.zeros(B, bool), np.zeros(B, int)
    for k in range(T):
        if not running.any():
            break
        actions, _ = policy.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = venv.step(actions)
        q_ref, qd_ref, _ = base.reference()
        rows = running if not running.all() else slice(None)  # a slice while all run: 10 masked copies cost 8 % of a step
        for key, value in (("q", base.q), ("qd", base.qd), ("q_ref", q_ref), ("qd_ref", qd_ref), ("torque", info["torque"]),
                           ("disturbance", info["disturbance"]), ("time", info["time"]), ("phase", info["phase"]),
                           ("controlled", info["controlled"])):
            rec[key][rows, k] = value[rows]
        rec["valid"][rows, k] = True
        rec["reward"][rows, k] = np.asarray(reward)[rows]
        r = running
        steps[r] = k + 1
        ended = r & (terminated | truncated)
        diverged |= ended & terminated
        if progress is not None and ended.any():
            progress.update(int(ended.sum()))
        running = r & ~ended
    rec.update(diverged=diverged, steps=steps, final_targets=final_targets, active=np.asarray(base.active), dt=base.dt,
               load=loads)
    return rec
