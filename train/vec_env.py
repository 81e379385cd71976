"""SB3 training on the batched env: a stable-baselines3 ``VecEnv`` over :class:`BatchedArmEnv`.

``robustarms train`` uses it when ``n_envs > 1``: the N instances step in one ``mujoco.rollout``
call, where SB3's ``DummyVecEnv`` steps N single envs one after the other. It gives the transitions
``DummyVecEnv`` of the same env (and the same action wrapper) gives for the same seeds — observations,
rewards, dones, ``terminal_observation`` and ``TimeLimit.truncated`` in the infos at autoreset (tested),
up to the round-off of the single env's reference (≈1e-16).

SB3 resets an instance in the same step that ends its episode and returns the new episode's first
observation; the batched env follows Gymnasium's NEXT_STEP mode, so the adapter resets the finished
instances (``reset_mask``) right after the step. The residual or scaled action of
``robustarms.baselines.residual.compose`` is applied here, on the raw observation, so that
``VecNormalize`` (which wraps this adapter) changes only what the agent sees, as with the single
env's ``ResidualWrapper``. Wrap it in ``VecMonitor`` for episode statistics.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from robustarms.baselines.residual import check_scale, compose
from robustarms.envs.batched import BatchedArmEnv

from .shaping import NOMINAL, check_nominal_fraction, nominal_choice, nominal_rng


class BatchedVecEnv(VecEnv):
    """``num_envs`` instances of ``env_id`` as an SB3 ``VecEnv``.

    Parameters
    ----------
    env_id : str
        A robustarms id.
    num_envs : int
        Instances, stepped together.
    base : policy or None
        An analytic policy the agent's action is a residual over (None: a plain agent).
    scale : float
        The learned action's bound as a fraction of the torque limits (1: the whole range, as the
        env's own action space, and no composition at all).
    env_kwargs : dict, optional
        Keyword arguments of the environment.
    threads : int, optional
        Threads of the physics rollout.
    stagger : bool
        Spread the instances over the episode: at :meth:`reset` instance i's episode is cut
        (truncated, SB3 bootstraps it) after ``T − ⌊i·T/N⌋`` steps, ``T`` the episode's length, so that
        from then on the N instances run N evenly spaced parts of the episode and each PPO update sees
        every part of it. Without it the instances step in lockstep and a 64-step update of 64 instances
        sees one 64-step window of every episode.
    nominal_fraction : float
        Probability that an instance's new episode runs at the nominal conditions (no load, no
        disturbance; :func:`~robustarms.train.shaping.nominal_choice`) instead of its own draw.
    full_infos : bool
        Copy the env's whole ``info`` into each instance's dict, as ``DummyVecEnv`` does (time, phase,
        load, torques, the reward terms, …). Off by default: SB3 reads only ``terminal_observation``
        and ``TimeLimit.truncated``, and splitting the arrays per instance cost as much as the physics
        (1.4 ms against 1.2 ms a step at N = 64).
    """

    def __init__(self, env_id: str, num_envs: int, base=None, scale: float = 1.0, env_kwargs: dict | None = None,
                 threads: int | None = None, full_infos: bool = False, stagger: bool = False,
                 nominal_fraction: float = 0.0):
        self.full_infos, self.stagger = bool(full_infos), bool(stagger)
        self.nominal_fraction = check_nominal_fraction(nominal_fraction)
        self._nominal_rngs = [nominal_rng(None) for _ in range(num_envs)]
        self.venv = BatchedArmEnv(env_id, num_envs, threads, **(env_kwargs or {}))
        self.base, self.scale = base, check_scale(scale)
        self.compose = base is not None or self.scale != 1.0
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self.render_mode = None
        self.metadata = {"render_modes": []}
        self._obs = None
        self._actions = None
        self._cut = None  # per instance: the step its staggered first episode is cut at (-1: none)

    # --- SB3's VecEnv API ------------------------------------------------------------------------
    def reset(self):
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        if seeds is not None:  # one generator per instance, as NominalEpisodes seeds a single env's
            self._nominal_rngs = [nominal_rng(s) for s in seeds]
        self._obs, info = self.venv.reset(seed=seeds, options=self._nominal(np.ones(self.num_envs, bool)))
        self.reset_infos = self._split(info) if self.full_infos else [{} for _ in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        if self.stagger:
            T, N = self.venv.task_spec.episode_steps, self.num_envs
            self._cut = T - (np.arange(N) * T) // N  # instance 0 runs its whole first episode
            self._steps = np.zeros(N, dtype=np.int64)
        return self._obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        a = compose(self.base, self._obs, self._actions, self.scale) if self.compose else self._actions
        obs, rewards, terminated, truncated, info = self.venv.step(a)
        if self._cut is not None:
            truncated = self._staggered(terminated, truncated)
        dones = terminated | truncated
        infos = self._split(info) if self.full_infos else [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = obs[i].copy()
        for i in range(self.num_envs):
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():  # SB3 resets in the same step: the next observation is the new episode's first
            reset_obs, _ = self.venv.reset(options={"reset_mask": dones, **self._nominal(dones)})
            obs = np.where(dones[:, None], reset_obs, obs)
        self._obs = obs
        return obs.copy(), rewards.astype(np.float32), dones, infos

    def _nominal(self, mask: np.ndarray) -> dict:
        """Per-instance reset options putting each instance of ``mask`` at the nominal conditions with
        probability ``nominal_fraction`` (None: the instance's own draw; nothing drawn when it is 0).
        Called at episode ends only, so the loop over the finished instances is off the step's path."""
        if self.nominal_fraction == 0.0:
            return {}
        picks = {i: nominal_choice(self._nominal_rngs[i], self.nominal_fraction) for i in np.flatnonzero(mask)}
        return {key: [picks.get(i, {}).get(key) for i in range(self.num_envs)] for key in NOMINAL}

    def _staggered(self, terminated, truncated):
        """``truncated`` with the staggered first episodes cut; instances past theirs run freely."""
        self._steps += 1
        cut = (self._cut > 0) & (self._steps >= self._cut) & ~terminated
        ended = terminated | truncated | cut
        self._cut[ended] = -1  # one cut per instance: every later episode runs its whole length
        if (self._cut < 0).all():
            self._cut = None
        return truncated | cut

    @staticmethod
    def _split(info: dict) -> list[dict]:
        """The batched env's info arrays as one dict per instance (scalars as Python numbers)."""
        n = len(info["time"])
        out = [{} for _ in range(n)]
        for k, v in info.items():
            for i in range(n):
                x = v[i]
                out[i][k] = x.item() if np.ndim(x) == 0 else x
        return out

    def close(self) -> None:
        self.venv.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs

    # every instance runs the same task: attributes and methods are its TaskSpec's
    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return [getattr(self.venv.task_spec, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"BatchedVecEnv cannot set {attr_name!r}: its instances share one task; "
                             f"pass it as an environment keyword argument instead")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        method = getattr(self.venv.task_spec, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]
