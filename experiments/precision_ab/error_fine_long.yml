# precision A/B candidate 'error_fine_long': error_obs.yml plus {'features': 'error_fine', 'n_timesteps': 1500000, 'learning_rate': 'lin_3e-4'}
# error_fine for three times the budget, the learning rate annealed to 0
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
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
    - 64
    - 64
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
