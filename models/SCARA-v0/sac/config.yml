algo: sac
env_id: robustarms/SCARA-v0
seed: 0
timesteps: 200000
residual: null
scale: 0.02
device: auto
env_kwargs:
  divergence_penalty: 100000.0
hyperparameters:
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.995
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -6.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
