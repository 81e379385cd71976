# precision A/B candidate 'action_range_locked_prec10': action_range_locked.yml (the shipped PPO on APA, PAA, PAP,
# PPA) with both precision terms ten times as steep (abs_weight 0.1, locked_weight 0.1: what carried AAP's PPO,
# abs10_locked10_wide)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 500000
  action_scale: 0.1
  residual_scale: 0.02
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
    net_arch:
    - 64
    - 64
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.1
    locked_weight: 0.1
robustarms/UArmII-AAP-v1: {action_scale: 0.6}
robustarms/UArmII-PAA-v1: {action_scale: 0.3}
robustarms/UArmII-APA-v1: {action_scale: 0.2}
robustarms/UArmII-APP-v1: {action_scale: 1.0}
robustarms/UArmII-PAP-v1: {action_scale: 0.6}
robustarms/UArmII-PPA-v1: {action_scale: 0.8}
