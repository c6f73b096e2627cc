"""experiments/marl.py's output folders and records: a job staged in a hidden folder and
moved into place with episodes.csv last (the mark of a finished job), config.json's
``run.marl`` record, JSON files written atomically, the CPU model and the library versions for
the records, and the sync step (the finished jobs' small files copied to --dest)."""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Mapping
from typing import Any

from marl_common import REPO, SMALL_FILES, VERSIONED, log
from marl_plan import Plan


def jsonable(value: Any) -> Any:
    """A setting as JSON: classes by their dotted names, containers recursively."""
    if isinstance(value, type):
        return "%s.%s" % (value.__module__, value.__qualname__)
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


def versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = ""
    out["python"] = sys.version.split()[0]
    try:
        commit = subprocess.run(
            ["git", "-C", REPO, "rev-parse", "HEAD"], capture_output=True, text=True, check=False
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=False,
        ).stdout.strip()
        out["commit"] = commit + ("-dirty" if dirty else "")
    except OSError:
        out["commit"] = ""
    return out


def write_json(path: str, doc: Mapping[str, Any]) -> None:
    from fwuav.csvio import write_text_atomically

    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    write_text_atomically(path, json.dumps(jsonable(doc), indent=2, sort_keys=True) + "\n")


def read_json(path: str) -> Any:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def finish(staging: str, folder: str, marl: Mapping[str, Any] | None = None) -> None:
    """Moves a run's config.json (with ``run.marl`` = `marl` added) and then its episodes.csv
    from `staging` into `folder` (episodes.csv last: it marks the job done)."""
    cfg_path = os.path.join(staging, "config.json")
    if marl is not None:
        doc = read_json(cfg_path)
        doc.setdefault("run", {})["marl"] = jsonable(marl)
        write_json(cfg_path, doc)
    os.replace(cfg_path, os.path.join(folder, "config.json"))
    for name in os.listdir(staging):
        if name != "episodes.csv":
            os.replace(os.path.join(staging, name), os.path.join(folder, name))
    os.replace(os.path.join(staging, "episodes.csv"), os.path.join(folder, "episodes.csv"))
    os.rmdir(staging)


def partial(folder: str) -> str:
    """The hidden staging folder beside `folder` (fwuav report's folder scan skips it)."""
    return os.path.join(os.path.dirname(folder), "." + os.path.basename(folder) + ".partial")


def fresh_folder(folder: str) -> None:
    """An unfinished job's folder emptied (an interrupted job starts afresh)."""
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)


def step_sync(plan: Plan) -> None:
    """Copies the small files (SMALL_FILES: no weights, logs or BenchMARL folders) of every
    finished job of OUT (a folder with episodes.csv, and a C++ learner's train/ below it) to
    --dest, in the same layout: what is committed, and what marl_summary.py and fwuav report
    read. Rerun it as jobs finish."""
    jobs = 0
    for root, dirs, files in os.walk(plan.out):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d != "smoke-sweep")
        rel = os.path.relpath(root, plan.out)
        finished = "episodes.csv" in files or (
            os.path.basename(root) == "train"
            and os.path.isfile(os.path.join(os.path.dirname(root), "episodes.csv"))
        )
        if not finished or rel == ".":
            continue
        os.makedirs(os.path.join(plan.dest, rel), exist_ok=True)
        for f in SMALL_FILES:
            if f in files:
                shutil.copy2(os.path.join(root, f), os.path.join(plan.dest, rel, f))
        jobs += "episodes.csv" in files
    log("sync: %d finished runs copied from %s to %s" % (jobs, plan.out, plan.dest))
