#!/usr/bin/env bash
# Issue 23's experiment: the paper's strategies and learners in the named worlds beyond the paper
# (configs/worlds/, docs/model.md §11), at U = 2, 6, 10, 20 with the quick preset's budget.
#   experiments/worlds.sh [OUT=runs/worlds] [WORLD ...]    (default: every world of WORLDS)
#   experiments/worlds.sh OUT sync [DEST=docs/data/worlds]  (the finished parts, to be committed)
# Per world W, into OUT/W/ (one world after the other, so that finished worlds can be committed):
#   sweep: fwuav sweep --preset quick --world W --uavs 2,6,10,20 --seeds 3 --oracle-trials 0:
#          the paper's ddqn and ddqn-improved trained on 3 seeds, every heuristic beside them on
#          each seed's 40 fresh trials (the sweep layout: uNN/seedK/, uNN/ddqn-improved/seedK/)
#   oracle/uNN/reference: fwuav simulate --strategy all --oracle-trials TRIALS on TRIALS shared
#          trials (seed ORACLE_SEED): both oracles and every heuristic
#   oracle/uNN/LEARNER-seedK: each trained checkpoint greedy on the same trials (fwuav simulate
#          --strategy ddqn): its share of oracle-transit per trial, the CI over the 3 seeds
# then:  .venv/bin/python experiments/worlds_summary.py docs/results-worlds.md docs/data/worlds
#        (after sync and fwuav report per world; the commands are in that document)
# Environment: WORLDS ("paper urban hotspots urban-hotspots urban-power dense-urban
# uma-av-sampled": the reference first, the costliest last), UAVS ("2,6,10,20"), SEEDS (3),
# TRIALS (10), ORACLE_SEED (2323), THREADS (2), FWUAV_BIN, SWEEP_EXTRA / SIM_EXTRA (more
# options for the sweep / the reference simulate: a smoke test's smaller budget). The oracle
# runs at U = 6 also write steps.csv (the orbits of orbits.csv).
# Resumable: the sweep resumes itself; an oracle job whose episodes.csv exists is skipped. Each
# step appends "WORLD STEP wall_s X" to OUT/W/times.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/worlds}
bin=$(realpath "${FWUAV_BIN:-build/release/src/cli/fwuav}")
uavs=${UAVS:-2,6,10,20}
seeds=${SEEDS:-3}
trials=${TRIALS:-10}
oracle_seed=${ORACLE_SEED:-2323}
threads=${THREADS:-2}
all_worlds="paper urban hotspots urban-hotspots urban-power dense-urban uma-av-sampled"
log() { printf '%s worlds: %s\n' "$(date +%T)" "$*" >&2; }

if [ "${2:-}" = sync ]; then
  dest=${3:-docs/data/worlds}
  [ -d "$out" ] || { echo "worlds: no folder $out" >&2; exit 2; }
  for w in "$out"/*/; do
    w=$(basename "$w")
    [ -f "$out/$w/config.json" ] || continue
    # The sweep's small files without steps.csv (1.3 MB a job at U = 6; orbits.csv keeps what
    # the worlds document reads of it), then the finished oracle jobs and the timings.
    SWEEP_SYNC_SKIP=steps.csv experiments/sweep_sync.sh "$out/$w" "$dest/$w"
    # (A world whose sweep is still running has no oracle folder yet.)
    if [ -d "$out/$w/oracle" ]; then
      (cd "$out/$w" && find oracle -name episodes.csv -printf '%h\n' | while read -r d; do
        mkdir -p "$dest/$w/$d"
        cp -p "$d/episodes.csv" "$d/config.json" "$dest/$w/$d/"
      done)
    fi
    [ -f "$out/$w/times.txt" ] && cp -p "$out/$w/times.txt" "$dest/$w/"
    if compgen -G "$out/$w/oracle/u06/*/steps.csv" > /dev/null; then
      "${PYTHON:-.venv/bin/python}" experiments/worlds_summary.py --orbits "$out/$w" > "$dest/$w/orbits.csv.tmp"
      mv "$dest/$w/orbits.csv.tmp" "$dest/$w/orbits.csv"
    fi
  done
  echo "worlds: copied the finished parts of $out to $dest" >&2
  exit 0
fi

[ -x "$bin" ] || { echo "worlds: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
shift $(( $# > 0 ? 1 : 0 ))
worlds=${*:-${WORLDS:-$all_worlds}}
for w in $worlds; do
  [ -f "configs/worlds/$w.toml" ] || { echo "worlds: unknown world '$w' (configs/worlds/*.toml)" >&2; exit 2; }
done

timed() {  # timed WORLD STEP command...: runs it, appends "WORLD STEP wall_s X" to times.txt
  local w=$1 step=$2; shift 2
  local start; start=$(date +%s.%N)
  "$@"
  echo "$w $step wall_s $(echo "$(date +%s.%N) - $start" | bc)" >> "$out/$w/times.txt"
}

for w in $worlds; do
  d=$out/$w
  mkdir -p "$d"
  if [ ! -f "$d/sweep.csv" ]; then
    log "$w: sweep (U = $uavs, $seeds seeds)"
    timed "$w" sweep "$bin" sweep --preset quick --world "$w" --uavs "$uavs" --seeds "$seeds" \
      --oracle-trials 0 --threads "$threads" ${SWEEP_EXTRA:-} --out "$d" > "$d/sweep.log" 2>&1
  fi
  for u in ${uavs//,/ }; do
    uu=$(printf 'u%02d' "$u")
    o=$d/oracle/$uu
    mkdir -p "$o"
    steps=(); [ "$u" = 6 ] && steps=(--log-steps)
    if [ ! -f "$o/reference/episodes.csv" ]; then
      log "$w: oracles at U = $u ($trials trials)"
      timed "$w" "oracle-$uu" "$bin" simulate --preset quick --world "$w" --strategy all \
        --oracle-trials "$trials" --uavs "$u" --episodes "$trials" --seed "$oracle_seed" \
        --threads "$threads" "${steps[@]}" ${SIM_EXTRA:-} --out "$o/reference" > "$o/reference.log" 2>&1
    fi
    for ((k = 0; k < seeds; k++)); do
      for learner in ddqn ddqn-improved; do
        ckpt=$d/$uu; [ "$learner" = ddqn ] || ckpt=$ckpt/$learner
        [ "$seeds" -eq 1 ] || ckpt=$ckpt/seed$k
        r=$o/$learner-seed$k
        [ -f "$r/episodes.csv" ] && continue
        timed "$w" "$learner-$uu-seed$k" "$bin" simulate --strategy ddqn --checkpoint "$ckpt" \
          --uavs "$u" --episodes "$trials" --seed "$oracle_seed" --threads "$threads" \
          "${steps[@]}" --out "$r" > "$r.log" 2>&1
      done
    done
  done
  log "$w: done"
done
