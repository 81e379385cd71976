# precision A/B candidate 'scara_repeat_fine80': scara_repeat_fine.yml on the id's own 80 s episodes (still from
# start angles spread ±0.5 rad): 800 decisions an episode at action_repeat 10, so the phase progress runs at
# the speed it is scored at (on 10 s episodes scara_repeat_fine reached the band at 80 s by timing its slow
# return from a 16° overshoot to the episode's end)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 1000000
  action_scale: 0.02
  residual_scale: 0.005
  n_envs: 4
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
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
    reset_noise_scale: 0.5
  action_repeat: 10
