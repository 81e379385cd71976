# PPO hyperparameters, keyed by environment id (see sac.yml for the rules and for action_scale and
# residual_scale). log_std_init −1 explores with σ ≈ 0.37 of the scaled range (≈ 4 % of the limits).
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 1500000
  action_scale: 0.1
  residual_scale: 0.02
  # why: docs/hyperparameters.md (ppo.yml, n_envs)
  n_envs: 4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
  # why: docs/hyperparameters.md (ppo.yml, residual)
  residual: {features: error_integral, normalize_obs: true, reward: {}, nominal_fraction: 0.0}
  # the robust kind (robustarms train --robust): randomized plant and perturbations in half the draws,
  # the worst-case search as an adversary every 200k steps for a quarter of the episodes
  robust: {probability: 0.5, adversary_every: 200000, adversary_fraction: 0.25, population: 8, iterations: 2}
  # why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-AAA-v1)
robustarms/UArmII-AAA-v1: &fine_abs
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  n_timesteps: 500000
robustarms/SCARA-v0: &scara
  gamma: 0.995
  action_scale: 0.02   # see sac.yml
  residual_scale: 0.005
  env_kwargs:   # training only: ending the episode by spinning up past max_speed must cost more
    divergence_penalty: 100000.0   # than tracking badly for the rest of it (8000 steps of e² up to ~10)
# why: docs/hyperparameters.md (ppo.yml, robustarms/SCARA-v1)
robustarms/SCARA-v1:
  <<: *scara
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  action_repeat: 10
  gamma: 0.99
  n_steps: 256
  n_timesteps: 1000000
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  residual: {features: error_integral, normalize_obs: true, reward: {}, action_repeat: 1, gamma: 0.995, n_steps: 1024}
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-PAP-v1)
robustarms/UArmII-PAP-v1: &passive
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
  n_timesteps: 6000000
  action_scale: 0.6
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-APA-v1)
robustarms/UArmII-APA-v1: {<<: *passive, action_scale: 0.2, n_timesteps: 2000000,
                           reward: {abs_weight: 0.1, locked_weight: 0.1}}
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-AAP-v1)
robustarms/UArmII-AAP-v1:
  <<: *passive
  action_scale: 0.6
  n_timesteps: 2000000
  policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}
  reward: {abs_weight: 0.1, locked_weight: 0.1}
  # the residual-ppo (500k, --timesteps 500000) was trained before the wide networks: it keeps [64, 64]
  residual: &residual64 {features: error_integral, normalize_obs: true, reward: {}, nominal_fraction: 0.0,
                         policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}}
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-APP-v1)
robustarms/UArmII-APP-v1:
  <<: *passive
  action_scale: 1.0
  n_timesteps: 2000000
  policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}
  nominal_fraction: 0.25
  residual: *residual64
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-PAA-v1)
robustarms/UArmII-PAA-v1: {<<: *passive, action_scale: 0.3, n_timesteps: 4000000}
# why: docs/hyperparameters.md (ppo.yml, robustarms/UArmII-PPA-v1)
robustarms/UArmII-PPA-v1: {<<: *passive, action_scale: 0.8, n_timesteps: 4000000,
                           reward: {abs_weight: 0.1, locked_weight: 0.1}}
