#!/usr/bin/env bash
# Builds fwuav and runs every test: the source gates (clang-format, ruff, mypy, the layer order,
# the extension's stubs), unit, property and end-to-end tests (ctest, release build with -Werror),
# the Python tests in the pinned venv against the installed wheel, PettingZoo's and Gymnasium's
# suites against their newest releases, the MARL libraries' smoke runs (TorchRL, BenchMARL,
# Stable-Baselines3, in a venv of their own; RLlib, in another: ray pins its own gymnasium),
# short fuzzing runs, the 2-rank MPI sweep check, the paper
# path shrunk to seconds, the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (-O1, the sanitizers' usual level: it compiles in 60 % of -O2's time; the test sources at -O0),
# and the check that Debug, Release, ASan and the wheel's build write the same bytes. The ASan
# and Debug builds run in the background beside the later stages (scripts/build_variants.sh).
# Installs what is missing first: Debian packages (scripts/install-deps.sh), then the venv
# (scripts/venv.sh: requirements/constraints.txt plus the wheel of this checkout).
#   FWUAV_SKIP_ASAN=1  skip the sanitizer build      FWUAV_FUZZ_SECONDS=N  per fuzz target (10)
#   FWUAV_VENV=DIR     the pinned venv (.venv)       FWUAV_SKIP_NEWEST=1   skip the newest stage
#   FWUAV_SKIP_MARL=1  skip the MARL libraries' smoke stage (scripts/marl_smoke.sh)
#   FWUAV_SKIP_RLLIB=1 skip the RLlib smoke stage (scripts/rllib_smoke.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { printf '\n=== %s (%s)\n' "$1" "$(date +%T)"; }
jobs=$(nproc)
venv=${FWUAV_VENV:-.venv}
py=$venv/bin/python

stage "dependencies: Debian packages"
bash scripts/install-deps.sh
# The ASan and Debug builds (and the ASan tests) run beside everything from here on, at the lowest
# CPU priority: the stages below leave a core idle much of the time (pip, pytest, the MARL smoke),
# and the lane's compiles fill it. Its tests wait for the venv. Its log is printed when it ends.
stage "variants: ASan + UBSan build and tests, Debug build (background, nice 19)"
variants_log=build/variants.log
venv_ready=build/variants.venv-ready
mkdir -p build
rm -f "$venv_ready"
skip=()
if [ "${FWUAV_SKIP_ASAN:-0}" = 1 ]; then skip=(--skip-asan); fi
# setsid gives the lane a session, so that the trap below can end its whole tree; a session is also
# a scheduling group of its own under sched_autogroup (where nice alone would not lower its share),
# so the lane lowers its group's priority first.
setsid bash -c 'echo 19 >/proc/self/autogroup 2>/dev/null; exec nice -n 19 "$@"' lane \
  bash scripts/build_variants.sh "$PWD/$py" "$venv_ready" "${skip[@]}" >"$variants_log" 2>&1 &
variants_pid=$!
# A failing stage must not leave the lane compiling after the exit.
trap 'kill -- -"$variants_pid" 2>/dev/null || true; kill $(jobs -p) 2>/dev/null || true' EXIT
echo "log: $variants_log"

stage "the pinned venv with this checkout's wheel"
bash scripts/venv.sh "$venv" >/dev/null
touch "$venv_ready"
# reproduce.sh (the paper path stage) installs this wheel again instead of building another.
export FWUAV_WHEEL=$(ls "$PWD"/build/dist/fwuav-*.whl)
"$py" -c 'import fwuav, numpy, gymnasium, pettingzoo, torch; print("venv:", fwuav.__version__,
  "numpy", numpy.__version__, "gymnasium", gymnasium.__version__, "pettingzoo",
  pettingzoo.__version__, "torch", torch.__version__)'

# The newest-releases suites and the MARL libraries' smoke runs spend much of their time in pip
# (the index, unpacking wheels): they run beside the release build and its tests, and their log is
# printed when they are waited for.
python_extras() {
if [ "${FWUAV_SKIP_NEWEST:-0}" != 1 ]; then
  stage "newest: PettingZoo and Gymnasium suites against the index's newest releases"
  newest=${venv}-newest
  [ -x "$newest/bin/python" ] || python3 -m venv "$newest"
  "$newest/bin/python" -m pip install --quiet --upgrade \
    pettingzoo gymnasium numpy matplotlib pytest 2> >(grep -v "^WARNING: Location '.*' is ignored" >&2)
  "$newest/bin/python" -m pip install --quiet --no-deps --force-reinstall build/dist/fwuav-*.whl
  "$newest/bin/python" -c 'import gymnasium, pettingzoo, numpy; print("newest: gymnasium",
    gymnasium.__version__, "pettingzoo", pettingzoo.__version__, "numpy", numpy.__version__)'
  # Its own temporary folder: pytest runs beside it (the release tests' CLI runs, the main suite).
  "$newest/bin/python" -m pytest -q --basetemp="$PWD/build/pytest-newest" \
    tests/python/test_pettingzoo_suites.py tests/python/test_vector.py tests/python/test_envs.py
fi

if [ "${FWUAV_SKIP_MARL:-0}" != 1 ]; then
  stage "MARL libraries: TorchRL env, BenchMARL MAPPO/IPPO/QMIX, SB3 PPO (smoke, own venv)"
  PYTEST_ADDOPTS="--basetemp=$PWD/build/pytest-marl" bash scripts/marl_smoke.sh "$FWUAV_WHEEL"
fi

if [ "${FWUAV_SKIP_RLLIB:-0}" != 1 ]; then
  stage "RLlib: shared-parameter PPO through its PettingZoo wrapper (smoke, own venv)"
  PYTEST_ADDOPTS="--basetemp=$PWD/build/pytest-rllib" bash scripts/rllib_smoke.sh "$FWUAV_WHEEL"
fi
}
stage "newest releases, MARL libraries, RLlib (beside the release build; log build/extras.log)"
python_extras >build/extras.log 2>&1 &
extras_pid=$!

stage "source gates: clang-format, ruff, mypy, layer order, extension stubs"
clang-format --dry-run --Werror $(find src bench fuzz -name '*.cc' -o -name '*.h' | sort)
pydirs=(python tests/python examples/python bench scripts experiments)
"$venv/bin/ruff" check "${pydirs[@]}"
"$venv/bin/ruff" format --check "${pydirs[@]}"
"$venv/bin/mypy"
"$py" scripts/check_layers.py
bash scripts/check_stubs.sh "$venv"

stage "release build"
cmake --preset release -DFWUAV_WERROR=ON -DFWUAV_REPORT_PYTHON="$PWD/$py" >/dev/null
cmake --build --preset release -j"$jobs"

stage "tests (release)"
ctest --preset release

stage "Python: pytest in the pinned venv (PettingZoo suites, CLI agreement, report, statistics)"
"$py" -m pytest -q tests/python experiments/tests

stage "newest releases and MARL libraries: waiting"
extras_ok=1
wait "$extras_pid" || extras_ok=0
cat build/extras.log
if [ "$extras_ok" != 1 ]; then
  echo "test.sh: the newest-releases, MARL or RLlib stage failed (log above: build/extras.log)" >&2
  exit 1
fi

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

stage "variants: waiting for the background lane"
if ! wait "$variants_pid"; then
  cat "$variants_log"
  echo "test.sh: the ASan/Debug lane failed (log above: $variants_log)" >&2
  exit 1
fi
trap - EXIT
cat "$variants_log"

stage "Debug = Release = ASan = wheel: the same bytes from every build"
builds=(build/release/src/cli/fwuav build/debug/src/cli/fwuav "$venv/bin/fwuav")
if [ "${FWUAV_SKIP_ASAN:-0}" != 1 ]; then builds+=(build/asan/src/cli/fwuav); fi
ASAN_OPTIONS=detect_leaks=1 scripts/build_identity_check.sh "${builds[@]}"

stage "all tests passed"
