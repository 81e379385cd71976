#!/bin/bash
# Train a recipe's remaining seeds in turn, each with its package command (docs/seeds.md):
#   experiments/recipe_runs/queue.sh OUT LOG ALGO:ENV_ID:SEED ...
# A run trained to its budget (OUT/ALGO/<env>_<seed>/) is skipped; a partial one resumes from its newest
# checkpoint (`--resume`, its wall kept by checkpoints/wall.json), so a queue killed with its machine
# picks up where it stopped. Two queues side by side fill this machine's two cores (one torch thread each); a third
# slows all three (README.md: 40.5k decisions/min in all against 59.8k for two).
# TORCH_THREADS=2 in its environment gives each run two torch threads: for a run alone on the machine with 256x256
# networks (AAP-v1 sac: 15.1k decisions/min against 10.2k at one thread, docs/training.md), not for two queues at once.
# Run it from a checkout that does not change while it trains (a clone of main at one commit): it trains with
# that checkout's code (checkout_cli.py; PYTHONPATH does not do it, the subpackages live beside the package).
set -u
threads=${TORCH_THREADS:-1}
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || { echo "TORCH_THREADS must be a positive integer, found '$threads'" >&2; exit 2; }
[ $# -ge 3 ] || { echo "usage: $0 OUT LOG ALGO:ENV_ID:SEED ..." >&2; exit 2; }
out=$1 log=$2; shift 2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
for item in "$@"; do   # every item checked before any training
  IFS=: read -r algo env seed <<< "$item"
  [[ -n "$algo" && -n "$env" && "$seed" =~ ^[0-9]+$ ]] || { echo "bad item '$item': want ALGO:ENV_ID:SEED" >&2; exit 2; }
done
for item in "$@"; do
  IFS=: read -r algo env seed <<< "$item"
  run=$out/$algo/${env#robustarms/}_$seed
  if python "$here/finished.py" "$run"; then
    echo "$(date -u +%FT%TZ) $item finished already" >> "$log"; continue
  fi
  extra=(); [ -d "$run" ] && extra=(--resume)
  echo "$(date -u +%FT%TZ) start $item ${extra[*]}" >> "$log"
  python "$here/checkout_cli.py" "$root" train --algo "$algo" --env "$env" --seed "$seed" --out "$out" --eval-freq 100000 --torch-threads "$threads" --quiet "${extra[@]}" >> "$log.out" 2>&1
  echo "$(date -u +%FT%TZ) end $item rc=$?" >> "$log"
done
