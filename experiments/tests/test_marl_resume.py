"""experiments/marl_resume.py's bookkeeping of an interrupted job, on hand-made files: the
training.csv rows a checkpoint keeps (a cut last line and the episodes after the checkpoint
dropped) and the training seconds of a job trained in several attempts. (The checkpoint itself,
stopped and resumed jobs giving an uninterrupted job's files, is scripts/marl_smoke.sh's stage:
it needs the MARL venv.)"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest
from exp_util import EXPERIMENTS

if EXPERIMENTS not in sys.path:
    sys.path.insert(0, EXPERIMENTS)

import marl_resume  # noqa: E402

HEADER = "episode,epsilon,strategy,ee_bits_per_j\n"


def test_kept_rows_are_the_episodes_before_the_checkpoint(tmp_path: Path) -> None:
    folder = str(tmp_path)
    path = os.path.join(folder, "training.csv")
    rows = [
        "0,nan,mappo,5\n",
        "0,nan,min-radius,4\n",
        "1,nan,mappo,6\n",
        "1,nan,min-radius,4\n",
        "2,nan,mappo,7\n",  # episode 2: after a checkpoint at 2 episodes, dropped
        "3,nan,mappo,7",  # cut by the kill (no newline): dropped
    ]
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(HEADER + "".join(rows))
    kept = marl_resume.kept_training_rows(folder, 2)
    assert kept == "".join(rows[:4])
    assert not os.path.exists(path)  # a new TrainingLog writes the header, then these
    assert marl_resume.kept_training_rows(folder, 2) == ""  # no file: nothing kept


def test_episode_of_a_row() -> None:
    assert marl_resume.episode_of("12,nan,mappo,1\n") == 12
    assert marl_resume.episode_of(HEADER) is None
    assert marl_resume.episode_of("12,nan,map") is None  # a cut line


def test_attempts_count_up_to_each_ones_last_checkpoint(tmp_path: Path) -> None:
    folder = str(tmp_path)
    ckpt = os.path.join(folder, "checkpoint.safetensors")
    first = marl_resume.begin_attempt(folder, ckpt)
    assert len(first) == 1 and "counted_s" not in first[0]
    # The first attempt started at t0 and last wrote its checkpoint 100 s later, then died.
    t0 = first[0]["start"]
    with open(ckpt, "w") as f:
        f.write("weights")
    os.utime(ckpt, (t0 + 100.0, t0 + 100.0))
    second = marl_resume.begin_attempt(folder, ckpt)
    assert len(second) == 2
    assert abs(second[0]["counted_s"] - 100.0) < 1e-6
    # The second ran 50 s to the end: 100 + 50 = 150 s of training.
    assert abs(marl_resume.counted_seconds(second, 50.0) - 150.0) < 1e-6
    with open(os.path.join(folder, marl_resume.ATTEMPTS_FILE), encoding="utf-8") as f:
        assert len(json.load(f)["attempts"]) == 2
    # An attempt that died before its first checkpoint (the checkpoint older than its start)
    # counts 0 s.
    os.utime(ckpt, (t0 - 10.0, t0 - 10.0))
    third = marl_resume.begin_attempt(folder, ckpt)
    assert third[1]["counted_s"] == 0.0
    assert abs(marl_resume.counted_seconds(third, 20.0) - 120.0) < 1e-6  # 100 + 0 + 20


def test_stop_hook_reads_its_variable(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(marl_resume.STOP_ENV, "3")
    assert marl_resume.stop_after_batches() == 3
    monkeypatch.delenv(marl_resume.STOP_ENV)
    assert marl_resume.stop_after_batches() == 0
