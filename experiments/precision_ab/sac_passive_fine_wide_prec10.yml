# precision A/B candidate 'sac_passive_fine_wide_prec10': sac_passive_fine_wide.yml (the shipped APP SAC's recipe:
# error_fine, normalised observations, the constant slope, the locked-joint term, [256, 256], each id's widened
# action range) with both precision terms ten times as steep (abs_weight and locked_weight 0.1) — what carried
# plain PPO on AAP (abs10_locked10_wide) and improved PPA and APA (action_range_locked_prec10)
# Seed 0, stopped at 1.1M of 1.5M by the session (seeds 100–109, nominal / randomized RMS / final / success;
# results.csv): APP 0.49° / 0.14° / 1.0 and 0.34° / 0.21° / 1.0 (shipped; 0.01 gave 1.07° / 0.79° / 1.0 at 1.5M);
# AAP 0.56° / 2.20° / 0 and 0.42° / 0.63° / 1.0 (shipped; 0.01 gave 9.43° / 16.6° / 0 at 1M)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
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
  reward: {abs_weight: 0.1, locked_weight: 0.1}
robustarms/UArmII-AAP-v1: {action_scale: 0.6, target_entropy: -6.0}
robustarms/UArmII-APP-v1: {action_scale: 1.0, target_entropy: -3.0}
