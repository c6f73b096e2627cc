#!/usr/bin/env bash
# README's "Learning from Python" table: examples/python/independent_dqn.py trained with three
# seeds and evaluated on the held-out trials of `fwuav evaluate --seed 424242`, beside the
# energy-saving orbit on the same trials (the example evaluates both). About a minute of one
# core per seed.
#   experiments/python_dqn.sh [OUT=runs/python-dqn]
# then: .venv/bin/python experiments/python_dqn_summary.py OUT   (the table README quotes)
# Environment: SEEDS ("1 2 3"), PYTHON (.venv/bin/python), FWUAV_BIN (build/release/src/cli/fwuav).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/python-dqn}
python=${PYTHON:-.venv/bin/python}
bin=${FWUAV_BIN:-build/release/src/cli/fwuav}
[ -x "$bin" ] || { echo "python_dqn: build first (cmake --preset release && cmake --build --preset release)" >&2; exit 2; }
mkdir -p "$out"
# The heuristics on the held-out trials, so that `fwuav report OUT` draws the learner beside them.
"$bin" simulate --strategy all --uavs 2 --episodes 20 --seed 424242 --out "$out/u02" > "$out/simulate.log"
for seed in ${SEEDS:-1 2 3}; do
  echo "$(date +%T) python_dqn: seed $seed" >&2
  rm -rf "$out/u02/seed$seed"  # the example refuses to append to a finished log
  "$python" examples/python/independent_dqn.py --seed "$seed" \
    --out "$out/u02/seed$seed/independent-dqn" > "$out/seed$seed.json.tmp"
  mv "$out/seed$seed.json.tmp" "$out/seed$seed.json"
done
echo "python_dqn: done ($(lscpu | sed -n 's/^Model name: *//p')); $python experiments/python_dqn_summary.py $out" >&2
