# precision A/B candidate 'scara_repeat_fine_timeless': scara_repeat_fine.yml with the phase progress held at
# 0 (progress_input: false): a time-invariant law, trained on 10 s and scored on 80 s alike
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1000000
  action_scale: 0.02
  residual_scale: 0.005
  n_envs: 4
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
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
  action_repeat: 10
  progress_input: false
