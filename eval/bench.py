"""``robustarms bench``: speed measured in one run, as ratios against references from the same run.

(a) single-environment steps/s through ``gym.make`` for every id, Gymnasium's ``Reacher-v5`` and
raw ``mj_step`` on the UArm II model (a control step is ``frame_skip`` of those: 1 on v1, 5 on v0); (b) ``predict``
time of the H∞ and Lin–Brandt policies for one observation and for batches; (c) batched-env steps/s
next to ``SyncVectorEnv`` and ``AsyncVectorEnv``; (d) the wall time of the whole leaderboard, read
from the ``<leaderboard>.meta.json`` the leaderboard command writes (or measured with
``--run-leaderboard``). Times are medians of repeats; steps/s count environment steps (one control
period each).
"""

from __future__ import annotations

import json
import os
import time

import gymnasium as gym
import mujoco
import numpy as np

import robustarms.envs as E

from .provenance import machine

UARM = "robustarms/UArmII-AAA-v1"
# Sections a higher layer adds to bench.json: name → fn(tiny) → value (the front door registers training's
# "train_steps_per_s"; this module never imports train/).
SECTIONS: dict = {}


def add_section(name: str, fn) -> None:
    SECTIONS[name] = fn


def _rate(fn, steps: int, repeats: int = 3) -> float:
    """Median calls/s of ``fn`` over ``repeats`` runs of ``steps`` calls, after ``steps // 10`` calls
    not timed (first calls load compiled code and warm caches: they are not the rate)."""
    for _ in range(steps // 10):
        fn()
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(steps):
            fn()
        rates.append(steps / (time.perf_counter() - t))
    return float(np.median(rates))


def env_steps_per_s(env_id: str, steps: int) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, np.float32)

    def step():
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()

    return _rate(step, steps)


def raw_mj_step_per_s(steps: int) -> tuple[float, int]:
    """Raw ``mj_step`` calls/s on the UArm II model at the env's physics step, and the steps per control step."""
    u = gym.make(UARM).unwrapped
    m, d = u.physics.model, u.physics.data
    return _rate(lambda: mujoco.mj_step(m, d), steps * u.frame_skip), u.frame_skip


def predict_us(name: str, batch: int, calls: int) -> float:
    from robustarms.baselines import make_policy

    env = gym.make("robustarms/UArmII-APA-v1")
    obs, _ = env.reset(seed=0)
    policy = make_policy(name, env)
    x = obs if batch == 1 else np.repeat(obs[None], batch, axis=0)
    return 1e6 / _rate(lambda: policy.predict(x), calls)


def batched_steps_per_s(n: int, steps: int) -> float:
    from robustarms.envs.batched import BatchedArmEnv

    venv = BatchedArmEnv(UARM, n)
    venv.reset(seed=0)
    a = np.zeros((n, 3), np.float32)
    return n * _rate(lambda: venv.step(a), steps)


def vector_steps_per_s(kind: str, n: int, steps: int) -> float:
    fns = [_make_uarm] * n
    # spawn: a forked worker would inherit mujoco.rollout's thread pool without its threads
    venv = gym.vector.SyncVectorEnv(fns) if kind == "sync" else gym.vector.AsyncVectorEnv(fns, context="spawn")
    venv.reset(seed=0)
    a = np.zeros((n, 3), np.float32)
    try:
        return n * _rate(lambda: venv.step(a), steps)
    finally:
        venv.close()


def _make_uarm():
    import robustarms.envs  # noqa: F401  (a spawned worker registers the ids itself)

    return gym.make(UARM)


def bench(tiny: bool = False, leaderboard_meta: str = "leaderboard.csv.meta.json", run_leaderboard: bool = False,
          progress: bool = True) -> dict:
    """Every figure of bench.json; ``tiny`` runs each measurement on a token budget (for tests)."""
    from tqdm.auto import tqdm

    # 20 000 single-env steps (~0.6 s) per timing: at 2 000 two runs of the same command differed by 30 %
    steps, calls = (20, 20) if tiny else (20000, 2000)
    sizes = (1, 4) if tiny else (1, 64, 256, 1024)
    vec_n = (4,) if tiny else (16, 256)
    async_n = (2,) if tiny else (2, 16)
    tasks = [("env", e) for e in E.ENV_IDS] + [("reacher",), ("raw",)]
    tasks += [("predict", p, b) for p in ("hinf", "lin-brandt") for b in ((1, 64) if tiny else (1, 64, 256, 1024))]
    tasks += [("batched", n) for n in sizes] + [("sync", n) for n in vec_n] + [("async", n) for n in async_n]
    out = {"env_steps_per_s": {}, "hinf_predict_batch_us": {}, "lin_brandt_predict_batch_us": {},
           "batched_steps_per_s": {}, "sync_vector_steps_per_s": {}, "async_vector_steps_per_s": {}}
    for t in tqdm(tasks, desc="bench", disable=not progress):
        kind = t[0]
        if kind == "env":
            out["env_steps_per_s"][t[1]] = env_steps_per_s(t[1], steps)
        elif kind == "reacher":
            out["reacher_v5_steps_per_s"] = env_steps_per_s("Reacher-v5", steps)
        elif kind == "raw":
            out["raw_mj_step_per_s"], out["physics_steps_per_control_step"] = raw_mj_step_per_s(steps)
        elif kind == "predict":
            key = "hinf" if t[1] == "hinf" else "lin_brandt"
            out[f"{key}_predict_batch_us"][str(t[2])] = predict_us(t[1], t[2], max(5, calls // max(1, t[2] // 16)))
        elif kind == "batched":  # ~0.3 s of stepping per timing at every size
            out["batched_steps_per_s"][str(t[1])] = batched_steps_per_s(t[1], max(5, steps // max(1, t[1] // 2)))
        else:
            out[f"{kind}_vector_steps_per_s"][str(t[1])] = vector_steps_per_s(kind, t[1], max(5, steps // (5 * t[1])))
    out["hinf_predict_us"] = out["hinf_predict_batch_us"]["1"]
    out["lin_brandt_predict_us"] = out["lin_brandt_predict_batch_us"]["1"]
    out["raw_control_steps_per_s"] = out["raw_mj_step_per_s"] / out["physics_steps_per_control_step"]
    for name, fn in SECTIONS.items():
        out[name] = fn(tiny)
    out["leaderboard_wall_s"] = _leaderboard_wall(leaderboard_meta, run_leaderboard)
    # where that figure comes from: this run, the leaderboard command's own record, or nowhere
    out["leaderboard_wall_source"] = ("measured in this run" if run_leaderboard else
                                      f"read from {leaderboard_meta}" if out["leaderboard_wall_s"] is not None else None)
    out["machine"] = machine()
    out["ratios"] = {
        "uarm_aaa_over_reacher_v5": out["env_steps_per_s"][UARM] / out["reacher_v5_steps_per_s"],
        "uarm_aaa_over_raw_control_steps": out["env_steps_per_s"][UARM] / out["raw_control_steps_per_s"],
        "batched_over_sync": {n: out["batched_steps_per_s"][n] / out["sync_vector_steps_per_s"][n]
                              for n in out["batched_steps_per_s"] if n in out["sync_vector_steps_per_s"]},
    }
    return out


def _leaderboard_wall(meta: str, run: bool):
    if run:
        import tempfile

        from .leaderboard import run_leaderboard

        with tempfile.TemporaryDirectory() as d:
            return run_leaderboard(os.path.join(d, "leaderboard.csv"), progress=False)["wall_s"]
    if os.path.exists(meta):
        return json.load(open(meta)).get("wall_s")
    return None
