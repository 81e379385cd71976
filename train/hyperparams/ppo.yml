# PPO hyperparameters, keyed by environment id (see sac.yml for the rules and for action_scale and
# residual_scale). log_std_init −1 explores with σ ≈ 0.37 of the scaled range (≈ 4 % of the limits).
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 1500000
  action_scale: 0.1
  residual_scale: 0.02
  # 4 × 1024 samples per update. 64 envs × 64 steps (the same 4096) runs 3× the env steps/s on the
  # batched env (bench.json train_steps_per_s) but learned far worse on AAA-v1 in 1.5M steps (8.07° RMS,
  # 22.7° final, against 0.83° / 1.85° for 4 × 1024 on v0): the 64 instances step in lockstep, so each
  # update sees one 64-step window of every 1000-step episode. Staggered starts would be needed.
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
    net_arch: [64, 64]
    log_std_init: -1.0
  # residual runs (--residual): the error integral lets the residual remove what the base law leaves
  # (the load mismatch, the slow disturbance). AAA-v1 over PD, 300k steps, 10 randomized episodes:
  # raw observation 0.71° RMS / 0.91° final / success 0.8; error_integral 0.10° / 0.12° / 1.0 (PD alone
  # 1.32° / 1.41° / 0.6)
  residual: {features: error_integral, normalize_obs: true}
  # the robust kind (robustarms train --robust): randomized plant and perturbations in half the draws,
  # the worst-case search as an adversary every 200k steps for a quarter of the episodes
  robust: {probability: 0.5, adversary_every: 200000, adversary_fraction: 0.25, population: 8, iterations: 2}
# Precision A/B (experiments/precision_ab, 500k steps, seed 0, 10 seeded episodes; README "Training"):
# on AAA-v1 the error features with observation normalisation raised the success rate under the env's
# randomization from 0.6 to 0.9 (final 1.25° → 0.75°; RMS 1.17° → 1.56°); on PAP-v1 nothing helped
# (final 14–22° for every candidate). The reward terms (abs, bonus) did not help either.
robustarms/UArmII-AAA-v1:
  features: error
  normalize_obs: true
  # continuing the same run to 1.5M made it worse on the leaderboard's seeds 0–9 (randomized success
  # 0.9 at 500k → 0.1 at 1.5M; final 0.77° → 1.28°): the shipped agent is the 500k one
  n_timesteps: 500000
robustarms/SCARA-v0: &scara
  gamma: 0.995
  action_scale: 0.02   # see sac.yml
  residual_scale: 0.005
  env_kwargs:   # training only: ending the episode by spinning up past max_speed must cost more
    divergence_penalty: 100000.0   # than tracking badly for the rest of it (8000 steps of e² up to ~10)
# SCARA-v1: the v0 entry plus training episodes of 10 s (not 80 s: eight times as many episodes in a
# budget) from start angles spread ±0.5 rad around the paper's (reset_noise_scale), and the error
# features; evaluation runs the id's own 80 s episode from the paper's start
robustarms/SCARA-v1:
  <<: *scara
  features: error
  normalize_obs: true
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
robustarms/UArmII-APA-v1:
  features: error
  normalize_obs: true
# the other v1 configurations take AAA's measured choice (error features, normalised observations,
# 500k steps); they were not A/B-tested one by one
robustarms/UArmII-AAP-v1: &error_500k
  features: error
  normalize_obs: true
  n_timesteps: 500000
robustarms/UArmII-PAA-v1: *error_500k
robustarms/UArmII-APP-v1: *error_500k
robustarms/UArmII-PPA-v1: *error_500k
