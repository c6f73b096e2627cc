#!/usr/bin/env bash
# The build variants test.sh checks besides Release: the AddressSanitizer + UndefinedBehaviorSanitizer
# build with its tests (ctest --preset asan), and the Debug build of the fwuav program (for the
# identity check). test.sh runs this in the background at the lowest CPU priority while its
# single-threaded Python stages run, so the compiles fill the core those stages leave idle.
#   scripts/build_variants.sh PYTHON READY_FILE [--skip-asan]
#   PYTHON: the interpreter `fwuav report` of the ASan build runs (the pinned venv's, with the
#   wheel installed); READY_FILE: the tests wait until it exists (test.sh touches it when the venv
#   is ready), so the compiles can start before the venv is built
set -euo pipefail
cd "$(dirname "$0")/.."
if (($# < 2)); then
  echo "usage: $0 PYTHON READY_FILE [--skip-asan]" >&2
  exit 2
fi
py=$1
ready=$2
skip_asan=0
[ "${3:-}" = --skip-asan ] && skip_asan=1
jobs=$(nproc)
stage() { printf '\n=== variants: %s (%s)\n' "$1" "$(date +%T)"; }

debug_build() {
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j"$jobs" --target fwuav
}
if [ "$skip_asan" != 1 ]; then
  stage "AddressSanitizer + UBSan build"
  cmake --preset asan -DFWUAV_REPORT_PYTHON="$py" >/dev/null
  cmake --build --preset asan -j"$jobs"
  # The Debug build compiles beside the tests: ctest leaves a core idle while its last, longest
  # tests run. Its output goes to its own log, printed after the tests'.
  stage "AddressSanitizer + UBSan tests, the Debug build of fwuav beside them"
  debug_build >build/variants-debug.log 2>&1 &
  debug_pid=$!
  while [ ! -e "$ready" ]; do sleep 2; done
  tests_ok=1
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --preset asan || tests_ok=0
  debug_ok=1
  wait "$debug_pid" || debug_ok=0
  echo "--- the Debug build (build/variants-debug.log):"
  cat build/variants-debug.log
  if [ "$tests_ok" != 1 ] || [ "$debug_ok" != 1 ]; then exit 1; fi
else
  stage "Debug build of fwuav"
  debug_build
fi
stage "done"
