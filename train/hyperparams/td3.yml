# TD3 hyperparameters, keyed by environment id (see sac.yml for the rules and the scales).
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 100000
  action_scale: 0.1
  residual_scale: 0.02
  learning_rate: 0.001
  buffer_size: 200000
  batch_size: 256
  learning_starts: 2000
  gamma: 0.99
  train_freq: 1
  action_noise_std: 0.1   # Gaussian exploration noise, as a fraction of the action range
  policy_kwargs:
    net_arch: [64, 64]
