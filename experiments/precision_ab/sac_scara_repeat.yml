# precision A/B candidate 'sac_scara_repeat': sac_scara.yml (the shipped SCARA PPO's recipe over sac.yml's
# default) with the agent deciding every 10 control steps (action_repeat 10, as scara_repeat.yml) and
# γ 0.99 (10 s at the 0.1 s decision period); its steps count decisions (300k: 3M control steps)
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
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  action_repeat: 10
