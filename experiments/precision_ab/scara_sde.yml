# precision A/B candidate 'scara_sde': ppo.yml's SCARA-v1 recipe (the error features, normalised inputs,
# the env's reward, 10 s training episodes from spread starts, the divergence penalty, γ 0.995, range 0.02)
# with generalized state-dependent exploration, its noise drawn once per 1024-step rollout: at 10 ms steps
# the arm (0.28 rad/s² at the range's torque on joint 0) integrates per-step noise into almost no motion
# (σ 0.37 of the range moves joint 0 about 0.01 rad/s in 1 s), and the shipped agent's feedback after its
# opening kick is 2.5 % of its range (it coasts 16° past the target)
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
    log_std_init: -2.0
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  use_sde: true
  sde_sample_freq: -1
