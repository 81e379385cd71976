# precision A/B candidate 'sde': error_fine_abs.yml with generalized state-dependent exploration
# (rl-baselines3-zoo's PPO setting for the PyBullet MuJoCo-like tasks: use_sde, sde_sample_freq 4,
# log_std_init -2): exploration noise that stays coherent over steps, as swinging a passive joint
# through its neighbour needs, where independent per-step noise averages out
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
  use_sde: true
  sde_sample_freq: 4
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -2.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.01
