#!/usr/bin/env bash
# Installs the Debian 12 packages fwuav's C++ core needs to build, test, fuzz and benchmark.
# Python and its packages come from the package index into a venv (scripts/venv.sh), except the
# interpreter's venv module itself. Idempotent: only missing packages are installed. Needs root
# (or sudo).
set -euo pipefail
pkgs=(
  build-essential cmake ninja-build pkg-config
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev librandom123-dev
  libopenblas-dev libopenmpi-dev openmpi-bin
  python3-dev clang-format clang-tidy
  clang libclang-rt-14-dev libomp-14-dev
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# A python3 without venv (Debian's, before python3-venv): add it.
python3 -c 'import ensurepip, venv' 2>/dev/null || missing+=(python3-venv)
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
