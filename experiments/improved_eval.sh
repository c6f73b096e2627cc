#!/usr/bin/env bash
# Issue 12's evaluation of the improved learner (configs/improved.toml) against the paper's ddqn
# and oracle-transit (the best static orbits found, flown from the start position): fresh training
# seeds, one shared set of evaluation trials.
#   experiments/improved_eval.sh [OUT=runs/improved-eval] [main|ablation|all|cost|sync [DEST]]
#   main:     for every U: oracle-transit on the trials; `ddqn` (--preset quick) and
#             `improved` (--preset improved) trained on each seed and evaluated greedily on them
#   ablation: at ABLATION_U, each component removed from / added to the improved learner
#   cost:     training cost per episode, both learners one after the other at every
#             (U in COST_UAVS, threads in COST_THREADS): `fwuav train --episodes COST_EPISODES
#             --seed 7`, into OUT/cost.txt ("NAME U threads N episodes E train_s X"); run it on
#             an otherwise idle machine (it replaces OUT/cost.txt when it has finished)
#   sync:     copies the small outputs (eval/, the training config.json, the oracle runs,
#             times.txt, cost.txt, summary.md; not checkpoints or training.csv) to DEST
#             (docs/data/improved/eval), to be committed
# then:      .venv/bin/python experiments/improved_summary.py OUT > OUT/summary.md
# Environment: SEEDS ("201 202 203 204 205"; the tuning used 101), EVAL_SEED (3031; the tuning
# used 2027), TRIALS (20), UAVS ("20 2 10 6 14 4 16 8 12 18": an order that covers the range
# early), ABLATION_U (10), JOBS (2 jobs at a time, one thread each), COST_UAVS (UAVS, sorted),
# COST_THREADS ("2 1"), COST_EPISODES (20), FWUAV_BIN.
# Resumable: a job whose eval/episodes.csv (oracle: episodes.csv) exists is skipped. Each job
# appends "NAME U SEED train_s X eval_s Y" to OUT/times.txt (wall seconds; the two learners of
# one (U, seed) run side by side, so their costs are compared under the same load).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/improved-eval}
what=${2:-main}
bin=$(realpath "${FWUAV_BIN:-build/release/src/cli/fwuav}")
seeds=${SEEDS:-201 202 203 204 205}
eval_seed=${EVAL_SEED:-3031}
trials=${TRIALS:-20}
uavs=${UAVS:-20 2 10 6 14 4 16 8 12 18}
ablation_u=${ABLATION_U:-10}
jobs=${JOBS:-2}
[ -x "$bin" ] || { echo "improved_eval: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
case $what in main | ablation | all | cost | sync) ;; *) echo "improved_eval: unknown part '$what' (main, ablation, all, cost, sync)" >&2; exit 2 ;; esac
if [ "$what" = sync ]; then
  dest=$(realpath -m "${3:-docs/data/improved/eval}")
  [ -d "$out" ] || { echo "improved_eval: no folder $out" >&2; exit 2; }
  mkdir -p "$dest"
  (cd "$out" && find . -type f ! -name '*.log' \( -path '*/eval/*' -o -path '*/train/config.json' \
    -o -path './oracle/*' -o -name times.txt -o -name cost.txt -o -name summary.md \) \
    -exec cp --parents {} "$dest/" \;)
  echo "improved_eval: copied the small outputs of $out to $dest" >&2
  exit 0
fi
mkdir -p "$out"

# The variants: NAME|fwuav options. quick = the paper's ddqn at the quick budget.
variants=(
  "quick|--preset quick"
  "improved|--preset improved"
  "minus-difference|--preset improved --set ddqn.reward=local-change"
  "plus-shared|--preset improved --set ddqn.shared_parameters=true --set ddqn.shared_updates=per-agent"
  "minus-repeat|--preset improved --set ddqn.action_repeat=1"
  "minus-nstep|--preset improved --set ddqn.n_step=1"
  "minus-polyak|--preset improved --set ddqn.target_tau=0"
  "plus-onehot|--preset improved --set ddqn.action_encoding=one-hot"
)
variants_text=$(printf '%s\n' "${variants[@]}")
options_of() { sed -n "s/^$1|//p" <<< "$variants_text"; }  # the options of variant NAME

job() {  # job oracle U | job VARIANT U SEED
  local name=$1 u=$2 uu d s m e
  uu=$(printf 'u%02d' "$u")
  if [ "$name" = oracle ]; then
    d=$out/oracle/$uu
    [ -f "$d/episodes.csv" ] && return 0
    mkdir -p "$out/oracle"
    s=$(date +%s.%N)
    "$bin" simulate --preset quick --strategy oracle-transit --uavs "$u" --episodes "$trials" \
      --seed "$eval_seed" --threads 1 --out "$d" > "$d.log" 2>&1
    echo "oracle $u - sim_s $(echo "$(date +%s.%N) - $s" | bc)" >> "$out/times.txt"
    return 0
  fi
  local seed=$3 opts
  opts=$(options_of "$name")
  d=$out/$name/$uu/s$seed
  [ -f "$d/eval/episodes.csv" ] && return 0
  mkdir -p "$d"
  s=$(date +%s.%N)
  # shellcheck disable=SC2086  # opts is a list of options
  "$bin" train $opts --uavs "$u" --episodes 150 --seed "$seed" --threads 1 --out "$d/train" \
    > "$d/train.log" 2>&1 || { echo "improved_eval: training $name U=$u seed $seed failed: $d/train.log" >&2; return 1; }
  m=$(date +%s.%N)
  "$bin" evaluate --checkpoint "$d/train" --episodes "$trials" --seed "$eval_seed" --threads 1 \
    --out "$d/eval" > "$d/eval.log" 2>&1 || { echo "improved_eval: evaluating $name U=$u seed $seed failed: $d/eval.log" >&2; return 1; }
  e=$(date +%s.%N)
  echo "$name $u $seed train_s $(echo "$m - $s" | bc) eval_s $(echo "$e - $m" | bc)" >> "$out/times.txt"
}

if [ "$what" = cost ]; then
  episodes=${COST_EPISODES:-20}
  tmp=$out/cost.txt.part
  mkdir -p "$out/cost"
  : > "$tmp"
  for u in ${COST_UAVS:-$(tr ' ' '\n' <<< "$uavs" | sort -n | tr '\n' ' ')}; do
    for threads in ${COST_THREADS:-2 1}; do
      for name in quick improved; do
        d=$out/cost/$name-$(printf 'u%02d' "$u")-t$threads
        rm -rf "$d"
        s=$(date +%s.%N)
        # shellcheck disable=SC2046  # the variant's options are a list
        "$bin" train $(options_of "$name") --uavs "$u" --episodes "$episodes" --seed 7 \
          --threads "$threads" --out "$d" > "$d.log" 2>&1 \
          || { echo "improved_eval: cost run $name U=$u threads $threads failed: $d.log" >&2; exit 1; }
        echo "$name $u threads $threads episodes $episodes train_s $(echo "$(date +%s.%N) - $s" | bc)" >> "$tmp"
        rm -rf "$d" "$d.log"
      done
    done
  done
  rmdir "$out/cost" 2> /dev/null || true
  mv "$tmp" "$out/cost.txt"
  echo "improved_eval: wrote $out/cost.txt ($(lscpu | sed -n 's/^Model name: *//p'))" >&2
  exit 0
fi

list=$out/jobs.txt
: > "$list"
if [ "$what" != ablation ]; then
  for u in $uavs; do
    echo "oracle $u" >> "$list"
    for seed in $seeds; do echo "quick $u $seed" >> "$list"; echo "improved $u $seed" >> "$list"; done
  done
fi
if [ "$what" != main ]; then
  grep -qx "oracle $ablation_u" "$list" || echo "oracle $ablation_u" >> "$list"
  for seed in $seeds; do
    for v in "${variants[@]:2}"; do echo "${v%%|*} $ablation_u $seed" >> "$list"; done
  done
fi
export -f job options_of
export out bin trials eval_seed variants_text
xargs -P "$jobs" -L 1 bash -c 'job "$@"' _ < "$list"
echo "improved_eval: done; .venv/bin/python experiments/improved_summary.py $out > $out/summary.md" >&2
