#!/usr/bin/env bash
# Beyond the paper: how far the ddqn is from an oracle, how it copes with moving users, which of
# its design choices matter, and what fleets of 50 and 100 UAVs cost. Reuses the trained
# checkpoints of a quick reproduction (scripts/reproduce.sh; run it with --oracle-trials K for
# the oracle at every fleet size) and writes OUT/*/ plus OUT/summary.md with the tables of
# docs/results.md.
#   experiments/beyond_paper.sh [QUICK_DIR=runs/quick] [OUT=runs/beyond]
# Environment: ORACLE_TRIALS (5; only without oracle rows in QUICK_DIR), ABLATION_SEEDS (5),
# EVAL_EPISODES (40), FWUAV_BIN (build/release/src/cli/fwuav), PYTHON (.venv/bin/python: the
# summary imports fwuav).
set -euo pipefail
cd "$(dirname "$0")/.."
quick=${1:-runs/quick}
out=${2:-runs/beyond}
bin=${FWUAV_BIN:-build/release/src/cli/fwuav}
oracle_trials=${ORACLE_TRIALS:-5}
seeds=${ABLATION_SEEDS:-5}
eval_episodes=${EVAL_EPISODES:-40}
eval_seed=4242
[ -x "$bin" ] || { echo "beyond_paper: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
[ -f "$quick/sweep.csv" ] || { echo "beyond_paper: no quick sweep in $quick (run scripts/reproduce.sh)" >&2; exit 2; }
mkdir -p "$out"
log() { printf '%s beyond_paper: %s\n' "$(date +%T)" "$*" >&2; }
timed() {  # timed NAME command...: runs it and appends "NAME milliseconds" to OUT/timings.txt
  local name=$1; shift
  local start; start=$(date +%s%N)
  "$@" > "$out/$name.log" 2>&1
  echo "$name $(( ($(date +%s%N) - start) / 1000000 ))" >> "$out/timings.txt"  # milliseconds
}
: > "$out/timings.txt"

# 1. Oracle: the trained ddqn, every heuristic and the oracle on the same fresh trials. A quick
#    sweep run with --oracle-trials already holds them (every U); otherwise evaluate the oracle
#    here at U = 2, 10, 20 on ORACLE_TRIALS new trials.
if grep -q ',oracle,' "$quick/sweep.csv"; then
  log "oracle: from the sweep in $quick (run with --oracle-trials)"
  rm -rf "$out/oracle"
else
  for u in 2 10 20; do
    d=$(printf 'u%02d' "$u")
    log "oracle at U = $u ($oracle_trials trials)"
    rm -rf "$out/oracle/$d"
    timed "oracle_$d" "$bin" evaluate --checkpoint "$quick/$d" --episodes "$oracle_trials" \
      --oracle-trials "$oracle_trials" --seed "$eval_seed" --out "$out/oracle/$d"
  done
fi

# 2. Mobile users (random waypoint, no pause), the U = 10 fleet trained on static users.
for case in "static 0 0" "pedestrian 1 2" "vehicle 10 20"; do
  set -- $case
  log "mobility: $1"
  rm -rf "$out/mobility/$1"
  model=random-waypoint; [ "$1" = static ] && model=static
  timed "mobility_$1" "$bin" evaluate --checkpoint "$quick/u10" --episodes "$eval_episodes" \
    --seed "$eval_seed" --set mobility.model=$model --set mobility.speed_min_mps="$2" \
    --set mobility.speed_max_mps="$3" --out "$out/mobility/$1"
done

# 2b. The U = 10 fleet trained with vehicle-speed users (quick preset), evaluated on the same
#     trials as above.
vehicle=(--set mobility.model=random-waypoint --set mobility.speed_min_mps=10
         --set mobility.speed_max_mps=20)
log "mobility: trained on vehicle-speed users"
timed mobility_train_vehicle "$bin" sweep --preset quick --learners ddqn --uavs 10 --oracle-trials 0 \
  "${vehicle[@]}" --out "$out/mobility/train-vehicle"
rm -rf "$out/mobility/vehicle-trained"
timed mobility_vehicle_trained "$bin" evaluate --checkpoint "$out/mobility/train-vehicle/u10" \
  --episodes "$eval_episodes" --seed "$eval_seed" "${vehicle[@]}" \
  --out "$out/mobility/vehicle-trained"

# 3. Ablations at U = 10, quick preset, several training seeds each.
ablate() {
  local name=$1; shift
  log "ablation: $name ($seeds seeds)"
  timed "ablation_$name" "$bin" sweep --preset quick --learners ddqn --uavs 10 --seeds "$seeds" --oracle-trials 0 "$@" \
    --out "$out/ablation/$name"
}
ablate paper
ablate no-communication --set ddqn.communication=false
ablate fixed-order --set ddqn.decision_order=fixed
ablate shared-parameters --set ddqn.shared_parameters=true
ablate stack-1 --set ddqn.state_stack=1
ablate relu-heads --set ddqn.relu_stream_outputs=true

# 4. Scale: one episode's cost at U = 50 and 100 (areas 250 and 500 km^2).
for u in 10 20 50 100; do
  log "scale: U = $u"
  rm -rf "$out/scale/sim$u" "$out/scale/train$u"
  timed "scale_simulate_$u" "$bin" simulate --strategy all --uavs "$u" --episodes 2 --threads 1 \
    --out "$out/scale/sim$u"
  timed "scale_train_$u" "$bin" train --uavs "$u" --episodes 2 --threads 2 \
    --set ddqn.batch_size=64 --set ddqn.warmup_transitions=128 --out "$out/scale/train$u"
done

"${PYTHON:-.venv/bin/python}" experiments/beyond_summary.py "$out" "$quick" > "$out/summary.md.tmp"
mv "$out/summary.md.tmp" "$out/summary.md"
log "done: $out/summary.md"
