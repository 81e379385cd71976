#!/bin/bash
# Keep an unfinished run across machines (this one is new each session, and a PPO run of 6M steps
# outlasts a session): `save RUN` copies its run files and newest checkpoint (model, VecNormalize
# statistics, wall.json; ~0.5 MB for PPO) into experiments/recipe_runs/partial/ALGO/; `restore OUT`
# copies every saved one back under OUT, where `queue.sh` or `robustarms train ... --resume` continues it;
# `keep RUN...` copies finished runs' files (no checkpoints, no TensorBoard logs) into ALGO/, toward a recipe.
# SAC's replay buffer (tens of MB) is not kept: a resumed SAC run without it is another algorithm,
# so a SAC seed finishes on the machine it started on (one kept for the next session, as on 2026-12-21, will do).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
finished() {  # trained to its budget (finished.py: 0 yes, 1 no, anything else: it could not tell)
  local rc=0; python "$here/finished.py" "$1" || rc=$?
  [ "$rc" -le 1 ] || { echo "$0: $here/finished.py failed (exit $rc)" >&2; exit 2; }
  return "$rc"
}
case "${1:-}" in
  save)
    run=${2:?save RUN}; run=${run%/}; algo=$(basename "$(dirname "$run")"); name=$(basename "$run")
    [ "$algo" != sac ] || { echo "$run: a SAC run is not carried (its replay buffer stays behind)" >&2; exit 2; }
    if finished "$run"; then
      echo "$run is trained to its budget: keep its run files instead (README.md)" >&2; exit 2
    fi
    newest=$(ls "$run/checkpoints" | sed -n 's/^model_\([0-9]*\)_steps\.zip$/\1/p' | sort -n | tail -1)
    [ -n "$newest" ] || { echo "$run has no checkpoint" >&2; exit 2; }
    dest=$here/partial/$algo/$name; rm -rf "$dest"; mkdir -p "$dest/checkpoints"
    # the run's own files too: one stopped by a signal saved model.zip and train.json past its last checkpoint
    find "$run" -maxdepth 1 -type f -exec cp {} "$dest"/ \;
    cp "$run/checkpoints/model_${newest}_steps.zip" "$run/checkpoints/wall.json" "$dest/checkpoints/"
    cp "$run/checkpoints/model_vecnormalize_${newest}_steps.pkl" "$dest/checkpoints/" 2>/dev/null || true
    echo "saved $run at $newest steps to $dest" ;;
  keep)
    for run in "${@:2}"; do
      run=${run%/}; algo=$(basename "$(dirname "$run")"); name=$(basename "$run")
      finished "$run" || { echo "$run is not trained to its budget: save it instead" >&2; exit 2; }
    done
    for run in "${@:2}"; do
      run=${run%/}; algo=$(basename "$(dirname "$run")"); name=$(basename "$run")
      dest=$here/$algo/$name; rm -rf "$dest"; mkdir -p "$dest"
      find "$run" -maxdepth 1 -type f -exec cp {} "$dest"/ \;   # the run files: no checkpoints/, no tb/
      rm -rf "$here/partial/$algo/$name"; echo "kept $run in $dest"
    done ;;
  restore)
    out=${2:?restore OUT}
    for dest in "$here"/partial/*/*/; do
      [ -d "$dest" ] || continue; dest=${dest%/}
      target=$out/$(basename "$(dirname "$dest")")/$(basename "$dest")
      [ ! -e "$target" ] || { echo "$target exists: left as it is"; continue; }
      mkdir -p "$(dirname "$target")"; cp -r "$dest" "$target"; echo "restored $target"
    done ;;
  *) echo "usage: $0 save RUN | restore OUT | keep RUN..." >&2; exit 2 ;;
esac
