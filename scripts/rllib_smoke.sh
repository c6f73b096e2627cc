#!/usr/bin/env bash
# The RLlib integration's smoke check: creates (or reuses) the venv of
# requirements/rllib-constraints.txt (torch 2.13.0 CPU, ray[rllib] 2.60.0, PettingZoo; ray pins
# gymnasium 1.2.2, hence a venv beside .venv-marl), installs the fwuav wheel into it, prints
# the versions, runs tests/python/test_integrations_rllib.py (RLlib's ParallelPettingZooEnv
# against parallel_env, the env runners' trials, the greedy policy, one training iteration,
# bad input) and examples/python/rllib_ppo.py --smoke (U = 2, 160 agent-steps, 2 evaluation
# trials through fwuav.evaluate), with the seconds each stage took.
#   scripts/rllib_smoke.sh [WHEEL]   WHEEL defaults to the newest build/dist/fwuav-*.whl
#   FWUAV_RLLIB_VENV=DIR             the venv (default .venv-rllib, ignored by git)
# The venv is rebuilt only when rllib-constraints.txt changed (a stamp in the venv); the wheel
# is reinstalled every run. About 1 min with the venv in place, 1.5 min more to build it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/smoke_venv.sh
smoke_init rllib_smoke
smoke_wheel "${1:-}"
install_rllib() { pip_q install -c "$1" "ray[rllib]" pettingzoo pytest; }
smoke_venv "${FWUAV_RLLIB_VENV:-.venv-rllib}" "$PWD/requirements/rllib-constraints.txt" install_rllib
stage "versions"
"$py" - <<'EOF'
import importlib.metadata as md
names = ["fwuav", "ray", "torch", "gymnasium", "pettingzoo", "numpy"]
print("rllib_smoke: versions: " + ", ".join(f"{n} {md.version(n)}" for n in names))
import ray.rllib  # noqa: F401
EOF

stage "tests/python/test_integrations_rllib.py"
"$py" -m pytest -q -p no:cacheprovider -W ignore::DeprecationWarning \
  tests/python/test_integrations_rllib.py
stage "examples/python/rllib_ppo.py --smoke"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" examples/python/rllib_ppo.py --smoke --out "$tmp/rllib-ppo"
test -s "$tmp/rllib-ppo/episodes.csv" && test -s "$tmp/rllib-ppo/config.json"
test -s "$tmp/rllib-ppo/timing.json"
grep -q '^0,rllib-ppo,2,' "$tmp/rllib-ppo/episodes.csv"
stage "done"
