# SAC hyperparameters, keyed by environment id; `default` applies where an id has no entry and is
# the base an entry overrides. Read with yaml.safe_load. Small networks keep shipped models small.
#
# action_scale: the agent's action range as a fraction of the torque limits (plain agents only).
#   The arms need a few per cent of their limits (H∞'s torque RMS on AAA is 0.04 N·m of 6); over the
#   full range SAC spent 100 000 steps shaking the arm (1300° RMS on AAA), at 0.1 it tracked to 3°
#   after 80 000 steps.
# residual_scale: the bound of the residual over H∞ (--residual hinf), same units; 0.2 let the
#   exploring residual swamp H∞ (AAA got worse, 8° against 1.25°).
# ent_coef / target_entropy: start the entropy weight low and aim for about −3 nats per action
#   dimension, so exploration stays small next to the torques the task needs.
default:
  policy: MlpPolicy
  normalize_reward: true   # VecNormalize on rewards only; observations are left as they are
  n_timesteps: 200000
  action_scale: 0.1
  residual_scale: 0.02
  learning_rate: 0.0003
  buffer_size: 200000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.99
  tau: 0.005
  train_freq: 4       # one gradient step per 4 env steps (about 540 steps/s on one core here)
  gradient_steps: 1
  ent_coef: auto_0.01
  target_entropy: -9.0   # three active joints
  policy_kwargs:
    net_arch: [64, 64]
robustarms/UArmII-AAP-v0:
  target_entropy: -6.0
robustarms/UArmII-APA-v0: &uarmii_apa
  target_entropy: -6.0
robustarms/UArmII-PAA-v0: &uarmii_paa
  target_entropy: -6.0
robustarms/UArmII-APP-v0: &uarmii_app
  target_entropy: -3.0
robustarms/UArmII-PAP-v0: &uarmii_pap
  target_entropy: -3.0
robustarms/UArmII-PPA-v0: &uarmii_ppa
  target_entropy: -3.0
robustarms/SCARA-v0: &scara
  gamma: 0.995   # 10 ms steps and an 80 s regulation: a longer horizon
  target_entropy: -6.0
  action_scale: 0.02   # a fifth of the UArm's: at 0.1 the light arm spins (PPO: 3700° RMS)
  residual_scale: 0.005  # H∞'s torque RMS here is 0.0014 N·m
  env_kwargs:   # training only: ending the episode by spinning up past max_speed must cost more
    divergence_penalty: 100000.0   # than tracking badly for the rest of it (8000 steps of e² up to ~10)
# the v1 ids take their v0 entries (the v0 agents were trained with them). AAA-v1, measured one change at a
# time (experiments/precision_ab, 500k unless said; seeds 100–109, nominal RMS / final / success):
#   raw observation and reward: 1.33° / 1.03° / 0 (at 200k, randomized, error features with normalised
#   observations had done worse than raw: 5.34° / 10.0° against 1.84° / 4.22°)
#   error_fine inputs, normalised (sac_error_fine): 1.36° / 3.54° / 0
#   the constant-slope reward −0.01·Σ|e|/1° (sac_abs), raw observation: 0.88° / 0.21° / 1.0
#   both, PPO's AAA recipe (sac_fine_abs): 0.36° / 0.48° / 1.0, randomized 0.36° / 0.48° / 1.0 (shipped)
robustarms/UArmII-AAA-v1:
  n_timesteps: 500000
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
# APA-v1 and PAP-v1: AAA's recipe plus PPO's passive one (the locked-joint term, ppo.yml's widened action range),
# APA 1M, PAP 2M (experiments/precision_ab sac_passive_fine: 500k, then --resume --timesteps 1000000, PAP then
# 1500000 and 2000000). Nominal and randomized RMS / final / success, seeds 100–109: APA 0.31° / 0.63° / 1.0 and
# 0.30° / 0.55° / 1.0 (at 500k 2.80° / 3.26° / 0); PAP 0.65° / 0.63° / 1.0 and 0.33° / 0.41° / 1.0 (at 1.5M 0.66° /
# 1.34° / 0 and 0.49° / 0.92° / 0.8, at 1M 1.53° / 1.93° / 0 and 1.39° / 1.71° / 0, at 500k 4.36° / 9.76° / 0). Before, raw
# inputs and reward at range 0.1, 500k: APA 2.09° / 9.12° / 0 nominal, PAP 4.32° / 18.9° / 0; the passive terms
# with the raw observation (sac_passive, 500k): APA 2.76° / 7.55° / 0, PAP 9.34° / 21.6° / 0
robustarms/UArmII-APA-v1: &sac_passive
  <<: *uarmii_apa
  n_timesteps: 1000000
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01, locked_weight: 0.01}
  action_scale: 0.2
# PAA-v1: the same, range 0.3, 2M (sac_passive_fine, 1M, then --resume --timesteps 2000000): nominal 0.48° / 0.39° /
# 1.0, randomized 0.22° / 0.34° / 1.0 (at 1M 1.28° / 3.43° / 0 and 1.31° / 2.40° / 0)
robustarms/UArmII-PAA-v1: {<<: *sac_passive, action_scale: 0.3, n_timesteps: 2000000}
# APP-v1: the same with [256, 256] networks (what carried plain PPO here; experiments/precision_ab
# sac_passive_fine_wide), range 1.0, 1.5M (1M, then --resume --timesteps 1500000): nominal 1.07° / 0.79° / 1.0,
# randomized 0.46° / 0.58° / 1.0 (at 1M 2.48° / 12.3° / 0 and 0.82° / 1.67° / 0; shipped until the steeper terms below)
# Both precision terms ten times as steep (reward abs_weight and locked_weight 0.1, what carried plain PPO on
# AAP; experiments/precision_ab sac_passive_fine_wide_prec10, 1.5M planned, seed 0; seeds 100–109, nominal and
# randomized RMS / final / success): 600k 1.44° / 0.24° / 1.0 and 0.375° / 0.123° / 1.0; 700k 0.99° / 2.29° / 0
# and 0.29° / 0.13° / 1.0; 800k 0.34° / 0.20° / 1.0 and 0.51° / 0.76° / 0.7; 900k 0.43° / 0.89° / 1.0 and 0.84° /
# 0.35° / 1.0; 1M 0.58° / 0.36° / 1.0 and 0.51° / 1.31° / 0.2; 1.1M 0.49° / 0.14° / 1.0 and 0.34° / 0.21° / 1.0
# (shipped: the run's 1.1M checkpoint, where the session stopped it; train.json says so). It swings from one
# 100k to the next
robustarms/UArmII-APP-v1:
  <<: *sac_passive
  target_entropy: -3.0
  action_scale: 1.0
  n_timesteps: 1500000
  policy_kwargs: {net_arch: [256, 256]}
  reward: {abs_weight: 0.1, locked_weight: 0.1}
# AAP-v1: APP's recipe (the passive one with [256, 256] networks and both precision terms at 0.1) at range 0.6,
# target entropy −6. With the terms at 0.01, 1M (experiments/precision_ab sac_passive_fine_wide; not shipped):
# nominal 9.43° / 16.6° / 0, randomized 9.38° / 13.6° / 0 (the curve's 3 episodes 7.6° / 14.4° at 1M, no better
# than at 500k). At 0.1 (sac_passive_fine_wide_prec10, 1.5M planned, seed 0): 800k 1.99° / 5.05° / 0 and 1.20° /
# 3.56° / 0; 900k 0.95° / 2.26° / 0 and 0.49° / 1.15° / 0.6; 1M 0.70° / 2.24° / 0 and 0.77° / 0.78° / 0.9; 1.1M
# 0.56° / 2.20° / 0 and 0.42° / 0.63° / 1.0 (shipped until the steeper locked term below: the run's 1.1M
# checkpoint; at nominal conditions it ended 2.2° off, joint 2 placed 2.0° off at the end of phase 0 and held there
# by its brake; float64 actions: 0.72° / 2.23° / 0). The locked-joint term three times as steep again
# (locked_weight 0.3, the one change; sac_prec10_locked30, 1.5M planned, seed 0, float64 actions, another
# machine): 600k 5.04° / 2.66° / 0 and 3.54° / 0.80° / 0.9; 700k 3.49° / 0.61° / 1.0 and 5.08° / 0.60° / 1.0;
# 800k 2.41° / 0.80° / 1.0 and 1.20° / 0.60° / 1.0; 900k 0.98° / 1.07° / 0 and 0.82° / 0.38° / 1.0; 1M 0.45° /
# 0.19° / 1.0 and 0.41° / 0.11° / 1.0 (shipped: the run's 1M checkpoint, the first that met the target, where the
# session stopped it; train.json says so). A quarter of the episodes at nominal conditions instead
# (sac_prec10_nominal_mix, nominal_fraction 0.25, beside it): 900k 0.97° / 2.17° / 0, 1M 1.26° / 0.79° / 1.0
robustarms/UArmII-AAP-v1:
  <<: *sac_passive
  target_entropy: -6.0
  action_scale: 0.6
  n_timesteps: 1500000
  policy_kwargs: {net_arch: [256, 256]}
  reward: {abs_weight: 0.1, locked_weight: 0.3}
# PAP and APP resumed from the shipped agents with a quarter of the episodes at nominal conditions
# (experiments/precision_ab sac_nominal_mix, nominal_fraction 0.25; the shipped folders keep no replay buffer):
# both lost their precision within 100k steps (curve PAP 0.41° → 3.47° RMS, 2.97° with a 5000-step refill,
# nominal 1.29° at +300k; APP 0.44° → 2.00°, 5.17° with the refill); not shipped. PAP from scratch with it, 2M
# (sac_nominal_mix, seed 0; shipped): nominal 0.156° / 0.145° / 1.0, randomized 0.174° / 0.589° / 1.0 (the
# entry without it: 0.65° / 0.63° / 1.0 and 0.33° / 0.41° / 1.0; at 1.3M 0.57° / 0.38° / 1.0, at 1.64M 0.29° /
# 0.34° / 1.0); APP from scratch with it, 1.5M (sac_nominal_mix, seed 0; 2.2 hours here): nominal 1.60° / 5.19° /
# 0, randomized 2.62° / 4.89° / 0 (at 1.4M 2.39° / 11.8° / 0 and 0.91° / 0.97° / 0.3; the curve 1.03° / 0.71° there):
# worse than the entry without it (1.07° / 0.79° / 1.0), not shipped
robustarms/UArmII-PAP-v1: {<<: *sac_passive, target_entropy: -3.0, action_scale: 0.6, n_timesteps: 2000000,
                           nominal_fraction: 0.25}
# PPA-v1: the same, range 0.8, 1M (sac_passive_fine): nominal 0.18° / 0.19° / 1.0, randomized 0.20° / 0.14° / 1.0
# (at 500k, on the curve's 3 episodes: 0.59° / 2.96°)
robustarms/UArmII-PPA-v1: {<<: *sac_passive, target_entropy: -3.0, action_scale: 0.8}
# SCARA-v1: ppo.yml's SCARA-v1 recipe at every control step (the error features, normalised inputs, 10 s
# training episodes from spread starts) over this entry, 1M planned (experiments/precision_ab sac_scara): the
# curve's 3 training-env episodes 31° / 41° at 200k, 28° / 23° at 300k, 55° / 170° at 400k, 156° / 490° at
# 500k — it spun up; stopped there. Deciding every 10 control steps (action_repeat 10, γ 0.99: 10 s at 0.1 s)
# it did not spin (sac_scara_repeat: curve 22.9° / 24.9° at 225k, stopped); with AAA's error_fine inputs and
# slope reward and the phase progress held at 0 (a time-invariant law: on the id's 80 s episodes the
# progress runs 8× slower than in training) (sac_scara_repeat_fine_timeless; seeds 100–109, nominal and
# randomized RMS / final / success): 300k 6.29° / 4.09° / 0 and 6.11° / 2.44° / 0; 600k 5.36° / 1.54° / 0.5
# and 5.87° / 1.88° / 0; 1M (shipped: 300k, then --resume to 600k and 1M) 5.12° / 0.89° / 1.0 and 5.65° /
# 1.33° / 0. Its joint 1 chatters at the band's edge: inside at the end of every nominal episode, never
# settled, and outside under the load and disturbance
robustarms/SCARA-v1:
  <<: *scara
  gamma: 0.99
  features: error_fine
  normalize_obs: true
  reward: {abs_weight: 0.01}
  progress_input: false
  action_repeat: 10
  n_timesteps: 1000000
  env_kwargs:
    divergence_penalty: 100000.0
    duration: 10.0
    reset_noise_scale: 0.5
