"""Test helpers: single-environment rollouts, the reference the batched harness is checked against.

``rollout`` steps a list of single environments in lockstep (one batched ``predict`` per step) and
records what ``robustarms.eval.rollout.rollout_batched`` records, from ``env.unwrapped``'s true
state; ``run_episode`` and ``tracking_summary`` give one episode's arrays and its tracking numbers.
"""

from __future__ import annotations

from typing import Sequence

import gymnasium as gym
import numpy as np

import robustarms.envs  # noqa: F401  (registers the ids)


def make_envs(env_id: str, count: int, env_kwargs: dict | None = None, wrap=None) -> list[gym.Env]:
    """``count`` fresh environments; ``wrap(env, i)`` (optional) adds wrappers to the i-th."""
    envs = []
    for i in range(count):
        env = gym.make(env_id, **(env_kwargs or {}))
        envs.append(wrap(env, i) if wrap is not None else env)
    return envs


def rollout(envs: Sequence[gym.Env], policy, seeds: Sequence[int], options: Sequence[dict | None] | None = None,
            progress=None) -> dict:
    """One episode on each environment, in lockstep; returns arrays with a leading episode axis.

    Parameters
    ----------
    envs : sequence of gymnasium.Env
        Environments of the same task (same ``n`` and control period); episode lengths may differ.
    policy : object with ``predict(obs) -> (action, state)``
        Called once per step with the stacked observations of the running episodes.
    seeds : sequence of int
        ``reset`` seed of each episode.
    options : sequence of dict, optional
        ``reset`` options of each episode.
    progress : tqdm-like, optional
        ``update(1)`` is called as each episode ends.

    Returns
    -------
    dict
        ``time, q, qd, q_ref, qd_ref, controlled, torque, disturbance, phase`` of shape (B, T, ...)
        after each step, ``valid`` (B, T), ``diverged`` (B,), ``final_targets`` (B, n), ``load`` (B,),
        ``active`` (n,), ``dt`` and ``steps`` (B,).
    """
    B = len(envs)
    if len(seeds) != B or (options is not None and len(options) != B):
        raise ValueError(f"rollout: expected one seed (and options) per environment ({B}), found {len(seeds)}")
    units = [e.unwrapped for e in envs]
    n, dt = units[0].n, units[0].dt
    T = max(_episode_limit(e) for e in envs)
    rec = {k: np.zeros((B, T, n)) for k in ("q", "qd", "q_ref", "qd_ref", "torque", "disturbance")}
    rec.update(time=np.zeros((B, T)), phase=np.zeros((B, T), int), controlled=np.zeros((B, T, n), bool),
               valid=np.zeros((B, T), bool))
    diverged, steps = np.zeros(B, bool), np.zeros(B, int)
    obs = [e.reset(seed=int(s), options=(options[i] if options else None))[0]
           for i, (e, s) in enumerate(zip(envs, seeds, strict=True))]
    final_targets = np.stack([u.final_targets for u in units])
    loads = np.array([u.load for u in units])
    running = list(range(B))
    for k in range(T):
        if not running:
            break
        actions, _ = policy.predict(np.stack([obs[i] for i in running]), deterministic=True)
        still = []
        for a, i in zip(actions, running, strict=True):
            obs[i], _, terminated, truncated, info = envs[i].step(a)
            _record(rec, i, k, units[i], info)
            steps[i] = k + 1
            if terminated or truncated:
                diverged[i] = bool(info["diverged"])
                if progress is not None:
                    progress.update(1)
            else:
                still.append(i)
        running = still
    rec.update(diverged=diverged, steps=steps, final_targets=final_targets, active=np.asarray(units[0].active), dt=dt,
               load=loads)
    return rec


def _record(rec: dict, i: int, k: int, unit, info: dict) -> None:
    """Episode i's state after step k: the plant's, its reference's, and what ``step`` reported."""
    q_ref, qd_ref, _ = unit.reference()
    rec["q"][i, k], rec["qd"][i, k] = unit.physics.q, unit.physics.qd
    rec["q_ref"][i, k], rec["qd_ref"][i, k] = q_ref, qd_ref
    rec["torque"][i, k], rec["disturbance"][i, k] = info["torque"], info["disturbance"]
    rec["time"][i, k], rec["phase"][i, k], rec["controlled"][i, k] = info["time"], info["phase"], info["controlled"]
    rec["valid"][i, k] = True


def _episode_limit(env: gym.Env) -> int:
    limit = env.unwrapped.episode_steps
    spec = getattr(env, "spec", None)
    if spec is not None and spec.max_episode_steps is not None:
        limit = min(limit, spec.max_episode_steps)
    return int(limit)


def run_episode(env: gym.Env, policy, seed: int, options=None) -> dict:
    """One episode; per-step arrays (time, q, tracking error, controlled, torque, disturbance, phase)."""
    obs, info = env.reset(seed=seed, options=options)
    rec = {k: [] for k in ("time", "q", "tracking_error", "controlled", "torque", "disturbance", "phase")}
    terminated = truncated = False
    while not (terminated or truncated):
        action, _ = policy.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        rec["q"].append(env.unwrapped.physics.q)
        for k in ("time", "tracking_error", "controlled", "torque", "disturbance", "phase"):
            rec[k].append(info[k])
    out = {k: np.asarray(v) for k, v in rec.items()}
    out["diverged"] = bool(info["diverged"])
    out["final_targets"] = env.unwrapped.final_targets
    return out


def tracking_summary(ep: dict) -> dict:
    """RMS and max |q − q_ref| over the controlled joints, and the final error to the targets, in degrees."""
    e = np.where(ep["controlled"], ep["tracking_error"], 0.0)
    n_ctrl = np.maximum(ep["controlled"].sum(axis=1), 1)
    rms = np.sqrt(np.mean(np.sum(e**2, axis=1) / n_ctrl))
    final = np.max(np.abs(ep["q"][-1] - ep["final_targets"]))
    return {"rms_error_deg": float(np.rad2deg(rms)), "max_error_deg": float(np.rad2deg(np.max(np.abs(e)))),
            "final_error_deg": float(np.rad2deg(final)), "diverged": ep["diverged"]}


# The CLI in a child process with Ctrl-C working even where this process ignores SIGINT (pytest started as a
# background job: the child inherits SIG_IGN and Python then installs no KeyboardInterrupt handler).
CLI_CHILD = ("import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
             "from robustarms.cli import main; sys.exit(main(sys.argv[1:]))")


class cli_process:
    """``with cli_process(argv) as proc:`` — ``robustarms argv`` as a child; killed (with its process
    group: pool workers included) on leaving the block, however the test ended."""

    def __init__(self, argv: list[str], **popen):
        self.argv, self.popen = argv, popen

    def __enter__(self):
        import os
        import subprocess
        import sys

        env = {**os.environ, "PYTHONWARNINGS": "ignore", **self.popen.pop("env", {})}
        self.proc = subprocess.Popen([sys.executable, "-c", CLI_CHILD, *self.argv], stderr=subprocess.PIPE, text=True,
                                     env=env, start_new_session=True, **self.popen)
        return self.proc

    def __exit__(self, *exc):
        import os
        import signal

        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait()
        return False


def wait_for(condition, what: str, timeout: float = 600.0, every: float = 0.2):
    """Poll ``condition()`` until it is truthy (returned); a generous ``timeout`` only to end a hung test,
    never a speed bound."""
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(every)
    raise AssertionError(f"{what}: not seen within {timeout:.0f} s")
