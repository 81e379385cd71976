# precision A/B candidate 'scara_range': scara_fine_abs.yml (ppo.yml's SCARA-v1 entry with AAA's recipe:
# error_fine inputs, the constant-slope reward) with the action range widened 0.02 → 0.1 of the limits:
# at 0.02 (0.01 and 0.004 N·m) the shipped agent stalled 14° short, 16.5° at 80 s (PD saturates both joints for 0.5 s)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 3000000
  action_scale: 0.1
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
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
