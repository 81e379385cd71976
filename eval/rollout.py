"""Run a policy on an environment for whole episodes and summarise its tracking."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import robustarms.envs  # noqa: F401  (registers the ids)


def run_episode(env: gym.Env, policy, seed: int, options=None) -> dict:
    """One episode; returns per-step arrays (time, q, q_ref, tracking error, torque, disturbance)."""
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
