algo: ppo
env_id: robustarms/SCARA-v1
seed: 6
timesteps: 500000
residual: pd
device: auto
n_envs: 4
stagger: false
action_noise_std: null
normalize_reward: true
normalize_obs: true
features: error_integral
progress_input: true
action_repeat: 1
nominal_fraction: 0.0
reward:
  abs_weight: 0.0
  bonus_weight: 0.0
  bonus_width_deg: 1.0
  locked_weight: 0.0
robust: null
env_kwargs:
  divergence_penalty: 100000.0
  duration: 10.0
  reset_noise_scale: 0.5
scale: 0.005
hyperparameters:
  policy: MlpPolicy
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -1.0
