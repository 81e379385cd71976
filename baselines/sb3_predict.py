"""SB3's ``predict`` for a Box observation and action, without its per-call overhead, and with the
deterministic action computed in float64.

``BasePolicy.predict`` sets eval mode on every call by walking all the policy's modules
(``set_training_mode``: 0.15 ms of a 0.5 ms call on a batch of 48 observations, measured on a
leaderboard pair, where an agent is asked once per control step). :func:`predict` does SB3's other
operations in the same order once the policy is in eval mode. A deterministic action of a PPO, SAC or
TD3 MLP policy is its network evaluated in float64 (:func:`deterministic_action_float64`), equal to
SB3's float32 action to float32's rounding (tests/test_agent_inputs.py); a stochastic action, other
networks or spaces, and a mis-shaped observation go to SB3's own.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces


def predict(model, observation, deterministic: bool = True, state=None, episode_start=None):
    """``model.predict(observation, …)``: for an SB3 model ``(actions, None)`` as described above; any
    other policy (an analytic law, a wrapper with its own ``predict``) is asked itself."""
    if not hasattr(model, "policy"):  # SB3's signature; a recurrent state only where there is one
        extra = {} if state is None and episode_start is None else {"state": state, "episode_start": episode_start}
        return model.predict(observation, deterministic=deterministic, **extra)
    import torch as th  # only for an SB3 model: the core install (analytic laws) has no torch
    policy = model.policy
    obs_shape = policy.observation_space.shape
    x = np.array(observation)
    if not (isinstance(policy.observation_space, spaces.Box) and isinstance(policy.action_space, spaces.Box)
            and x.shape[-len(obs_shape):] == obs_shape and x.ndim in (len(obs_shape), len(obs_shape) + 1)):
        return model.predict(observation, deterministic=deterministic)
    if policy.training:
        policy.set_training_mode(False)
    with th.no_grad():
        obs = th.as_tensor(x.reshape((-1, *obs_shape)), device=policy.device)
        actions = deterministic_action_float64(policy, obs) if deterministic else None
        if actions is None:
            actions = policy._predict(obs, deterministic=deterministic)
    actions = actions.cpu().numpy().astype(np.float32).reshape((-1, *policy.action_space.shape))
    if policy.squash_output:
        actions = policy.unscale_action(actions)
    else:
        actions = np.clip(actions, policy.action_space.low, policy.action_space.high)
    return (actions if x.ndim > len(obs_shape) else actions.squeeze(axis=0)), None


def deterministic_action_float64(policy, obs):
    """The deterministic action of a PPO (diagonal Gaussian), SAC (no gSDE) or TD3 policy, computed in
    float64 from its float32 weights; None for any other policy or network.

    Why float64: a float32 forward pass rounds differently on different CPUs (MKL picks its kernels by
    instruction set), and the arm's closed loop can amplify a last-bit difference in an action into a
    different episode. The shipped AAP-v1 SAC scored 0.556° RMS at nominal (seeds 100–109) on the
    machine that trained it and 0.763° on a 2-core AMD EPYC (AVX2), the same weights and seeds; on that
    EPYC, MKL_CBWR=COMPATIBLE alone moved AAP-v1 PPO's seed-0 RMS from 0.1353° to 0.1371°. In float64
    the three MKL branches tried (default, COMPATIBLE, AVX) gave bitwise the same episodes. The result
    is rounded to float32, the dtype SB3 returns.
    """
    import torch as th
    from stable_baselines3.common.distributions import DiagGaussianDistribution
    from stable_baselines3.common.policies import ActorCriticPolicy

    x = obs.double()
    if isinstance(policy, ActorCriticPolicy):
        if type(policy.action_dist) is not DiagGaussianDistribution:
            return None
        features = _flatten(policy.pi_features_extractor, x)
        hidden = _float64(policy.mlp_extractor.policy_net, features)
        return _float64(policy.action_net, hidden)
    actor = getattr(policy, "actor", None)
    if actor is None or getattr(actor, "use_sde", False):
        return None
    features = _flatten(actor.features_extractor, x)
    if hasattr(actor, "latent_pi"):  # SAC: tanh of the Gaussian's mean
        mean = _float64(actor.mu, _float64(actor.latent_pi, features))
        return None if mean is None else th.tanh(mean)
    return _float64(actor.mu, features)  # TD3: mu ends in its own tanh


def _flatten(extractor, x):
    from stable_baselines3.common.torch_layers import FlattenExtractor

    return x.reshape(len(x), -1) if type(extractor) is FlattenExtractor else None


def _float64(module, x):
    """``module(x)`` in float64 for a Linear, an elementwise activation, or a Sequential of them; None
    for anything else (or when ``x`` is None), so that the caller falls back to SB3's own forward."""
    from torch import nn

    if x is None:
        return None
    if isinstance(module, nn.Sequential):
        for m in module:
            x = _float64(m, x)
            if x is None:
                return None
        return x
    if type(module) is nn.Linear:
        return nn.functional.linear(x, module.weight.double(), None if module.bias is None else module.bias.double())
    if type(module) in (nn.ReLU, nn.Tanh, nn.ELU, nn.LeakyReLU, nn.SiLU, nn.GELU, nn.Sigmoid, nn.Identity, nn.Softplus):
        return module(x)  # elementwise: the same in any dtype
    return None
