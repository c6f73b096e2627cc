#!/usr/bin/env bash
# Builds the libFuzzer harnesses (if needed) and runs each for SECONDS_EACH seconds on a copy of
# its seed corpus in a temporary directory (the committed fuzz/corpus/ never grows).
#
#   fuzz/run_fuzzers.sh SECONDS_EACH [TARGET...]     TARGET: config scenario checkpoint (default all)
#
# Before fuzzing, a few generated regression inputs too large for the corpus (deeply nested
# JSON) are replayed once through each harness.
#
# Prints, per target: executions, executions/s, corpus size, exit status. Exits non-zero if any
# target crashed, leaked, timed out (-timeout=5), went over -rss_limit_mb=2048, or failed to build.
# Crash / leak / timeout inputs are copied to $FUZZ_ARTIFACTS (default BUILD_DIR/artifacts).
#
# Environment:
#   BUILD_DIR                  build directory (default build/fuzz); configured with clang if new
#   FUZZ_ARTIFACTS             where failing inputs and logs are kept
#   FWUAV_FUZZ_KNOWN_ISSUES=1  tolerate the findings already reported and not yet fixed (see the
#                              harnesses), and skip the regression inputs
set -euo pipefail

usage() {
  echo "usage: $0 SECONDS_EACH [config|scenario|checkpoint ...]" >&2
  exit 2
}
[[ $# -ge 1 && $1 =~ ^[0-9]+$ && $1 -gt 0 ]] || usage
SECONDS_EACH=$1
shift
ALL_TARGETS=(config scenario checkpoint)
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=("${ALL_TARGETS[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL_TARGETS[*]} " == *" $t "* ]] || usage
done

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build/fuzz}
FUZZ_ARTIFACTS=${FUZZ_ARTIFACTS:-$BUILD_DIR/artifacts}

WORK=$(mktemp -d "${TMPDIR:-/tmp}/fwuav-fuzz.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

# --- build -------------------------------------------------------------------------------
# -O1 with line tables only: the sanitizers' usual optimisation level, symbolised stack traces,
# and about half the compile time of -O2 -g (the fuzzers are rebuilt in every CI run).
if [[ ! -f $BUILD_DIR/build.ninja ]] || ! grep -q '^FWUAV_BUILD_FUZZERS:BOOL=ON' "$BUILD_DIR/CMakeCache.txt"; then
  echo "== configuring $BUILD_DIR (clang)"
  if ! CC=${FUZZ_CC:-clang} CXX=${FUZZ_CXX:-clang++} cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    -DFWUAV_BUILD_FUZZERS=ON -DFWUAV_BUILD_TESTS=OFF \
    -DFWUAV_BUILD_BENCH=OFF -DFWUAV_NATIVE=OFF >"$WORK/configure.log" 2>&1; then
    tail -n 40 "$WORK/configure.log" >&2
    echo "fuzz: configure failed" >&2
    exit 1
  fi
fi

echo "== building fuzzers in $BUILD_DIR"
targets=()
for t in "${TARGETS[@]}"; do targets+=("${t}_fuzzer"); done
if ! cmake --build "$BUILD_DIR" --target "${targets[@]}" >"$WORK/build.log" 2>&1; then
  tail -n 40 "$WORK/build.log" >&2
  echo "fuzz: build failed" >&2
  exit 1
fi
tail -n 1 "$WORK/build.log"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
tolerate=${FWUAV_FUZZ_KNOWN_ISSUES:-0}

failures=0
keep_failure() {  # target log
  local target=$1 log=$2
  mkdir -p "$FUZZ_ARTIFACTS/$target"
  cp "$log" "$FUZZ_ARTIFACTS/$target/"
  find "$WORK/$target/artifacts" -type f -exec cp {} "$FUZZ_ARTIFACTS/$target/" \; 2>/dev/null || true
  echo "   --- last lines of the log (all of it and the inputs in $FUZZ_ARTIFACTS/$target/):"
  grep -a -E 'FINDING|ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -n 8 | sed 's/^/   /'
}

# --- regression inputs (too big to commit): deeply nested JSON ---------------------------
nest() {  # depth -> "[[[...]]]"
  local open close
  open=$(printf '%*s' "$1" '' | tr ' ' '[')
  close=$(printf '%*s' "$1" '' | tr ' ' ']')
  printf '%s%s' "$open" "$close"
}
make_regressions() {  # target dir
  local target=$1 dir=$2 deep
  mkdir -p "$dir"
  deep=$(nest 100000)
  case $target in
    scenario)
      printf '{"area_m": 10, "users": [%s], "uavs": []}' "$deep" >"$dir/deep_user.json"
      printf '{"area_m": 10, "users": [[1, 1]], "uavs": [%s]}' "$deep" >"$dir/deep_uav.json" ;;
    config)
      printf '{"flight": %s}' "$deep" >"$dir/deep_section.json"
      printf '{"flight": {"steps": %s}}' "$deep" >"$dir/deep_value.json" ;;
    checkpoint)
      local header
      header=$(printf '{"__metadata__": {"k": %s}}' "$deep")
      # 8-byte little-endian header length, then the header.
      local i
      for i in 0 1 2 3 4 5 6 7; do
        # shellcheck disable=SC2059
        printf "\\$(printf '%03o' $(((${#header} >> (8 * i)) & 255)))"
      done >"$dir/deep_metadata.safetensors"
      printf '%s' "$header" >>"$dir/deep_metadata.safetensors" ;;
  esac
}

printf '\n%-11s %-12s %12s %10s %8s  %s\n' TARGET PHASE EXECUTIONS EXEC/S CORPUS STATUS
for t in "${TARGETS[@]}"; do
  bin=$BUILD_DIR/fuzz/${t}_fuzzer
  mkdir -p "$WORK/$t/artifacts"

  if [[ $tolerate == 1 ]]; then
    printf '%-11s %-12s %12s %10s %8s  %s\n' "$t" regressions - - - "skipped (FWUAV_FUZZ_KNOWN_ISSUES=1)"
  else
    make_regressions "$t" "$WORK/$t/regressions"
    log=$WORK/$t/regressions.log
    set +e
    "$bin" -timeout=5 -rss_limit_mb=2048 -artifact_prefix="$WORK/$t/artifacts/" \
      "$WORK/$t/regressions"/* >"$log" 2>&1
    rc=$?
    set -e
    n=$(find "$WORK/$t/regressions" -type f | wc -l)
    if [[ $rc -eq 0 ]]; then status=ok; else status="FAILED (exit $rc)"; failures=$((failures + 1)); fi
    printf '%-11s %-12s %12s %10s %8s  %s\n' "$t" regressions "$n" - - "$status"
    [[ $rc -eq 0 ]] || keep_failure "$t" "$log"
  fi

  cp -r "$ROOT/fuzz/corpus/$t" "$WORK/$t/corpus"
  log=$WORK/$t/fuzz.log
  set +e
  "$bin" -max_total_time="$SECONDS_EACH" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$WORK/$t/artifacts/" "$WORK/$t/corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  corpus=$(find "$WORK/$t/corpus" -type f | wc -l)
  if [[ $rc -eq 0 ]]; then status=ok; else status="FAILED (exit $rc)"; failures=$((failures + 1)); fi
  printf '%-11s %-12s %12s %10s %8s  %s\n' "$t" "fuzz ${SECONDS_EACH}s" "${execs:-?}" "${rate:-?}" "$corpus" "$status"
  [[ $rc -eq 0 ]] || keep_failure "$t" "$log"
done

if [[ $failures -gt 0 ]]; then
  echo "fuzz: $failures failure(s); inputs and logs in $FUZZ_ARTIFACTS" >&2
  exit 1
fi
echo "fuzz: all targets ok"
