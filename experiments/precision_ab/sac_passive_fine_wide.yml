# precision A/B candidate 'sac_passive_fine_wide': sac_passive_fine.yml (error_fine, normalised observations, the
# constant slope, the locked-joint term, each id's widened action range) with networks four times as wide,
# [256, 256] — what carried plain PPO on AAP and APP, where with [64, 64] AAP ended 4–19° off (ppo.yml)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1000000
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
    - 256
    - 256
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
robustarms/UArmII-AAP-v1: {action_scale: 0.6, target_entropy: -6.0}
robustarms/UArmII-APP-v1: {action_scale: 1.0, target_entropy: -3.0}
