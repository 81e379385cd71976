# precision A/B candidate 'scara_repeat_fine': scara_repeat.yml (the agent deciding every 10 control steps)
# with AAA's precision recipe in place of the error features: error_fine inputs (tanh(e / 0.5°) beside e)
# and the constant-slope reward −0.01·Σ|e|/1° (charged for each of a decision's 10 control steps);
# scara_repeat at 500k decisions chattered: joint 1 (the light one) at its bound, 12° final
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
    duration: 10.0
    reset_noise_scale: 0.5
  action_repeat: 10
