# precision A/B candidate 'locked': error_fine_abs.yml plus locked_weight 0.01: a braked joint's distance
# from its held reference charged every step it stays locked (the env's reward counts controlled joints
# only, so a passive joint's end-of-phase error, which the final error keeps, cost nothing after its phase)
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
    - 64
    - 64
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.01
    locked_weight: 0.01
