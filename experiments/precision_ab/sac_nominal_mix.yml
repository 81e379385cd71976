# precision A/B candidate 'sac_nominal_mix': the shipped PAP and APP SAC entries (sac_passive_fine.yml on PAP,
# sac_passive_fine_wide.yml on APP) with a quarter of the training episodes at the nominal command's conditions
# (nominal_fraction 0.25: load 0, no disturbance), where those agents track worst (PAP 0.65° RMS at load 0,
# 0.28° at 1.0; APP 1.07° at 0, 0.41° at 0.05; no disturbance). Used to continue the shipped runs
# (--resume from their 2M and 1.5M steps: both lost their precision), then from scratch on PAP (2M, about
# 1.7 hours here: the shipped PAP SAC) and APP (1.5M, 2.2 hours: 1.60° / 5.19° / 0 nominal, not shipped)
default:
  policy: MlpPolicy
  normalize_reward: true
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
  target_entropy: -3.0
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
  nominal_fraction: 0.25
robustarms/UArmII-PAP-v1: {action_scale: 0.6, n_timesteps: 2000000, policy_kwargs: {net_arch: [64, 64]}}
robustarms/UArmII-APP-v1: {action_scale: 1.0, n_timesteps: 1500000, policy_kwargs: {net_arch: [256, 256]}}
