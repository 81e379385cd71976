# precision A/B candidate 'sac_passive_fine': sac_passive.yml (the constant slope, the locked-joint term, each id's
# widened action range, 500k) with sac_fine_abs's inputs (error_fine, normalised observations; on AAA 0.36° nominal RMS)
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
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
robustarms/UArmII-APA-v1: {action_scale: 0.2, target_entropy: -6.0}
robustarms/UArmII-PAP-v1: {action_scale: 0.6, target_entropy: -3.0}
robustarms/UArmII-PPA-v1: {action_scale: 0.8, target_entropy: -3.0}
robustarms/UArmII-PAA-v1: {action_scale: 0.3, target_entropy: -6.0}
