#!/usr/bin/env bash
# Builds fwuav and runs every test: the source gates (clang-format, flake8, the layer order),
# unit, property and end-to-end tests (ctest, release build with -Werror), the Python tests,
# short fuzzing runs, the 2-rank MPI sweep check, the paper path shrunk to seconds, the whole
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer, and the check that Debug,
# Release and ASan builds write the same bytes.
# Installs missing Debian packages first (scripts/install-deps.sh).
#   FWUAV_SKIP_ASAN=1  skip the sanitizer build      FWUAV_FUZZ_SECONDS=N  per fuzz target (10)
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { printf '\n=== %s (%s)\n' "$1" "$(date +%T)"; }
jobs=$(nproc)

stage "dependencies"
bash scripts/install-deps.sh

stage "source gates: clang-format, flake8, layer order"
clang-format --dry-run --Werror $(find src bench fuzz -name '*.cc' -o -name '*.h' | sort)
/usr/bin/python3 -m flake8 python scripts/*.py tests/python examples/python bench/*.py
/usr/bin/python3 scripts/check_layers.py

stage "release build"
cmake --preset release -DFWUAV_WERROR=ON >/dev/null
cmake --build --preset release -j"$jobs"

stage "tests (release)"
ctest --preset release

stage "Python: pytest (PettingZoo suites, CLI agreement, report, figures, statistics)"
FWUAV_BIN=build/release/src/cli/fwuav /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python

if [ -x fuzz/run_fuzzers.sh ]; then
  stage "fuzzing (${FWUAV_FUZZ_SECONDS:-10} s per target)"
  fuzz/run_fuzzers.sh "${FWUAV_FUZZ_SECONDS:-10}"
fi

if [ -x scripts/mpi_sweep_check.sh ]; then
  stage "MPI: 2-rank sweep equals 1-rank sweep"
  FWUAV_MPI_BIN=build/release/src/cli/fwuav scripts/mpi_sweep_check.sh
fi

stage "paper path: reproduce.sh --preset paper, shrunk; resume from the small files"
scripts/paper_path_check.sh build/release/src/cli/fwuav

if [ "${FWUAV_SKIP_ASAN:-0}" != 1 ]; then
  stage "AddressSanitizer + UBSan build and tests"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --preset asan
fi
stage "Debug = Release = ASan: the same bytes from every build type"
cmake --preset debug >/dev/null
cmake --build --preset debug -j"$jobs" --target fwuav
builds=(build/release/src/cli/fwuav build/debug/src/cli/fwuav)
if [ "${FWUAV_SKIP_ASAN:-0}" != 1 ]; then builds+=(build/asan/src/cli/fwuav); fi
ASAN_OPTIONS=detect_leaks=1 scripts/build_identity_check.sh "${builds[@]}"

stage "all tests passed"
