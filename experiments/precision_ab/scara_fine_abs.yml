# precision A/B candidate 'scara_fine_abs': ppo.yml's SCARA-v1 entry (10 s training episodes from start
# angles spread ±0.5 rad, the divergence penalty, γ 0.995, action_scale 0.02) with AAA's recipe in place of
# the error features: error_fine inputs and the constant-slope reward
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
  action_scale: 0.02
  residual_scale: 0.005
  n_envs: 4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
