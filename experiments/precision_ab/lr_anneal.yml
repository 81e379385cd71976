# precision A/B candidate 'lr_anneal': action_range_locked_wide.yml (the shipped AAP/APP PPO recipe) with the
# learning rate annealed linearly to 0 over the run (rl-baselines3-zoo's lin_3e-4) instead of a constant 3e-4:
# the shipped AAP agent's nominal error comes from joint 0 during joint 1's fast swings (3.6° RMS in phase 0,
# 1.7° in phase 1; H∞ 0.43° / 0.03°), and training on at the constant rate did not shrink it (resumed 2M → 4M:
# nominal RMS 1.87° at 2.25M, 1.57° at 2.5M, 6.06° at 4M)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 500000
  action_scale: 0.1
  residual_scale: 0.02
  n_envs: 4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: lin_3e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 256
    - 256
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.01
    locked_weight: 0.01
robustarms/UArmII-AAP-v1: {action_scale: 0.6}
robustarms/UArmII-PAA-v1: {action_scale: 0.3}
robustarms/UArmII-APA-v1: {action_scale: 0.2}
robustarms/UArmII-APP-v1: {action_scale: 1.0}
robustarms/UArmII-PAP-v1: {action_scale: 0.6}
robustarms/UArmII-PPA-v1: {action_scale: 0.8}
