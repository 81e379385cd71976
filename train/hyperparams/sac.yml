# why: docs/hyperparameters.md (sac.yml, default)
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 200000
  action_scale: 0.1
  residual_scale: 0.02
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4       # one gradient step per 4 env steps (about 540 steps/s on one core here)
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -9.0   # three active joints
  policy_kwargs:
    net_arch: [64, 64]
robustarms/UArmII-AAP-v0:
  target_entropy: -6.0
robustarms/UArmII-APA-v0: &uarmii_apa
  target_entropy: -6.0
robustarms/UArmII-PAA-v0: &uarmii_paa
  target_entropy: -6.0
robustarms/UArmII-APP-v0: &uarmii_app
  target_entropy: -3.0
robustarms/UArmII-PAP-v0: &uarmii_pap
  target_entropy: -3.0
robustarms/UArmII-PPA-v0: &uarmii_ppa
  target_entropy: -3.0
robustarms/SCARA-v0: &scara
  gamma: 0.995   # 10 ms steps and an 80 s regulation: a longer horizon
  target_entropy: -6.0
  action_scale: 0.02   # a fifth of the UArm's: at 0.1 the light arm spins (PPO: 3700° RMS)
  residual_scale: 0.005  # H∞'s torque RMS here is 0.0014 N·m
  env_kwargs:   # training only: ending the episode by spinning up past max_speed must cost more
    divergence_penalty: 100000.0   # than tracking badly for the rest of it (8000 steps of e² up to ~10)
# why: docs/hyperparameters.md (sac.yml, robustarms/UArmII-AAA-v1)
robustarms/UArmII-AAA-v1:
  n_timesteps: 500000
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
# why: docs/hyperparameters.md (sac.yml, robustarms/UArmII-APA-v1)
robustarms/UArmII-APA-v1: &sac_passive
  <<: *uarmii_apa
  n_timesteps: 1000000
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
  action_scale: 0.2
# PAA-v1: the same, range 0.3, 2M (sac_passive_fine, 1M, then --resume --timesteps 2000000): nominal 0.48° / 0.39° /
# 1.0, randomized 0.22° / 0.34° / 1.0 (at 1M 1.28° / 3.43° / 0 and 1.31° / 2.40° / 0)
robustarms/UArmII-PAA-v1: {<<: *sac_passive, action_scale: 0.3, n_timesteps: 2000000}
# why: docs/hyperparameters.md (sac.yml, robustarms/UArmII-APP-v1)
robustarms/UArmII-APP-v1:
  <<: *sac_passive
  target_entropy: -3.0
  action_scale: 1.0
  n_timesteps: 1100000   # the recipe's budget: flat (swinging) from ~600k, and never seen past 1.1M
  policy_kwargs: {net_arch: [256, 256]}
  reward: {abs_weight: 0.1, locked_weight: 0.1}
# why: docs/hyperparameters.md (sac.yml, robustarms/UArmII-AAP-v1)
robustarms/UArmII-AAP-v1:
  <<: *sac_passive
  target_entropy: -6.0
  action_scale: 0.6
  n_timesteps: 1500000
  policy_kwargs: {net_arch: [256, 256]}
  reward: {abs_weight: 0.1, locked_weight: 0.3}
# why: docs/hyperparameters.md (sac.yml, robustarms/UArmII-PAP-v1)
robustarms/UArmII-PAP-v1: {<<: *sac_passive, target_entropy: -3.0, action_scale: 0.6, n_timesteps: 2000000,
                           nominal_fraction: 0.25}
# PPA-v1: the same, range 0.8, 1M (sac_passive_fine): nominal 0.18° / 0.19° / 1.0, randomized 0.20° / 0.14° / 1.0
# (at 500k, on the curve's 3 episodes: 0.59° / 2.96°)
robustarms/UArmII-PPA-v1: {<<: *sac_passive, target_entropy: -3.0, action_scale: 0.8}
# why: docs/hyperparameters.md (sac.yml, robustarms/SCARA-v1)
robustarms/SCARA-v1:
  <<: *scara
  gamma: 0.99
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  progress_input: false
  action_repeat: 10
  n_timesteps: 1000000
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
