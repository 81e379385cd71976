# SAC hyperparameters, keyed by environment id; `default` applies where an id has no entry and is
# the base an entry overrides. Read with yaml.safe_load. Small networks keep shipped models small.
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 100000
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.99
  tau: 0.005
  train_freq: 4       # one gradient step per 4 env steps (about 540 steps/s on one core here)
  gradient_steps: 1
  policy_kwargs:
    net_arch: [64, 64]
robustarms/SCARA-v0:
  gamma: 0.995   # 10 ms steps and an 80 s regulation: a longer horizon
  n_timesteps: 160000
