# precision A/B candidate 'error_obs_stagger': error_obs.yml plus {'n_envs': 64, 'n_steps': 64, 'stagger': True, 'learning_rate': 'lin_3e-4', 'n_timesteps': 3000000}
# a long budget on the batched env: 64 instances spread over the episode, the learning rate annealed to 0
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 3000000
  action_scale: 0.1
  residual_scale: 0.02
  n_envs: 64
  n_steps: 64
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
  features: error
  normalize_obs: true
  stagger: true
