algo: sac
env_id: robustarms/SCARA-v0
seed: 0
timesteps: 160000
residual: null
scale: 0.2
device: auto
hyperparameters:
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.995
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  policy_kwargs:
    net_arch:
    - 64
    - 64
