#!/usr/bin/env bash
# Runs, or resumes, the paper-protocol sweep published in docs/results-paper.md, from a git
# worktree at the one commit recorded in docs/data/paper/COMMIT, with that worktree's own build,
# so that later changes to the code cannot mix commits into one result.
#
#   scripts/paper_run.sh run [sweep options, e.g. --threads 2]
#       creates the worktree if missing (default ../paper-run beside this checkout, or
#       $FWUAV_PAPER_WORKTREE), builds its fwuav, copies the finished jobs of docs/data/paper/
#       into its runs/paper/ (so a new machine resumes where the last one stopped), and runs
#       `fwuav sweep --preset paper --out runs/paper` there: the command scripts/reproduce.sh
#       runs for --preset paper.
#   scripts/paper_run.sh sync
#       copies the small outputs of every finished job (config.json, episodes.csv,
#       training.csv, steps.csv, timing.json; not checkpoints) and the sweep's config.json and
#       sweep.csv from the worktree into docs/data/paper/, to be committed.
#
# With -march=native, bit-identity holds per CPU model: on a new machine, rerun the smallest
# finished job in a scratch folder and compare its bytes with docs/data/paper/ first.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
data=$repo/docs/data/paper
commit=$(cat "$data/COMMIT")
wt=${FWUAV_PAPER_WORKTREE:-$(dirname "$repo")/paper-run}
out=$wt/runs/paper
small=(config.json episodes.csv training.csv steps.csv timing.json)

copy_finished() {  # FROM TO: the sweep's files and every job folder that has episodes.csv
  local from=$1 to=$2 f d
  mkdir -p "$to"
  for f in config.json sweep.csv; do [ -f "$from/$f" ] && cp -p "$from/$f" "$to/$f"; done
  for d in "$from"/u[0-9]*; do
    [ -f "$d/episodes.csv" ] || continue
    mkdir -p "$to/${d##*/}"
    for f in "${small[@]}"; do [ -f "$d/$f" ] && cp -p "$d/$f" "$to/${d##*/}/$f"; done
  done
  return 0
}

case ${1:-} in
  run)
    shift
    if [ ! -d "$wt" ]; then git -C "$repo" worktree add --detach "$wt" "$commit"; fi
    head=$(git -C "$wt" rev-parse HEAD)
    if [ "$head" != "$(git -C "$repo" rev-parse "$commit^{commit}")" ]; then
      echo "paper_run: $wt is at $head, not at the recorded commit $commit" >&2
      exit 2
    fi
    (cd "$wt" && cmake --preset release >/dev/null && cmake --build --preset release --target fwuav)
    [ -d "$out" ] || copy_finished "$data" "$out"
    echo "paper_run: commit $commit, CPU $(lscpu | sed -n 's/^Model name: *//p'), out $out"
    exec "$wt/build/release/src/cli/fwuav" sweep --preset paper --out "$out" "$@"
    ;;
  sync)
    copy_finished "$out" "$data"
    echo "paper_run: finished jobs in $data: $(ls -d "$data"/u[0-9]* 2>/dev/null | wc -l)"
    ;;
  *)
    sed -n '2,19p' "$0" >&2
    exit 2
    ;;
esac
