#!/usr/bin/env bash
# The MARL integrations' smoke check: creates (or reuses) the venv of
# requirements/marl-constraints.txt (torch 2.13.0 CPU, TorchRL, BenchMARL, Stable-Baselines3,
# SuperSuit), installs the fwuav wheel into it, prints the versions, runs
# tests/python/test_integrations_*.py (the TorchRL env against parallel_env, check_env_specs,
# rollouts; BenchMARL's MAPPO, IPPO and QMIX on tiny experiments; the SB3 truncation wrapper),
# examples/python/sb3_ppo.py --smoke and experiments/marl.py --smoke (issue 22's driver: every
# algorithm, the heuristics, the oracles and a C++ control at U = 2 on tiny budgets; then mappo
# and qmix stopped part-way and resumed, byte-identical to the uninterrupted jobs).
#   scripts/marl_smoke.sh [WHEEL]   WHEEL defaults to the newest build/dist/fwuav-*.whl
#   FWUAV_MARL_VENV=DIR             the venv (default .venv-marl, ignored by git)
# The venv is rebuilt only when marl-constraints.txt changed (a stamp in the venv); the wheel
# is reinstalled every run. About 1 min with the venv in place, 3 min more to build it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/smoke_venv.sh
smoke_init marl_smoke
smoke_wheel "${1:-}"
install_marl() {
  pip_q install -c "$1" torchrl tensordict stable-baselines3 supersuit hydra-core \
    tqdm numpy gymnasium pettingzoo pytest
  # BenchMARL's torchvision and av requirements are for video logging only: not installed.
  pip_q install -c "$1" --no-deps benchmarl
}
smoke_venv "${FWUAV_MARL_VENV:-.venv-marl}" "$PWD/requirements/marl-constraints.txt" install_marl
stage "versions"
"$py" - <<'EOF'
import importlib.metadata as md
names = ["fwuav", "torch", "torchrl", "tensordict", "benchmarl", "stable_baselines3",
         "supersuit", "pettingzoo", "gymnasium", "numpy"]
print("marl_smoke: versions: " + ", ".join(f"{n} {md.version(n)}" for n in names))
import fwuav.integrations.torchrl, fwuav.integrations.benchmarl  # noqa: E401,F401
EOF

stage "integration tests"
"$py" -m pytest -q -p no:cacheprovider -W ignore::DeprecationWarning \
  tests/python/test_integrations_torchrl.py tests/python/test_integrations_benchmarl.py \
  tests/python/test_integrations_sb3.py
stage "examples/python/sb3_ppo.py --smoke"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" examples/python/sb3_ppo.py --smoke --out "$tmp/sb3-ppo"
test -s "$tmp/sb3-ppo/episodes.csv"
stage "experiments/marl.py --smoke"
"$py" experiments/marl.py --smoke --out "$tmp/marl"
test -s "$tmp/marl/u02/mappo/seed0/episodes.csv" && test -s "$tmp/marl/u02/sb3-ppo/seed0/training.csv"
# The sweep's ddqn flown, and its training record copied beside it.
cmp "$tmp/marl/smoke-sweep/u02/training.csv" "$tmp/marl/u02/ddqn/seed0/train/training.csv"
# A larger budget: the cpp step trains ddqn-x2 itself (no sweep has that budget); --no-control
# leaves ddqn-previous-x2 out. The sweep given as its small files only (no checkpoint, as
# committed in docs/data/worlds): ddqn-x2 still trains on the sweep's training trials (its
# train seed 1, not 1000 + k).
mkdir -p "$tmp/sweep-small/u02"
cp "$tmp/marl/smoke-sweep/u02/config.json" "$tmp/sweep-small/u02/"
"$py" experiments/marl.py cpp --smoke --budget-scale 2 --no-control --out "$tmp/marl" \
  --cpp-sweep "$tmp/sweep-small"
test -s "$tmp/marl/u02/ddqn-x2/seed0/episodes.csv" && test ! -e "$tmp/marl/u02/ddqn-previous-x2"
grep -q '"episodes": 32' "$tmp/marl/u02/ddqn-x2/seed0/train/config.json"
grep -q '^  "seed": 1,$' "$tmp/marl/u02/ddqn-x2/seed0/train/config.json"
stage "experiments/marl.py --smoke: jobs stopped part-way and resumed (marl_resume.py)"
# mappo and qmix checkpointed every iteration, the process stopped (exit 75, as if killed) on
# the 3rd batch of a job (of 4), rerun until done: the same files as the uninterrupted run's.
resume=(experiments/marl.py python --smoke --algorithms mappo,qmix --checkpoint-every 1
  --out "$tmp/resumed")
for want in 75 75 0; do
  status=0
  FWUAV_MARL_STOP_AFTER_BATCHES=$([ "$want" = 0 ] && echo 0 || echo 3) "$py" "${resume[@]}" \
    || status=$?
  [ "$status" = "$want" ] || { echo "marl_smoke: resume: exit $status, expected $want" >&2; exit 1; }
done
for algo in mappo qmix; do
  for f in training.csv episodes.csv; do
    cmp "$tmp/marl/u02/$algo/seed0/$f" "$tmp/resumed/u02/$algo/seed0/$f"
  done
  grep -q '"attempts": 2' "$tmp/resumed/u02/$algo/seed0/timing.json"
  test ! -e "$tmp/resumed/u02/$algo/seed0/resume.pt"
done
# A checkpoint written with other settings is refused (the job fails, named), not resumed.
other=(experiments/marl.py python --smoke --algorithms mappo --checkpoint-every 1 --out "$tmp/other")
FWUAV_MARL_STOP_AFTER_BATCHES=3 "$py" "${other[@]}" 2>/dev/null && exit 1 || [ $? = 75 ]
! "$py" "${other[@]}" --set experiment.lr=1e-3 2>"$tmp/other.err" || exit 1
grep -q "resume.pt: written by another job or other settings" "$tmp/other.err"
cp docs/results-marl.md "$tmp/results-marl.md"  # its tables from the smoke run, in a copy
"$py" experiments/marl_summary.py "$tmp/results-marl.md" "$tmp/marl"
grep -q '^| mappo | team | 1 |' "$tmp/results-marl.md"
grep -q '^| 2 | ddqn-x2 | 1 | [0-9.]* | [0-9.]* | ' "$tmp/results-marl.md"  # its curve: 2 windows
stage "done"
