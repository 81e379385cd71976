algo: sac
env_id: robustarms/UArmII-AAP-v1
seed: 2
timesteps: 1500000
residual: null
device: auto
n_envs: 1
stagger: false
action_noise_std: null
normalize_reward: true
normalize_obs: true
features: error_fine
progress_input: true
action_repeat: 1
nominal_fraction: 0.0
reward:
  abs_weight: 0.1
  bonus_weight: 0.0
  bonus_width_deg: 1.0
  locked_weight: 0.3
robust: null
env_kwargs: {}
scale: 0.6
hyperparameters:
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -6.0
  policy_kwargs:
    net_arch:
    - 256
    - 256
