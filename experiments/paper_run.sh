#!/usr/bin/env bash
# Runs, or resumes, the paper-protocol sweep published in docs/results-paper.md, from a git
# worktree at the one commit recorded in docs/data/paper/COMMIT, with that worktree's own build,
# so that later changes to the code cannot mix commits into one result.
#
#   experiments/paper_run.sh run [sweep options, e.g. --threads 2]
#       creates the worktree if missing (default ../paper-run beside this checkout, or
#       $FWUAV_PAPER_WORKTREE), builds its fwuav, copies the finished jobs of docs/data/paper/
#       into its runs/paper/ (so a new machine resumes where the last one stopped), and runs
#       `fwuav sweep --preset paper --out runs/paper` there: the command scripts/reproduce.sh
#       runs for --preset paper.
#   experiments/paper_run.sh oracle [--threads N]
#       runs both oracles (and the heuristics beside them) on the first 10 evaluation trials of
#       every fleet size, with the worktree's fwuav: `fwuav simulate --preset paper --strategy
#       all --oracle-trials 10 --episodes 10 --uavs U --seed <the jobs' evaluation seed>` into
#       its runs/paper-oracle/uNN/, so the sweep itself stays the paper preset unmodified. The
#       heuristics' rows must equal the sweep's first 10 rows of each (checked by `sync`).
#   experiments/paper_run.sh sync
#       copies the small outputs of every finished job (config.json, episodes.csv,
#       training.csv, steps.csv, timing.json; not checkpoints) and the sweep's config.json and
#       sweep.csv from the worktree into docs/data/paper/, and the finished oracle runs into
#       docs/data/paper/oracle/, to be committed.
#
# With -march=native, bit-identity holds per CPU model: on a new machine, rerun the smallest
# finished job in a scratch folder and compare its bytes with docs/data/paper/ first.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
data=$repo/docs/data/paper
commit=$(cat "$data/COMMIT")
wt=${FWUAV_PAPER_WORKTREE:-$(dirname "$repo")/paper-run}
out=$wt/runs/paper

copy_finished() {  # FROM TO: the sweep's files and every finished job's small outputs
  bash "$repo/experiments/sweep_sync.sh" "$1" "$2"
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
  oracle)
    shift
    bin=$wt/build/release/src/cli/fwuav
    [ -x "$bin" ] || { echo "paper_run: run 'experiments/paper_run.sh run' first (builds $bin)" >&2; exit 2; }
    # Every job of the paper sweep (one seed per U) evaluates on the trials of
    # SweepEvalSeed(sweep seed 1): the same seed at every U, recorded in each job's config.json.
    seed=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"]["eval_seed"])' \
      "$(ls "$out"/u*/config.json "$data"/u*/config.json 2>/dev/null | head -1)")
    for u in 20 18 16 14 12 10 8 6 4 2; do
      d=$wt/runs/paper-oracle/$(printf 'u%02d' "$u")
      [ -f "$d/episodes.csv" ] && continue
      "$bin" simulate --preset paper --strategy all --oracle-trials 10 --episodes 10 --uavs "$u" \
        --seed "$seed" --out "$d" "$@"
    done
    ;;
  sync)
    copy_finished "$out" "$data"
    for d in "$wt"/runs/paper-oracle/u[0-9]*; do
      [ -f "$d/episodes.csv" ] || continue
      mkdir -p "$data/oracle/${d##*/}"
      cp -p "$d/episodes.csv" "$d/config.json" "$data/oracle/${d##*/}/"
    done
    # The oracle runs were on the sweep's trials: their heuristic rows equal the sweep's.
    python3 - "$data" <<'EOF'
import pathlib, sys
data = pathlib.Path(sys.argv[1])
for oracle in sorted((data / "oracle").glob("u[0-9]*/episodes.csv")):
    job = data / oracle.parent.name / "episodes.csv"
    if not job.exists():
        continue
    def rows(path):
        lines = path.read_text().splitlines()[1:]
        return {tuple(l.split(",")[:2]): l for l in lines
                if l.split(",")[1] not in ("ddqn", "oracle", "oracle-transit")}
    a, b = rows(oracle), rows(job)
    same = all(b.get(k) == v for k, v in a.items())
    print("paper_run: %s: %d heuristic rows %s the sweep's" %
          (oracle.parent.name, len(a), "equal" if same else "DIFFER FROM"))
    if not same:
        sys.exit(1)
EOF
    echo "paper_run: finished jobs in $data: $(ls -d "$data"/u[0-9]* 2>/dev/null | wc -l)"
    ;;
  *)
    sed -n '2,19p' "$0" >&2
    exit 2
    ;;
esac
