# Sourced (not run) by scripts/marl_smoke.sh and scripts/rllib_smoke.sh: the part of an
# integration's smoke check that is the same for every library — the venv built from a
# constraints file (rebuilt only when that file changed: a stamp in the venv), torch 2.13.0+cpu
# installed first and alone (never a CUDA build), the fwuav wheel reinstalled every run, and
# stage lines with the seconds each stage took.
#   smoke_init NAME                  log lines start "NAME: "; the clock starts
#   smoke_wheel [WHEEL]              sets $wheel (default: the newest build/dist/fwuav-*.whl)
#   smoke_venv VENV CONSTRAINTS FN   sets $venv and $py; FN installs the library's packages
#                                    (with pip_q, constrained) when the venv is (re)built
#   stage NAME                       ends the current stage (its seconds), starts NAME; "done"
#                                    ends the last one and prints the total

smoke_init() {
  smoke_name=$1 smoke_start=$SECONDS smoke_current="" smoke_since=$SECONDS
  export PIP_DISABLE_PIP_VERSION_CHECK=1
}

log() { printf '%s: %s\n' "$smoke_name" "$*" >&2; }

stage() {
  if [ -n "$smoke_current" ]; then
    log "$smoke_current: $((SECONDS - smoke_since)) s (total $((SECONDS - smoke_start)) s)"
  fi
  smoke_current=$1 smoke_since=$SECONDS
  if [ "$1" = done ]; then log "done in $((SECONDS - smoke_start)) s"; else log "$1"; fi
}

# pip, quiet, without the warning every run prints about pip's own cache location.
pip_q() { "$venv/bin/python" -m pip --quiet "$@" 2> >(grep -v "^WARNING: Location '.*' is ignored" >&2); }

smoke_wheel() {
  wheel=${1:-$(ls -t build/dist/fwuav-*.whl 2>/dev/null | head -n 1 || true)}
  if [ -z "$wheel" ] || [ ! -f "$wheel" ]; then
    log "no fwuav wheel (give one, or build it: scripts/venv.sh builds build/dist/fwuav-*.whl)"
    exit 2
  fi
}

smoke_venv() {
  venv=$1 py=$1/bin/python
  local constraints=$2 install=$3
  local stamp want
  stamp=$venv/.$(basename "$constraints" .txt).sha256
  want=$(sha256sum "$constraints" | cut -d' ' -f1)
  if [ ! -x "$py" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    stage "installing $venv from $constraints"
    [ -x "$py" ] || python3 -m venv "$venv"
    # torch first and alone: 2.13.0+cpu, the wheel on this machine's disk (never a CUDA build).
    pip_q install -c "$constraints" "torch==2.13.0+cpu"
    "$install" "$constraints"
    echo "$want" >"$stamp"
  fi
  stage "installing $wheel"
  pip_q install --no-deps --force-reinstall "$wheel"
}
