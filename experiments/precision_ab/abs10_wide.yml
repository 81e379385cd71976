# precision A/B candidate 'abs10_wide': action_range_locked_wide.yml (AAP's PPO then shipped) with the constant-slope
# error term ten times as steep (abs_weight 0.1): AAP's error is joint 0's while joint 1 swings the
# passive joint (3.6° RMS in phase 0), where the 0.01 slope may be too weak against the env's e² reward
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
  learning_rate: 0.0003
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
    abs_weight: 0.1
    locked_weight: 0.01
robustarms/UArmII-AAP-v1: {action_scale: 0.6}
