"""Training speed: SB3 env steps per second on the batched VecEnv against ``DummyVecEnv``.

Registered as the ``train_steps_per_s`` section of ``robustarms bench`` (``bench.json``): for each
algorithm, the shipped hyperparameters with the same samples per update, laid out as few envs ×
many steps on ``DummyVecEnv`` and many envs × few steps on the batched env (PPO 4 × 1024 against
64 × 64; SAC and TD3 1 env against 8), one torch thread, with train/speedups.py's speed-ups applied as
``robustarms train`` applies them, measured in one run.
"""

from __future__ import annotations

import time

LAYOUTS = {  # algo → {kind: (n_envs, hyperparameter overrides)}
    "ppo": {"dummy": (4, {"n_steps": 1024}), "batched": (64, {"n_steps": 64})},
    "sac": {"dummy": (1, {}), "batched": (8, {})},
    "td3": {"dummy": (1, {}), "batched": (8, {})},
}
ENV = "robustarms/UArmII-AAA-v1"


def train_rate(algo: str, kind: str, steps: int) -> float:
    """Env steps/s of ``steps`` training steps (after one warm-up update) with the layout ``kind``."""
    import stable_baselines3 as sb3
    import torch

    from .speedups import apply_all
    from .train import make_train_env, plan

    torch.set_num_threads(1)
    config = plan(algo, ENV)  # the shipped settings of ENV, as `robustarms train` resolves them
    hp = dict(config.hyperparameters)
    n_envs, over = LAYOUTS[algo][kind]
    hp.update(over)
    if "learning_starts" in hp:
        hp["learning_starts"] = min(hp["learning_starts"], 200)
    venv = make_train_env(config, n_envs, vec_env="batched" if kind == "batched" else "dummy")
    model = getattr(sb3, algo.upper())(env=venv, seed=0, device="cpu", verbose=0, **hp)
    apply_all(model, venv)
    warm = n_envs * hp.get("n_steps", 1) if algo == "ppo" else 400
    model.learn(warm)
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return (model.num_timesteps - warm) / (time.perf_counter() - start)


def bench_steps(algo: str, tiny: bool = False) -> int:
    """The env steps ``train_steps_per_s`` times for ``algo`` (``tiny``: the smoke size)."""
    return (256 if algo == "ppo" else 64) if tiny else (3 * 4096 if algo == "ppo" else 2000)


def train_steps_per_s(tiny: bool = False) -> dict:
    """``{algo: {"dummy": steps/s, "batched": steps/s, "speed_up": batched/dummy}}``."""
    out = {}
    for algo in LAYOUTS:
        steps = bench_steps(algo, tiny)
        d, b = train_rate(algo, "dummy", steps), train_rate(algo, "batched", steps)
        out[algo] = {"dummy": d, "batched": b, "speed_up": b / d}
    return out
