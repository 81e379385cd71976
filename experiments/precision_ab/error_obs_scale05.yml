# precision A/B candidate 'error_obs_scale05': error_obs with action_scale 0.05 (±5 % of the torque limits)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
  action_scale: 0.05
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
  features: error
  normalize_obs: true
