"""Time one SAC gradient step with per-parameter and multi-tensor (``foreach``) Adam updates (issue 34, item 4).

    python experiments/sac_envs_ab/gradient_step_bench.py [OBS_DIM]

A SAC of sac.yml's default shape (batch 256, [64, 64], one thread) on a stand-in env of the observation
size, its buffer filled, then the best of 3 × 300 gradient steps per variant, alternating. Measured here:
4.0 ms with the multi-tensor update against 4.6–5.2 ms without (train/speedups.py's multi_tensor_updates).
"""

import sys
import time

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import SAC

OBS = gym.spaces.Box(-1, 1, (int(sys.argv[1]) if len(sys.argv) > 1 else 20,), np.float32)
ACT = gym.spaces.Box(-1, 1, (3,), np.float32)


class StandIn(gym.Env):
    observation_space, action_space = OBS, ACT

    def reset(self, seed=None, options=None):
        return OBS.sample(), {}

    def step(self, action):
        return OBS.sample(), 0.0, False, False, {}


def ms_per_step(**policy_kwargs) -> float:
    m = SAC("MlpPolicy", StandIn(), batch_size=256, learning_starts=0, ent_coef="auto_0.01", target_entropy=-9.0,
            policy_kwargs=dict(net_arch=[64, 64], **policy_kwargs), seed=0, device="cpu")
    m.learn(300)  # fill the buffer
    best = float("inf")
    for _ in range(3):
        t = time.perf_counter()
        m.train(gradient_steps=300, batch_size=256)
        best = min(best, (time.perf_counter() - t) / 300)
    return 1e3 * best


if __name__ == "__main__":
    th.set_num_threads(1)
    for _ in range(2):
        print(f"per-parameter Adam: {ms_per_step():.2f} ms a gradient step", flush=True)
        print(f"multi-tensor Adam:  {ms_per_step(optimizer_kwargs={'foreach': True}):.2f} ms a gradient step", flush=True)
