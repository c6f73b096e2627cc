#!/usr/bin/env bash
# The main job: a quick reproduction of the paper's results on the default configuration.
# Installs missing Debian packages, builds, runs the `quick` sweep (train + evaluate every fleet
# size, every strategy), then writes the figures and the report.
#   scripts/reproduce.sh [OUT_DIR] [extra sweep options, e.g. --preset paper]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/quick}
shift || true
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
bin=build/release/src/cli/fwuav
start=$(date +%s)
"$bin" sweep --preset quick --out "$out" "$@"
"$bin" report "$out"
echo "reproduction finished in $(( $(date +%s) - start )) s"
echo "figures: $out/figures/   report: $out/report.md   table: $out/sweep.csv"
