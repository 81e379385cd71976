# precision A/B candidate 'scara_repeat5_fine_timeless': scara_repeat5_fine.yml (a decision every 5 control
# steps) with the phase progress held at 0 (progress_input: false); at 10 steps the timeless agent held joint 1
# in a limit cycle 4° off (nominal), at 5 with the progress it came back from a 30° overshoot of joint 0
# timed to the 80 s episode's end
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
  progress_input: false
