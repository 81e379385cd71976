# precision A/B candidate 'scara_repeat5_fine': scara_repeat_fine.yml with a decision every 5 control steps
# (50 ms: the light joint 1 gains up to 0.1 rad/s in one held decision at the range's torque, against 0.2 at
# 10), γ 0.995 and 4 × 512 decisions an update (the same 10 s and 25.6 s as at 10)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1000000
  action_scale: 0.02
  residual_scale: 0.005
  n_envs: 4
  n_steps: 512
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
  reward: {abs_weight: 0.01}
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  action_repeat: 5
