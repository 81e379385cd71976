# precision A/B candidate 'sac_prec10_nominal_mix': sac_passive_fine_wide_prec10.yml (the shipped AAP SAC's recipe)
# with a quarter of the training episodes at nominal conditions (nominal_fraction 0.25, what carried PAP's SAC):
# the shipped AAP SAC misses only at nominal conditions (2.20° final, 0/10) and meets the band randomized (1.0)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1500000
  action_scale: 0.1
  residual_scale: 0.02
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -9.0
  policy_kwargs:
    net_arch:
    - 256
    - 256
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.1, locked_weight: 0.1}
  nominal_fraction: 0.25
robustarms/UArmII-AAP-v1: {action_scale: 0.6, target_entropy: -6.0}
