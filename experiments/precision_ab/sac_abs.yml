# precision A/B candidate 'sac_abs': sac.yml's default entry, 500k steps (the raw observation SAC ships with),
# plus the constant-slope reward
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 500000
  action_scale: 0.1
  residual_scale: 0.02
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -9.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
  reward: {abs_weight: 0.01}
