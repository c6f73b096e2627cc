#!/usr/bin/env bash
# The paper path, end to end and shrunk to seconds: `scripts/reproduce.sh OUT --preset paper`
# with overrides (2 fleet sizes, T = 50, 21 training episodes so that the batch of 1000 is
# reached and trained on, 3 evaluation trials), then checks
#   1. the run is the paper preset apart from the overrides (minibatch 1000, U = 6's steps.csv),
#      sweep.csv has every strategy at every U, the report and the figures exist, every job
#      recorded its cost (timing.json);
#   2. a copy holding only the small files (as docs/data/paper/ keeps them: no checkpoints)
#      resumes as a finished sweep and writes the same sweep.csv;
#   3. a job whose outputs and checkpoint are lost restarts from the beginning and writes the
#      same bytes.
#   scripts/paper_path_check.sh [FWUAV_BIN]   (the binary reproduce.sh builds, by default)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/src/cli/fwuav}
work=$(mktemp -d "${TMPDIR:-/tmp}/fwuav-paper-path.XXXXXX")
trap 'rm -rf "$work"' EXIT
shrink=(--preset paper --uavs 2,6 --steps 50 --train-episodes 21 --eval-episodes 3)

bash scripts/reproduce.sh "$work/run" "${shrink[@]}" >"$work/reproduce.log" 2>&1 ||
  { tail -20 "$work/reproduce.log"; echo "paper path: reproduce.sh failed" >&2; exit 1; }

python3 - "$work/run" <<'EOF'
import csv, json, pathlib, sys
run = pathlib.Path(sys.argv[1])
top = json.loads((run / "config.json").read_text())
job = json.loads((run / "u06" / "config.json").read_text())
assert job["ddqn"]["batch_size"] == 1000, job["ddqn"]["batch_size"]  # the paper's minibatch
assert job["flight"]["steps"] == 50 and job["run"]["episodes"] == 21, job["run"]
rows = list(csv.DictReader(open(run / "sweep.csv")))
cells = {(r["uavs"], r["strategy"]): int(r["episodes"]) for r in rows}
strategies = {s for _, s in cells}
assert strategies == {"ddqn", "min-radius", "random-walk", "energy-saving", "hover"}, strategies
assert set(cells) == {(u, s) for u in ("2", "6") for s in strategies}, sorted(cells)
assert all(n == 3 for n in cells.values()), cells
for u in ("u02", "u06"):
    t = json.loads((run / u / "timing.json").read_text())
    assert t["train_episodes_run"] == 21 and t["train_s"] > 0 and t["cpu"], t
assert (run / "u06" / "steps.csv").stat().st_size > 0
assert (run / "report.md").stat().st_size > 0
assert len(list((run / "figures").glob("*.png"))) >= 5, list((run / "figures").iterdir())
print("paper path: run ok:", len(rows), "sweep.csv rows, minibatch", job["ddqn"]["batch_size"],
      "| top-level sweep keys:", sorted(top.get("sweep", {})))
EOF

# 2. Resume from the small files only, as experiments/sweep_sync.sh copies them into docs/data/.
small=$work/small
bash experiments/sweep_sync.sh "$work/run" "$small" 2>"$work/sync.log"
grep -q "2 finished jobs copied from .* (sweep complete)" "$work/sync.log"
test ! -e "$small/u02/checkpoint.safetensors"
"$bin" sweep "${shrink[@]}" --out "$small" >"$work/resume.log" 2>&1
grep -q "U=2 seed 0: already done" "$work/resume.log"
grep -q "U=6 seed 0: already done" "$work/resume.log"
cmp "$work/run/sweep.csv" "$small/sweep.csv"

# 3. A job that lost its checkpoint (and episodes.csv) starts afresh and writes the same bytes.
rm "$small"/u02/episodes.csv  # training.csv and config.json stay, as a half-done job leaves them
"$bin" sweep "${shrink[@]}" --out "$small" >"$work/restart.log" 2>&1
for f in u02/episodes.csv u02/training.csv sweep.csv; do cmp "$work/run/$f" "$small/$f"; done
echo "paper path: a copy without checkpoints resumes; a lost job restarts with the same bytes"
