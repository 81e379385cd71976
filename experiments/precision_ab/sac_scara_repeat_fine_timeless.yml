# precision A/B candidate 'sac_scara_repeat_fine_timeless': sac_scara_repeat.yml (a decision every 10 control
# steps) with what scara_repeat_fine_timeless gives PPO: error_fine inputs, the constant-slope reward
# −0.01·Σ|e|/1° and the phase progress held at 0
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 300000
  action_scale: 0.02
  residual_scale: 0.005
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -6.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
  features: error_fine
  reward: {abs_weight: 0.01}
  progress_input: false
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  action_repeat: 10
