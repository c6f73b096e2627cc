#!/usr/bin/env bash
# The same configuration and seed give the same bytes in every build type: runs a small
# simulate (every heuristic, a random trial), a simulate of a scenario file, a short train +
# greedy evaluation, and simulates in the worlds beyond the paper (model.md §11) with each given
# binary, and compares episodes.csv, steps.csv and training.csv byte for byte against the first
# binary's.
#   scripts/build_identity_check.sh BIN_A BIN_B [BIN_C ...]
# Identity holds per CPU (-march=native); config.json records the CPU model and flags.
set -euo pipefail
if (($# < 2)); then
  echo "usage: $0 BIN_A BIN_B [BIN_C ...]" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/scenario.json" <<'JSON'
{"area_m": 1000.0,
 "users": [[100, 120], [180, 900], [450, 470], [520, 530], [800, 150], [830, 880], [60, 610]],
 "uavs": [{"center": [150, 300], "phase_rad": 0.3, "radius_m": 80, "height_m": 60},
          {"center": [700, 600], "phase_rad": 2.0}]}
JSON
quiet() {  # quiet COMMAND...: runs it, showing its stderr only if it fails
  "$@" >/dev/null 2>"$work/stderr" || { cat "$work/stderr" >&2; return 1; }
}
run() {  # run BIN DIR
  local bin=$1 dir=$2
  quiet "$bin" simulate --strategy all --uavs 4 --episodes 3 --steps 20 --seed 7 --threads 2 \
    --out "$dir/sim"
  quiet "$bin" simulate --strategy all --scenario "$work/scenario.json" --steps 30 --seed 3 \
    --out "$dir/scenario"
  quiet "$bin" train --uavs 3 --episodes 3 --steps 40 --seed 5 --threads 2 \
    --set ddqn.batch_size=32 --set ddqn.warmup_transitions=32 --out "$dir/train"
  quiet "$bin" evaluate --checkpoint "$dir/train" --episodes 2 --seed 9 --log-steps \
    --out "$dir/eval"
  # The channel models and users beyond the paper (model.md §11): Al-Hourani with hotspot users,
  # 3GPP UMa-AV with sampled LoS and shadowing (also flown by the trained fleet), UMi-AV's
  # power-mean law with the isotropic antenna.
  quiet "$bin" simulate --strategy all --uavs 4 --episodes 2 --steps 20 --seed 7 --threads 2 \
    --world urban-hotspots --out "$dir/urban-hotspots"
  quiet "$bin" simulate --strategy all --uavs 4 --episodes 2 --steps 20 --seed 7 --threads 2 \
    --world uma-av-sampled --out "$dir/uma-av-sampled"
  quiet "$bin" simulate --strategy all --uavs 4 --episodes 2 --steps 20 --seed 7 --threads 2 \
    --set channel.model=3gpp-umi-av --set channel.los=power-mean --set channel.antenna=isotropic \
    --out "$dir/umi"
  quiet "$bin" evaluate --checkpoint "$dir/train" --episodes 2 --seed 9 --world uma-av-sampled \
    --out "$dir/eval-sampled"
}
files=(sim/episodes.csv scenario/episodes.csv scenario/steps.csv train/training.csv
       eval/episodes.csv eval/steps.csv urban-hotspots/episodes.csv uma-av-sampled/episodes.csv
       umi/episodes.csv eval-sampled/episodes.csv)
i=0
for bin in "$@"; do
  run "$bin" "$work/$i"
  if ((i > 0)); then
    for f in "${files[@]}"; do
      if ! cmp -s "$work/0/$f" "$work/$i/$f"; then
        echo "build identity: $f differs between $1 and $bin" >&2
        diff <(head -3 "$work/0/$f") <(head -3 "$work/$i/$f") >&2 || true
        exit 1
      fi
    done
  fi
  i=$((i + 1))
done
echo "build identity: ${#files[@]} files byte-identical across $# builds ($*)"
