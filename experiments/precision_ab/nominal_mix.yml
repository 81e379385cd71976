# precision A/B candidate 'nominal_mix': action_range_locked_wide.yml (the shipped AAP/APP PPO recipe) with a
# quarter of the training episodes at the nominal command's conditions (nominal_fraction 0.25: load 0, no
# disturbance). The shipped agents track worst exactly there, at the edge of the load draw (APP: 1.69° RMS at
# load 0, 0.82° at 0.02, 0.25° at 0.5; AAP 1.51°, 1.07° at 0.1, 0.70° at 1.0; no disturbance)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 2000000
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
    - 256
    - 256
    log_std_init: -1.0
  features: error_fine
  normalize_obs: true
  reward:
    abs_weight: 0.01
    locked_weight: 0.01
  nominal_fraction: 0.25
robustarms/UArmII-AAP-v1: {action_scale: 0.6}
robustarms/UArmII-APP-v1: {action_scale: 1.0}
