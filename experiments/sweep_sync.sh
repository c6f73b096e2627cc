#!/usr/bin/env bash
# Copies the small outputs of a sweep's finished jobs into a folder to be committed: the sweep's
# config.json and sweep.csv (written last, when every job is done), and for every job folder
# below it that has episodes.csv (uNN/, uNN/seedK/, a second learner's uNN/NAME/; a job writes
# episodes.csv last) its config.json, episodes.csv, training.csv, steps.csv and timing.json
# (not checkpoints, locks or logs). Rerun it as jobs finish; a resumed sweep skips the jobs
# whose files are copied back (`fwuav sweep` counts a job with episodes.csv as done).
#   experiments/sweep_sync.sh FROM TO      e.g. runs/quick docs/data/quick
# Environment: SWEEP_SYNC_SKIP, space-separated file names of that list not to copy (e.g.
# steps.csv: experiments/worlds.sh keeps what it needs of it in a smaller file).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sweep_sync.sh FROM TO" >&2; exit 2; }
from=$1 to=$2
[ -f "$from/config.json" ] || { echo "sweep_sync: $from: not a sweep folder (no config.json)" >&2; exit 2; }
small=()
for f in config.json episodes.csv training.csv steps.csv timing.json; do
  [[ " ${SWEEP_SYNC_SKIP:-} " == *" $f "* ]] || small+=("$f")
done
mkdir -p "$to"
for f in config.json sweep.csv; do
  if [ -f "$from/$f" ]; then cp -p "$from/$f" "$to/$f"; fi
done
jobs=0
while IFS= read -r d; do
  mkdir -p "$to/$d"
  for f in "${small[@]}"; do
    if [ -f "$from/$d/$f" ]; then cp -p "$from/$d/$f" "$to/$d/$f"; fi
  done
  jobs=$((jobs + 1))
done < <(cd "$from" && find . -mindepth 2 -maxdepth 4 -name episodes.csv -printf '%h\n' | sort)
echo "sweep_sync: $jobs finished jobs copied from $from to $to$([ -f "$from/sweep.csv" ] && echo ' (sweep complete)')" >&2
