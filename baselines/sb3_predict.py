"""SB3's ``predict`` for a Box observation and action, without its per-call overhead.

``BasePolicy.predict`` sets eval mode on every call by walking all the policy's modules
(``set_training_mode``: 0.15 ms of a 0.5 ms call on a batch of 48 observations, measured on a
leaderboard pair, where an agent is asked once per control step). :func:`predict` does SB3's other
operations in the same order once the policy is in eval mode, and for a Gaussian actor-critic's
deterministic action takes the mean without building the distribution, so its actions are bitwise
SB3's (tests/test_agent_inputs.py); anything else (other spaces, a mis-shaped observation) goes to
SB3's own.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces


def predict(model, observation, deterministic: bool = True, state=None, episode_start=None):
    """``model.predict(observation, …)``: for an SB3 model ``(actions, None)`` as described above; any
    other policy (an analytic law, a wrapper with its own ``predict``) is asked itself."""
    import torch as th

    if not hasattr(model, "policy"):  # SB3's signature; a recurrent state only where there is one
        extra = {} if state is None and episode_start is None else {"state": state, "episode_start": episode_start}
        return model.predict(observation, deterministic=deterministic, **extra)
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
        actions = _gaussian_mean(policy, obs) if deterministic else None
        if actions is None:
            actions = policy._predict(obs, deterministic=deterministic)
    actions = actions.cpu().numpy().reshape((-1, *policy.action_space.shape))
    if policy.squash_output:
        actions = policy.unscale_action(actions)
    else:
        actions = np.clip(actions, policy.action_space.low, policy.action_space.high)
    return (actions if x.ndim > len(obs_shape) else actions.squeeze(axis=0)), None


def _gaussian_mean(policy, obs):
    """The deterministic action of an actor-critic policy with a diagonal Gaussian (PPO, A2C): the
    mean ``action_net(forward_actor(features))`` that SB3's ``mode()`` returns, without building the
    torch distribution around it (a third of a call); None for other policies."""
    from stable_baselines3.common.distributions import DiagGaussianDistribution
    from stable_baselines3.common.policies import ActorCriticPolicy, BaseModel

    if not (isinstance(policy, ActorCriticPolicy) and type(policy.action_dist) is DiagGaussianDistribution):
        return None
    features = BaseModel.extract_features(policy, obs, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))
