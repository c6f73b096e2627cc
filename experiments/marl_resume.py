"""experiments/marl.py's interrupted jobs, resumed where they stopped, to the same numbers as an
uninterrupted run: a BenchMARL job's checkpoint (OUT/uNN/ALGO/seedK/resume.pt, every
``--checkpoint-every`` iterations and at the end of training) and the wall time of a job
trained in several attempts (BenchMARL jobs and the C++ controls).

A BenchMARL checkpoint holds what BenchMARL's own holds (the losses, so every network and
target network; the collector's policy, transforms and counters), the replay buffers' filled
parts with their writers and samplers (BenchMARL's would copy the whole preallocated storage, a
million frames), and what BenchMARL's leaves out: the optimisers' states, the random generators
(torch, numpy, Python) and the driver's own state (episodes logged, seconds so far). It is
written at an iteration's end, where every trial has just ended an episode (an iteration
collects whole episodes), so the resumed collector's first reset, on the episodes that follow
(FwuavEnv's ``episode`` option), hands out what the interrupted one's last reset did; and the
resumed job runs BenchMARL's loop without Experiment.run()'s reseeding. A job's training.csv
keeps the rows of the episodes before the checkpoint. marl_smoke.sh checks the whole: jobs
stopped part-way (FWUAV_MARL_STOP_AFTER_BATCHES, below) and resumed give byte-identical
training.csv and episodes.csv to uninterrupted ones.

Wall time of a job in several attempts: the sum, over the attempts, of the time up to each one's
last checkpoint (what the final weights come from); an attempt's work after its last checkpoint
is done again and not counted."""

from __future__ import annotations

import json
import os
import random
import time
from typing import Any

from marl_common import log
from marl_layout import read_json, write_json

RESUME_FILE = "resume.pt"  # in the job's folder; removed when the job is done
ATTEMPTS_FILE = "train-attempts.json"  # a C++ control's attempts (start times)
# A test hook (marl_smoke.sh): the process exits with STOP_STATUS, as if killed, once a job has
# collected this many batches in this attempt (after logging them, before learning from them).
STOP_ENV = "FWUAV_MARL_STOP_AFTER_BATCHES"
STOP_STATUS = 75


def stop_after_batches() -> int:
    """FWUAV_MARL_STOP_AFTER_BATCHES (0: unset)."""
    text = os.environ.get(STOP_ENV, "")
    return int(text) if text.strip() else 0


def stop_now(what: str) -> None:
    log("%s: stopped by %s (a test of resuming)" % (what, STOP_ENV))
    os._exit(STOP_STATUS)


def load_checkpoint(folder: str, job: dict[str, Any]) -> dict[str, Any] | None:
    """The job's checkpoint, or None (a job that starts afresh); RuntimeError if it was written
    by another job or other settings (`job`: what this one is)."""
    import torch

    path = os.path.join(folder, RESUME_FILE)
    if not os.path.isfile(path):
        return None
    doc: dict[str, Any] = torch.load(path, weights_only=False)
    written = doc["driver"].get("job")
    if json.dumps(written, sort_keys=True) != json.dumps(job, sort_keys=True):
        raise RuntimeError(
            "%s: written by another job or other settings (%s, not %s): remove it to start afresh"
            % (path, json.dumps(written, sort_keys=True), json.dumps(job, sort_keys=True))
        )
    return doc


def save_checkpoint(folder: str, experiment: Any, driver: dict[str, Any]) -> None:
    """Writes the job's checkpoint atomically (a kill while writing leaves the last one)."""
    import numpy as np
    import torch

    state = experiment.state_dict()  # without the buffers (exclude_buffer_from_checkpoint)
    buffers = {g: filled_part(b) for g, b in experiment.replay_buffers.items() if len(b)}
    doc = {
        "experiment": state,
        "buffers": buffers,
        "optimizers": {
            group: {name: opt.state_dict() for name, opt in opts.items()}
            for group, opts in experiment.optimizers.items()
        },
        "rng": {
            "torch": torch.get_rng_state(),
            "numpy": np.random.get_state(),
            "python": random.getstate(),
        },
        "driver": driver,
    }
    path = os.path.join(folder, RESUME_FILE)
    torch.save(doc, path + ".tmp")
    os.replace(path + ".tmp", path)


def filled_part(buffer: Any) -> dict[str, Any]:
    """A TorchRL replay buffer's filled part (its storage's first len entries, a copy: a view
    would save the whole preallocated storage), writer and sampler; a full one (an on-policy
    buffer: one batch) whole."""
    n = len(buffer.storage)
    if n >= buffer.storage.max_size:
        return {"whole": buffer.state_dict()}
    return {
        "data": buffer.storage.get(slice(0, n)).clone() if n else None,
        "len": n,
        "writer": buffer._writer.state_dict(),
        "sampler": buffer._sampler.state_dict(),
    }


def restore_filled_part(buffer: Any, part: dict[str, Any]) -> None:
    import torch

    if "whole" in part:
        buffer.load_state_dict(part["whole"])
        return
    if part["len"]:
        buffer.storage.set(torch.arange(part["len"]), part["data"])
    buffer._writer.load_state_dict(part["writer"])
    buffer._sampler.load_state_dict(part["sampler"])
    if len(buffer.storage) != part["len"]:
        raise RuntimeError("replay buffer restored with %d entries, not %d"
                           % (len(buffer.storage), part["len"]))  # fmt: skip


def restore_experiment(experiment: Any, doc: dict[str, Any]) -> None:
    """Loads a checkpoint into a freshly built Experiment (built as the interrupted one was,
    on the envs' next episodes); call it just before run(): it sets the random generators."""
    import numpy as np
    import torch

    experiment.load_state_dict(doc["experiment"])
    for group, part in doc["buffers"].items():
        restore_filled_part(experiment.replay_buffers[group], part)
    for group, opts in doc["optimizers"].items():
        for name, state in opts.items():
            experiment.optimizers[group][name].load_state_dict(state)
    torch.set_rng_state(doc["rng"]["torch"])
    np.random.set_state(doc["rng"]["numpy"])
    random.setstate(doc["rng"]["python"])


def episode_of(line: str) -> int | None:
    """The episode of a complete training.csv row, else None (the header, a cut line)."""
    if not line.endswith("\n"):
        return None
    head = line.split(",", 1)[0]
    return int(head) if head.isdigit() else None


def kept_training_rows(folder: str, episodes: int) -> str:
    """The rows of training.csv's episodes < `episodes` (those a checkpoint learnt from); the
    file is removed (a new TrainingLog writes its header, then these rows go back)."""
    path = os.path.join(folder, "training.csv")
    if not os.path.isfile(path):
        return ""
    with open(path, encoding="utf-8", newline="") as f:
        lines = f.readlines()
    os.remove(path)
    rows = []
    for line in lines:
        e = episode_of(line)
        if e is not None and e < episodes:
            rows.append(line)
    return "".join(rows)


def append_rows(path: str, rows: str) -> None:
    with open(path, "a", encoding="utf-8", newline="") as f:
        f.write(rows)


def remove_checkpoint(folder: str) -> None:
    path = os.path.join(folder, RESUME_FILE)
    if os.path.exists(path):
        os.remove(path)


def begin_attempt(folder: str, checkpoint: str) -> list[dict[str, Any]]:
    """A C++ control's attempts, this one appended (OUT/.../seedK/train-attempts.json): an
    earlier attempt counts the time from its start to `checkpoint`'s last write."""
    path = os.path.join(folder, ATTEMPTS_FILE)
    attempts: list[dict[str, Any]] = read_json(path)["attempts"] if os.path.isfile(path) else []
    if attempts and "counted_s" not in attempts[-1]:
        last = os.path.getmtime(checkpoint) if os.path.isfile(checkpoint) else 0.0
        attempts[-1]["counted_s"] = max(0.0, last - float(attempts[-1]["start"]))
    attempts.append({"start": time.time()})
    write_json(path, {"attempts": attempts})
    return attempts


def counted_seconds(attempts: list[dict[str, Any]], last_wall: float) -> float:
    """The training seconds of a job whose last attempt ran `last_wall` s to the end."""
    return sum(float(a["counted_s"]) for a in attempts[:-1]) + last_wall
