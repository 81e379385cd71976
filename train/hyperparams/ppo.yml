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
  # update sees one 64-step window of every 1000-step episode. Staggered starts (stagger: true, with
  # the error features and an annealed rate, 3M steps; experiments/precision_ab error_obs_stagger) did
  # not make up for it: nominal 1.65° RMS / 1.39° final against 1.55° / 0.71° for 4 × 1024 at 500k.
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
  # (the plain agents' training reward stays off for residuals: reward {} is the env's own)
  # (nor the share of nominal episodes a plain entry may set: nominal_fraction 0, as they were trained)
  residual: {features: error_integral, normalize_obs: true, reward: {}, nominal_fraction: 0.0}
  # the robust kind (robustarms train --robust): randomized plant and perturbations in half the draws,
  # the worst-case search as an adversary every 200k steps for a quarter of the episodes
  robust: {probability: 0.5, adversary_every: 200000, adversary_fraction: 0.25, population: 8, iterations: 2}
  # (shipped with --timesteps 500000, PAP-v1's with 250000: longer, its learning curve drifts off the nominal
  # load, final 0.43° at 250k, 1.28° at 500k, 2.25° at 2M; leaderboard robustness 0.833 at 250k, 0.056 at 500k.
  # Without the adversary, adversary_fraction 0 (experiments/robust_ab/no_adversary.yml), 1M: 0.556)
# Precision A/B (experiments/precision_ab, 500k steps, seed 0, 10 seeded episodes; README "Training"):
# on AAA-v1 the error features with observation normalisation raised the success rate under the env's
# randomization from 0.6 to 0.9 (final 1.25° → 0.75°; RMS 1.17° → 1.56°); on PAP-v1 nothing helped
# (final 14–22° for every candidate). The reward terms (abs, bonus) did not help either.
# AAA-v1: the error_fine features (e, ė and tanh(e / 0.5°), normalised) with the constant-slope reward
# (−0.01·Σ|e|/1°), 500k steps: nominal 0.29° RMS / 0.29° final / 10 of 10 in the 1° band, randomized
# 0.30° / 0.31° / 1.0 (seeds 100–109; experiments/precision_ab error_fine_abs). Each alone did less:
# error_fine 0.62° / 1.20° / 0, the slope with the raw observation 1.17° / 0.43° / 1.0, the error
# features as before 1.55° / 0.71° / 1.0. Longer runs did not help: error features to 1.5M made the
# randomized success 0.9 → 0.1, error_fine to 1.5M with an annealed rate 0.74° / 1.07° / 0.
# Two seeds (the run's --seed): seed 0 the figures above; seed 1 0.14° / 0.19° / 1.0 and 0.15° / 0.19° / 1.0
# (shipped: `robustarms train --algo ppo --env robustarms/UArmII-AAA-v1 --seed 1`). With a quarter of the episodes
# at the nominal command's conditions (nominal_fraction 0.25, experiments/precision_ab nominal_mix_aaa, the one
# change): seed 0 0.18° / 0.12° / 1.0 and 0.18° / 0.13° / 1.0, seed 1 0.26° / 0.23° / 1.0 and 0.28° / 0.24° / 1.0 —
# better on one seed, worse on the other, as on APP
robustarms/UArmII-AAA-v1: &fine_abs
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  n_timesteps: 500000
robustarms/SCARA-v0: &scara
  gamma: 0.995
  action_scale: 0.02   # see sac.yml
  residual_scale: 0.005
  env_kwargs:   # training only: ending the episode by spinning up past max_speed must cost more
    divergence_penalty: 100000.0   # than tracking badly for the rest of it (8000 steps of e² up to ~10)
# SCARA-v1: the v0 entry plus training episodes of 10 s (not 80 s: eight times as many episodes in a
# budget) from start angles spread ±0.5 rad around the paper's (reset_noise_scale); evaluation runs the
# id's own 80 s episode from the paper's start. The plain agent decides every 10 control steps
# (action_repeat; γ 0.99 and 4 × 256 decisions an update: 10 s and 2.56 training episodes, as γ 0.995
# and 4 × 1024 were at 10 ms) with AAA's error_fine inputs and constant-slope reward, 1M decisions
# (experiments/precision_ab scara_repeat_fine; seeds 100–109, nominal and randomized RMS / final /
# success), three seeds: seed 1 (shipped: `robustarms train --algo ppo --env robustarms/SCARA-v1 --seed 1`)
# 4.87° / 0.68° / 1.0 and 5.90° / 0.67° / 1.0, in the band from about 4 s on; seed 0 8.99° / 0.75° / 1.0 and
# 7.81° / 0.17° / 1.0, which overshoots joint 0 by 16° and comes back slowly: on 80 s episodes its phase
# progress runs 8× slower than in training, and it reaches the band about when the episode ends (at 2M
# decisions it had not: 7.55° / 7.38° / 0); seed 2 10.0° / 22.3° / 0 and 7.29° / 11.6° / 0. Before (the error features at every step, 1.5M): 14.5° / 16.5° / 0. At 10 ms one action barely moves the arm (0.28 rad/s² on
# joint 0 at the range's torque) and per-step noise averages out; the shipped agent before coasted
# after its opening kick with 2.5 % of its range. Measured one change at a time (nominal):
#   decisions every 10 steps alone (scara_repeat): 500k 8.61° / 12.2° / 0; 1.5M 6.58° / 12.0° / 0
#   every 5 steps (scara_repeat5_fine, γ 0.995, 4 × 512): 13.6° / 0.36° / 1.0 (a 30° overshoot, back at 80 s)
#   progress held at 0 (scara_repeat_fine_timeless): 4.92° / 2.00° / 0 (joint 1 in a 4° limit cycle);
#   at 5 steps (scara_repeat5_fine_timeless) 35° / 46° on the curve at 650k, stopped
#   80 s training episodes (scara_repeat_fine80): spun (curve 6000° RMS at 50k, 377° at 700k), stopped
#   at every step: γ 0.999 and λ 0.99 (scara_horizon, 1.5M) 14.6° / 12.5° / 0; gSDE drawn once a rollout
#   (scara_sde) spun (curve 1100° RMS at 1M), stopped
# The residual runs keep the per-step settings they were trained with.
robustarms/SCARA-v1:
  <<: *scara
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  action_repeat: 10
  gamma: 0.99
  n_steps: 256
  n_timesteps: 1000000
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
  residual: {features: error_integral, normalize_obs: true, reward: {}, action_repeat: 1, gamma: 0.995, n_steps: 1024}
# The underactuated ids: at the default action_scale 0.1 every plain agent sat on its bound in the phases
# that move a passive joint through its neighbour, where H∞ and PD need up to 0.42 (AAP), 0.19 (PAA),
# 0.13 (APA), 0.87 (APP), 0.38 (PAP), 0.54 (PPA) of the limits (peak |τ| over 10 nominal and 10 randomized
# episodes). &passive (PAP's entry): AAA's recipe plus the locked-joint term (a braked joint's error
# charged while its brake holds it: the env's reward forgets a passive joint once its phase ends) and
# 2M–6M steps; each id's entry widens the range to about 1.5× that need. Measured (experiments/precision_ab
# action_range_locked, seeds 100–109; nominal and randomized RMS / final / success):
#   PAP, 6M: 0.39° / 0.95° / 1.0 and 0.41° / 1.31° / 0.1 (longer training met the nominal band and lost
#   randomized finals); 4M: 0.50° / 1.91° / 0 and 0.54° / 0.74° / 0.8; 2M: 1.00° / 3.22° / 0 and 0.87° / 2.74° / 0
#   (the raw 1.5M agent before: nominal 5.28° / 12.9° / 0, leaderboard 4.14° / 10.1° / 0). Both precision terms
#   ten times as steep (0.1, what carried AAP and PPA; action_range_locked_prec10, 4M): 14.2° / 18.0° / 0 and 14.1° /
#   14.1° / 0 (the curve 17.8° at 1M, 5.8° at 2.5M, 13.0° at 4M; not shipped)
robustarms/UArmII-PAP-v1: &passive
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
  n_timesteps: 6000000
  action_scale: 0.6
# APA-v1, 2M, three seeds (the run's --seed; nominal and randomized RMS / final / success): seed 0 0.69° /
# 0.34° / 1.0 and 0.58° / 0.21° / 1.0; seed 1 1.06° / 5.94° / 0 and 0.98° / 5.42° / 0; seed 2 0.33° / 0.45° / 1.0
# and 0.31° / 0.29° / 1.0 (shipped: `robustarms train --algo ppo --env robustarms/UArmII-APA-v1 --seed 2`).
# Seed 0 at 3M: 0.85° / 0.61° nominal. The raw 1.5M agent before: 1.82° / 2.58° / 0; AAA's recipe alone at
# 0.1 and 500k: 3.11° / 17.6° / 0
# With both precision terms ten times as steep (abs_weight and locked_weight 0.1, what carried AAP;
# action_range_locked_prec10, the one change, seed 2): nominal 0.078° / 0.009° / 1.0, randomized 0.071° / 0.045° / 1.0
# (shipped; one seed)
robustarms/UArmII-APA-v1: {<<: *passive, action_scale: 0.2, n_timesteps: 2000000,
                           reward: {abs_weight: 0.1, locked_weight: 0.1}}
# AAP and APP v1 took AAA's recipe until the wide networks below: it measured better than the error features they
# had (randomized RMS 2.33° / 10.7° against 8.61° / 14.9°; finals 13.9° / 11.8° against 26.6° / 12.3°), still never
# within 1°. The passive recipe with [64, 64] did worse on them (2M steps, randomized RMS / final: AAP 3.48° / 16.3°
# at 0.6, APP 11.9° / 44.5° at 1.0), and so did γ 0.999 with it on AAP (19.8° / 30.3°)
# AAP-v1: the passive recipe (range 0.6, 2M) with networks four times as wide, [256, 256]
# (experiments/precision_ab action_range_locked_wide; shipped until the steeper terms below): nominal 1.51° / 0.65° / 1.0, randomized 0.81° / 0.25° /
# 1.0 — with [64, 64] the same ended 18.9°, 18.2° and 4.06° off on seeds 0, 1, 2 (its free joint swung 65°
# where H∞ swings 170°), and AAA's recipe (shipped before) 2.73° / 16.0° / 0. Seed 1 (not shipped): 2.30° /
# 0.51° / 1.0 and 1.59° / 2.29° / 0.1. With nominal_fraction 0.25 (what carried APP, below; experiments/precision_ab
# nominal_mix): seed 0 3.43° / 8.71° / 0 and 2.76° / 4.55° / 0, seed 1 stopped at 1.25M (curve 7.24° / 21.8°), that
# run resumed 2M → 2.5M 1.26° / 0.48° / 1.0 and 0.76° / 0.47° / 1.0 (not shipped): its joint 0 pays for
# the free joint's swing (3.3° RMS in phase 0, the residual's 0.12°)
# (per joint at nominal conditions: joint 0 3.6° RMS in phase 0 and 1.7° in phase 1, while joint 1 swings and
# then returns through 350°; H∞ 0.43° and 0.03°). Also not shipped: that run resumed 2M → 4M (nominal RMS
# 1.87° at 2.25M, 1.57° at 2.5M, 6.06° / 9.62° / 0 at 4M), the learning rate annealed to 0 over 2M
# (experiments/precision_ab lr_anneal: 2.33° / 2.59° / 0) and seed 2 (2.59° / 2.22° / 0, randomized 1.71° / 1.10° / 0.3)
# (the same wide networks on PAP and PPA, 2M: nominal 9.65° / 17.4° / 0 and 6.96° / 25.3° / 0, far worse than [64, 64])
# Both precision terms ten times as steep carried AAP (experiments/precision_ab, 2M, seed 0; nominal and randomized):
# abs_weight 0.03 (abs3_wide) 0.84° / 0.42° / 1.0 and 0.35° / 0.26° / 1.0 (joint 0 in phase 0 3.6° → 0.50°, joint 1
# in phase 1 0.20° → 1.22°); abs_weight 0.1 (abs10_wide) 0.38° / 1.59° / 0 and 0.15° / 0.60° / 0.9 (the braked
# passive joint, charged a tenth as much, placed 1.34° off); abs_weight and locked_weight 0.1 (abs10_locked10_wide):
# seed 0 0.37° / 0.51° / 1.0 and 0.19° / 0.31° / 1.0, seed 1 0.24° / 0.31° / 1.0 and 0.14° / 0.056° / 1.0 (shipped:
# `robustarms train --algo ppo --env robustarms/UArmII-AAP-v1 --seed 1`; the better of the two seeds run)
robustarms/UArmII-AAP-v1:
  <<: *passive
  action_scale: 0.6
  n_timesteps: 2000000
  policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}
  reward: {abs_weight: 0.1, locked_weight: 0.1}
  # the residual-ppo (500k, --timesteps 500000) was trained before the wide networks: it keeps [64, 64]
  residual: &residual64 {features: error_integral, normalize_obs: true, reward: {}, nominal_fraction: 0.0,
                         policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}}
# APP-v1: the same, range 1.0 (its need is 0.87), two seeds (the run's --seed; nominal and randomized RMS /
# final / success): seed 0 1.20° / 1.11° / 0 and 0.66° / 0.31° / 1.0; seed 1 1.69° / 0.86° / 1.0 and 0.27° /
# 0.19° / 1.0 (leaderboard-protocol robustness 0.78 against seed 0's 0.093). AAA's recipe, shipped before: 12.0° /
# 15.2° / 0; the passive recipe with [64, 64]: randomized 11.9° / 44.5° / 0.
# Seed 1 tracked worst at the nominal command's load 0, the edge of the load draw (1.69° RMS; 0.82° at load 0.02,
# 0.25° at 0.5): with a quarter of the episodes there (nominal_fraction 0.25, experiments/precision_ab nominal_mix,
# the only change) 0.135° / 0.52° / 1.0 nominal, 0.18° / 0.34° / 1.0 randomized (shipped: `robustarms train
# --algo ppo --env robustarms/UArmII-APP-v1 --seed 1`). Not a reliable gain: on seeds 0 and 2 it did worse, 1.08° /
# 3.79° / 0 and 1.35° / 1.63° / 0 nominal (without it 1.20° / 1.11° / 0 and 0.71° / 0.82° / 1.0; randomized with
# 0.71° / 3.05° / 0 and 0.83° / 2.50° / 0, without 0.66° / 0.31° / 1.0 and 0.31° / 0.23° / 1.0)
robustarms/UArmII-APP-v1:
  <<: *passive
  action_scale: 1.0
  n_timesteps: 2000000
  policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}
  nominal_fraction: 0.25
  residual: *residual64
# PAA-v1, 4M, three seeds (nominal and randomized RMS / final / success): seed 0 0.87° / 4.19° / 0 and 0.87° /
# 3.46° / 0; seed 1 0.64° / 1.18° / 0 and 0.46° / 1.16° / 0; seed 2 0.19° / 0.34° / 1.0 and 0.18° / 0.07° / 1.0
# (shipped: `--seed 2`). AAA's recipe at 0.1 and 500k before: nominal 1.17° / 5.66° / 0, randomized 0.96° /
# 4.15° / 0; the passive recipe, seed 0 at 2M: 1.51° / 5.24° / 0
robustarms/UArmII-PAA-v1: {<<: *passive, action_scale: 0.3, n_timesteps: 4000000}
# PPA-v1, 4M: nominal 0.22° / 0.57° / 1.0, randomized 0.24° / 0.99° / 0.4; at 2M 0.58° / 1.28° / 0 and
# 0.52° / 0.44° / 1.0 (AAA's recipe at 0.1 and 500k before: nominal 2.67° / 11.6° / 0, leaderboard 1.80° / 7.53° / 0)
# With both precision terms ten times as steep (abs_weight and locked_weight 0.1, what carried AAP; experiments/
# precision_ab action_range_locked_prec10, the one change, seed 0): 4M nominal 0.175° / 0.065° / 1.0, randomized
# 0.090° / 0.026° / 1.0 (shipped); at 2M 0.174° / 0.079° / 1.0 and 0.155° / 0.080° / 1.0
robustarms/UArmII-PPA-v1: {<<: *passive, action_scale: 0.8, n_timesteps: 4000000,
                           reward: {abs_weight: 0.1, locked_weight: 0.1}}
