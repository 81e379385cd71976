# precision A/B candidate 'scara_repeat': ppo.yml's SCARA-v1 recipe (the error features, normalised inputs,
# the env's reward, 10 s training episodes from spread starts, the divergence penalty, range 0.02) with the
# agent deciding every 10 control steps (action_repeat 10: 0.1 s, the action held in between): at 10 ms
# one action barely moves the arm (0.28 rad/s² at the range's torque on joint 0) and per-step noise
# averages out (σ 0.37 of the range moves joint 0 about 0.01 rad/s in 1 s); the shipped agent's feedback
# after its opening kick is 2.5 % of its range (it coasts 16° past the target). Its steps count decisions:
# 500k of them are 5M control steps; 4 × 256 decisions an update (each env's rollout is 2.56 training
# episodes), γ 0.99 (10 s) and λ 0.95 (2 s) at the 0.1 s decision period
default:
  policy: MlpPolicy
  normalize_reward: true
  n_timesteps: 500000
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
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  action_repeat: 10
