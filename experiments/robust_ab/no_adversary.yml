# robust-kind A/B (PAP-v1, the residual over PD): the shipped robust-residual-ppo's settings (ppo.yml's
# default, residual and robust entries as its config.yml resolved them) with the adversary off
# (adversary_fraction 0): the plant and perturbation draws alone. Question: does the worst-case search's
# disturbance, which replaces the env's own in a quarter of the episodes from 200k on, pull the residual
# away from the nominal load (PAP's curve: final 0.43° at 250k, 1.28° at 500k, 2.25° at 2M)?
# Not alone: 1M without it scored robustness 0.556, success 0.3, final 1.29° (`robustarms eval --env
# robustarms/UArmII-PAP-v1 --policy RUN --no-worst-case`; results.csv), against 0.833 / 0.9 / 0.57° for the
# adversary's run stopped at 250k (shipped) and 0.056 / 0.7 / 0.95° for it at 500k (shipped before)
default:
  policy: MlpPolicy
  normalize_reward: true
  n_envs: 4
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  residual_scale: 0.02
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}
  residual: {features: error_integral, normalize_obs: true, reward: {}, nominal_fraction: 0.0}
  robust: {probability: 0.5, adversary_every: 200000, adversary_fraction: 0.0, population: 8, iterations: 2}
