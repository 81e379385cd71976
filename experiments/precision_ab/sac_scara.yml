# precision A/B candidate 'sac_scara': plain SAC on the SCARA-v1 with what the shipped plain PPO there uses
# (ppo.yml SCARA-v1: the error features, normalised observations, the env's own reward, 10 s training episodes
# from start angles spread ±0.5 rad, the divergence penalty, γ 0.995, range 0.02) over sac.yml's default, 1M steps
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1000000
  action_scale: 0.02
  residual_scale: 0.005
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.995
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -6.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
