# precision A/B candidate 'scara_horizon': ppo.yml's SCARA-v1 recipe with a longer horizon for the
# credit of one 10 ms action: γ 0.995 → 0.999 (2 s → 10 s) and GAE λ 0.95 → 0.99 (0.2 s → 1 s); at the
# range's torque one step changes joint 0's error by about 6e-4 rad over 0.2 s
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
  gamma: 0.999
  gae_lambda: 0.99
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
