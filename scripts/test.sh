#!/usr/bin/env bash
# Builds fwuav and runs every test: unit, property and end-to-end tests (ctest, release build),
# the figure script's tests, short fuzzing runs, the 2-rank MPI sweep check, and the whole
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
# Installs missing Debian packages first (scripts/install-deps.sh).
#   FWUAV_SKIP_ASAN=1  skip the sanitizer build      FWUAV_FUZZ_SECONDS=N  per fuzz target (20)
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { printf '\n=== %s (%s)\n' "$1" "$(date +%T)"; }
jobs=$(nproc)

stage "dependencies"
bash scripts/install-deps.sh

stage "release build"
cmake --preset release >/dev/null
cmake --build --preset release -j"$jobs"

stage "tests (release)"
ctest --preset release

stage "Python package tests (PettingZoo suites, CLI agreement)"
PYTHONPATH="build/release/python:${FWUAV_SHARED_PYTHON:-../shared/python}" \
  /usr/bin/python3 -m pytest -q tests/python

stage "figure script tests"
/usr/bin/python3 tests/plot/test_plot.py

if [ -x fuzz/run_fuzzers.sh ]; then
  stage "fuzzing (${FWUAV_FUZZ_SECONDS:-20} s per target)"
  fuzz/run_fuzzers.sh "${FWUAV_FUZZ_SECONDS:-20}"
fi

if [ -x scripts/mpi_sweep_check.sh ]; then
  stage "MPI: 2-rank sweep equals 1-rank sweep"
  FWUAV_MPI_BIN=build/release/src/cli/fwuav scripts/mpi_sweep_check.sh
fi

if [ "${FWUAV_SKIP_ASAN:-0}" != 1 ]; then
  stage "AddressSanitizer + UBSan build and tests"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --preset asan
fi
stage "all tests passed"
