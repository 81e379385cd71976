#!/usr/bin/env bash
# The precision A/B of issue 15: each candidate file is ppo.yml's default entry with one change;
# PPO, seed 0, STEPS steps on each env, then summarize.py scores every run on 10 seeded episodes,
# nominal (load 0, no disturbance) and with the env's own randomization, into results.csv.
#   bash experiments/precision_ab/run.sh [OUT] [STEPS] [ENVS...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-runs_ab}; steps=${2:-500000}; shift 2 || true
envs=${*:-UArmII-AAA-v1 UArmII-PAP-v1}
for env in $envs; do
  for cand in baseline error_obs integral_obs bonus_reward abs_reward; do
    [ -f "$out/$cand/ppo/${env}_0/model.zip" ] && continue
    robustarms train --algo ppo --env "robustarms/$env" --timesteps "$steps" --hyperparams "$here/$cand.yml" \
      --out "$out/$cand" --eval-freq 100000 --quiet
  done
done
python "$here/summarize.py" "$out" > "$out/results.csv"
