# precision A/B candidate 'nominal_mix_aaa': error_fine_abs.yml (the shipped AAA PPO recipe) with nominal_fraction 0.25, as nominal_mix.yml on AAP/APP
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 500000
  action_scale: 0.1
  residual_scale: 0.02
  n_envs: 4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.01
  nominal_fraction: 0.25
