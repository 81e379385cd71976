#!/bin/bash
# Ship a recipe from its finished seeds and regenerate what depends on it, in the order docs/seeds.md gives:
#   experiments/recipe_runs/ship.sh ENV_ID NAME RUN...        (from the project root, the venv active)
# 1. keeps the runs' files here (carry.sh keep) unless they are here already; 2. `robustarms recipe ship`;
# 3. `recipe score` on the test seeds (~10 min for a UArm id); 4. the id's leaderboard rows, leaderboard.md and the
# README's table; 5. the seed-0 pin in tests/test_train.py (pin.py); 6. figures; 7. the walls table in
# docs/seeds.md; 8. the preview-vs-recipe check (its counts go into docs/seeds.md and the README's preamble by
# hand); 9. the run copies here, removed once byte-identical to the shipped seeds. Nothing is committed.
# Any step failing stops it there (set -e); rerunning from the start is safe (each step rewrites its output).
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 ENV_ID NAME RUN..." >&2; exit 2; }
env_id=$1 name=$2; shift 2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
short=${env_id#robustarms/}
step() { echo "$(date -u +%TZ) ship.sh: $*"; }

runs=()
for run in "$@"; do
  run=${run%/}; algo=$(basename "$(dirname "$run")"); kept=$here/$algo/$(basename "$run")
  [ "$(cd "$(dirname "$run")" && pwd)/$(basename "$run")" = "$kept" ] || "$here/carry.sh" keep "$run"
  runs+=("$kept")
done
step "recipe ship"; robustarms recipe ship --env "$env_id" --name "$name" "${runs[@]}"
step "recipe score"; robustarms recipe score --envs "$env_id" --names "$name" --quiet
step "leaderboard"
robustarms leaderboard --envs "$env_id" --policies "$name" --out leaderboard.csv --markdown leaderboard.md --readme README.md
step "pin"; python "$here/pin.py" "$env_id" "$name" --update tests/test_train.py
step "figures"; robustarms figures --out docs/figures
step "walls"; robustarms recipe walls --update docs/seeds.md
step "previews"; python experiments/preview_check/previews.py
seeds=models/$short/$name/seeds
for kept in "${runs[@]}"; do
  shipped=$seeds/seed${kept##*_}
  if cmp -s "$kept/model.zip" "$shipped/model.zip"; then rm -rf "$kept"
  else echo "ship.sh: $kept left in place (no byte-identical model in $seeds)" >&2; fi
done
step "done: update experiments/recipe_runs/README.md's table, docs/seeds.md's preview counts and the README preamble, then run"
echo "  pytest tests/test_findings.py tests/test_recipes.py tests/test_leaderboard.py tests/test_train.py -k shipped"
