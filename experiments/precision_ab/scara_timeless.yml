# precision A/B candidate 'scara_timeless': ppo.yml's SCARA-v1 entry (the error features, normalised; 10 s training
# episodes from start angles spread ±0.5 rad; the divergence penalty; γ 0.995; action_scale 0.02; 1.5M) with the
# phase progress held at 0 (progress_input: false). The id is scored on 80 s episodes, where the progress the agent
# sees runs 8× slower than in training: at t = 10 s the shipped agent is 14° off in a 10 s episode and 8° in an 80 s
# one (resumed to 4M: 9° and 35°).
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
  features: error
  normalize_obs: true
  progress_input: false
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
