#!/usr/bin/env bash
# How strong the oracle's search is: its EE on the same trials under stronger searches (more
# rounds, random restarts, a hill-climbing refinement), and what each costs.
#   experiments/oracle_strength.sh [OUT=runs/oracle-strength] [run|sync [DEST]]
#   run:  for each U in UAVS and each variant below, `fwuav simulate --preset quick --strategy
#         oracle --uavs U --episodes TRIALS --seed SEED --set flight.steps=STEPS --threads 1
#         VARIANT-OPTIONS` into
#         OUT/VARIANT/uNN/, JOBS at a time (each job's wall time in OUT/times.txt:
#         "VARIANT U sim_s X"; the variants of one U run side by side, so their costs compare)
#   sync: copies every episodes.csv, config.json and times.txt to DEST (docs/data/oracle-strength)
# then:   .venv/bin/python experiments/oracle_strength_summary.py OUT > OUT/summary.md
# Environment: UAVS ("20 10 6 2"), TRIALS (10; TRIALS_20, 4, at U = 20, where a trial of the
# strongest search costs a few minutes), STEPS (60: T, the oracle's cost is linear in it),
# SEED (5151: not an evaluation seed of any other experiment), JOBS (2), FWUAV_BIN
# (build/release/src/cli/fwuav). Resumable: a job whose episodes.csv exists is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/oracle-strength}
what=${2:-run}
bin=$(realpath "${FWUAV_BIN:-build/release/src/cli/fwuav}")
uavs=${UAVS:-20 10 6 2}
trials=${TRIALS:-10}
trials20=${TRIALS_20:-4}
steps=${STEPS:-60}
seed=${SEED:-5151}
jobs=${JOBS:-2}
case $what in run | sync) ;; *) echo "oracle_strength: unknown part '$what' (run, sync)" >&2; exit 2 ;; esac
if [ "$what" = sync ]; then
  dest=$(realpath -m "${3:-docs/data/oracle-strength}")
  [ -d "$out" ] || { echo "oracle_strength: no folder $out" >&2; exit 2; }
  mkdir -p "$dest"
  (cd "$out" && find . -type f \( -name episodes.csv -o -name config.json -o -name times.txt \) \
    -exec cp --parents {} "$dest/" \;)
  echo "oracle_strength: copied the small outputs of $out to $dest" >&2
  exit 0
fi
[ -x "$bin" ] || { echo "oracle_strength: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
mkdir -p "$out"

# NAME|--set options; "default" is the oracle as configured by default.
variants=(
  "default|"
  "rounds10|--set oracle.rounds=10"
  "climb|--set oracle.refine=climb"
  "restarts2|--set oracle.restarts=2"
  "restarts2-climb|--set oracle.restarts=2 --set oracle.refine=climb"
)
variants_text=$(printf '%s\n' "${variants[@]}")
options_of() { sed -n "s/^$1|//p" <<< "$variants_text"; }

job() {  # job VARIANT U
  local name=$1 u=$2 d s n=$trials
  [ "$u" = 20 ] && n=$trials20
  d=$out/$name/$(printf 'u%02d' "$u")
  [ -f "$d/episodes.csv" ] && return 0
  mkdir -p "$out/$name"
  s=$(date +%s.%N)
  # shellcheck disable=SC2046  # the variant's options are a list
  "$bin" simulate --preset quick --strategy oracle --uavs "$u" --episodes "$n" --seed "$seed" \
    --set flight.steps="$steps" --threads 1 $(options_of "$name") --out "$d" > "$d.log" 2>&1 \
    || { echo "oracle_strength: $name U=$u failed: $d.log" >&2; return 1; }
  echo "$name $u sim_s $(echo "$(date +%s.%N) - $s" | bc)" >> "$out/times.txt"
  echo "oracle_strength: $name U=$u done" >&2
}

list=$out/jobs.txt
: > "$list"
for u in $uavs; do
  for v in "${variants[@]}"; do echo "${v%%|*} $u" >> "$list"; done
done
export -f job options_of
export out bin trials trials20 steps seed variants_text
xargs -P "$jobs" -L 1 bash -c 'job "$@"' _ < "$list"
echo "oracle_strength: done ($(lscpu | sed -n 's/^Model name: *//p')); .venv/bin/python experiments/oracle_strength_summary.py $out > $out/summary.md" >&2
