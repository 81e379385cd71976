# precision A/B candidate 'scara_range05': ppo.yml's SCARA-v1 entry (the error features, normalised; 10 s training
# episodes from start angles spread ±0.5 rad; the divergence penalty; γ 0.995; 1.5M) with action_scale 0.05 (was 0.02:
# the shipped agent stalls 13–14° short; AAA's recipe at 0.1 spun the arm, scara_range)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
  action_scale: 0.05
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
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
