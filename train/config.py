"""A training run's configuration, typed: :class:`RunConfig` is what :func:`robustarms.train.train.plan`
resolves from the command line and the hyperparameter file (every value checked there), what the run
is built from, and what its ``config.yml`` records (:meth:`RunConfig.to_dict`, in this field order).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field


@dataclass(frozen=True)
class RunConfig:
    """One run, resolved. The defaults are the neutral choices (a plain agent on the env as registered, its
    observation as it is); :func:`~robustarms.train.train.plan` gives every field from the hyperparameter file.

    Attributes
    ----------
    algo, env_id, seed, timesteps
        The algorithm (ppo, sac, td3), the environment id, the run's seed (agent and training
        episodes) and the agent steps in all (decisions: ``action_repeat`` control steps each).
    residual
        The registered law a residual is learned over (None: a plain agent).
    device
        The torch device (auto, cpu, cuda, cuda:N).
    n_envs, stagger
        Training instances (more than one: the batched env) and whether their episodes start spread
        over the horizon (batched env only).
    action_noise_std
        Gaussian exploration noise of the off-policy algorithms, a fraction of the action range (None: none).
    normalize_reward, normalize_obs
        VecNormalize on rewards, on observations.
    features, progress_input, action_repeat
        What the agent sees (:mod:`robustarms.baselines.agent_inputs`), whether it sees the phase
        progress, and for how many control steps each decision is held.
    nominal_fraction
        The share of training episodes at the benchmark's nominal conditions (0 with ``robust``).
    reward
        The training reward's precision terms (:func:`robustarms.train.shaping.check_reward`; {} the env's own).
    robust
        The robust kind's settings (:func:`robustarms.train.robust.check_robust`; None: not the robust kind).
    env_kwargs
        Keywords of the training env only (evaluation runs the id as registered).
    scale
        The learned action's bound as a fraction of the torque limits (of the residual, or of a plain agent).
    hyperparameters
        The algorithm's own arguments, as SB3 takes them (schedules as ``lin_<value>``).
    """

    algo: str
    env_id: str
    seed: int = 0
    timesteps: int = 100000
    residual: str | None = None
    device: str = "auto"
    n_envs: int = 1
    stagger: bool = False
    action_noise_std: float | None = None
    normalize_reward: bool = False
    normalize_obs: bool = False
    features: str = "raw"
    progress_input: bool = True
    action_repeat: int = 1
    nominal_fraction: float = 0.0
    reward: dict | None = None
    robust: dict | None = None
    env_kwargs: dict | None = None
    scale: float = 1.0
    hyperparameters: dict = field(default_factory=dict)

    @property
    def gamma(self) -> float:
        """The discount, for VecNormalize's reward statistics (SB3's default where the file gives none)."""
        return self.hyperparameters.get("gamma", 0.99)

    @property
    def normalizing(self) -> bool:
        return bool(self.normalize_reward or self.normalize_obs)

    @property
    def plain_inputs(self) -> bool:
        """The agent sees the env's observation as it is (no features, normalisation, repeat or held progress)."""
        return self.features == "raw" and not self.normalize_obs and self.progress_input and self.action_repeat == 1

    def to_dict(self) -> dict:
        """``config.yml``'s content (a deep copy: the run may not change it through the dict)."""
        return dataclasses.asdict(self)
