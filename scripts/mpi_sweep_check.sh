#!/usr/bin/env bash
# A tiny fleet sweep on 1 and on 2 MPI ranks must write the same sweep.csv, byte for byte
# (issue 4), in the paper's world and in the sampled world uma-av-sampled (issue 23). Configures
# and builds the `mpi` CMake preset (build/mpi, FWUAV_WITH_MPI=ON), runs
#   mpirun -np 1 fwuav sweep ...   and   mpirun -np 2 fwuav sweep ...
# (default threads: 2 per job on 1 rank of a 2-core node, 1 on each of 2 ranks, so thread
# independence is checked too) and compares the two sweep.csv files (and every episodes.csv)
# with cmp. Exit 0: identical; non-zero otherwise.
# Environment: FWUAV_MPI_BIN (a prebuilt MPI fwuav: skip the build), FWUAV_MPI_OUT (work folder,
# default a fresh temporary one, removed on success).
set -euo pipefail

cd "$(dirname "$0")/.."
bin="${FWUAV_MPI_BIN:-}"
if [[ -z "$bin" ]]; then
  cmake --preset mpi -DFWUAV_BUILD_BENCH=OFF > /dev/null
  cmake --build build/mpi --target fwuav -j "$(nproc)"
  bin=build/mpi/src/cli/fwuav
fi
command -v mpirun > /dev/null || { echo "mpi_sweep_check: mpirun not found (apt-get install openmpi-bin)" >&2; exit 1; }

work="${FWUAV_MPI_OUT:-$(mktemp -d "${TMPDIR:-/tmp}/fwuav-mpi-check.XXXXXX")}"
mkdir -p "$work"
mpirun_args=(--oversubscribe)
[[ "$(id -u)" == 0 ]] && mpirun_args+=(--allow-run-as-root)
sweep_args=(sweep --uavs 2,3 --train-episodes 3 --eval-episodes 4 --steps 20 --seed 5
            --set ddqn.batch_size=16 --set ddqn.warmup_transitions=16
            --set ddqn.replay_capacity=100)

# The paper's world, and a sampled one (channel.los = sampled: the LoS states and shadowing are
# drawn from the trial's channel seed and the UAV's cell, so ranks must not change them either).
for world in paper uma-av-sampled; do
  for np in 1 2; do
    d=$work/$world-np$np
    rm -rf "$d"
    echo "mpi_sweep_check: mpirun -np $np $bin ${sweep_args[*]} --world $world --out $d"
    mpirun "${mpirun_args[@]}" -np "$np" "$bin" "${sweep_args[@]}" --world "$world" --out "$d" > "$d.log" 2>&1 \
      || { cat "$d.log" >&2; echo "mpi_sweep_check: the $np-rank sweep ($world) failed" >&2; exit 1; }
  done
  # The 2-rank run must really have used 2 ranks.
  grep -q '"ranks": 2' "$work/$world-np2/config.json" \
    || { echo "mpi_sweep_check: $bin did not run on 2 ranks (built without FWUAV_WITH_MPI?)" >&2; exit 1; }
  if ! cmp "$work/$world-np1/sweep.csv" "$work/$world-np2/sweep.csv"; then
    echo "mpi_sweep_check: FAILED, sweep.csv ($world) differs between 1 and 2 ranks (see $work)" >&2
    diff "$work/$world-np1/sweep.csv" "$work/$world-np2/sweep.csv" >&2 || true
    exit 1
  fi
  for u in u02 u03; do cmp "$work/$world-np1/$u/episodes.csv" "$work/$world-np2/$u/episodes.csv"; done
  echo "mpi_sweep_check: OK ($world), 1-rank and 2-rank sweep.csv are identical ($(wc -l < "$work/$world-np1/sweep.csv") lines)"
done
# The two worlds must differ (the world reached the sweep).
! cmp -s "$work/paper-np1/sweep.csv" "$work/uma-av-sampled-np1/sweep.csv" \
  || { echo "mpi_sweep_check: FAILED, the sampled world's sweep.csv equals the paper's" >&2; exit 1; }
[[ -z "${FWUAV_MPI_OUT:-}" ]] && rm -rf "$work"
exit 0
