"""What a run folder holds: fwuav's known files at its top, its fleet folders (u02/, u04/, ...,
optionally with seed*/ and further learners' folders below), and its config.json. Needs only
the standard library."""

import glob
import os
import re
from typing import Any

from fwuav.csvio import read_json

KNOWN_FILES = ("training.csv", "episodes.csv", "steps.csv", "sweep.csv")


def _natural_key(s: str) -> list[Any]:
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


class Layout:
    """What a run folder contains: its own known files and its fleet subfolders."""

    def __init__(self, root: str) -> None:
        self.root = root
        self.top = {
            f: os.path.join(root, f)
            for f in KNOWN_FILES + ("config.json",)
            if os.path.isfile(os.path.join(root, f))
        }
        # Fleet subfolders u%02d -> list of leaf dirs (the folder itself or seed*/ below).
        self.fleets: dict[int, list[str]] = {}
        for d in sorted(glob.glob(os.path.join(root, "u[0-9]*"))):
            m = re.fullmatch(r"u(\d+)", os.path.basename(d))
            if not m or not os.path.isdir(d):
                continue
            leaves = set()
            for f in ("training.csv", "episodes.csv", "steps.csv"):
                for p in glob.glob(os.path.join(d, "**", f), recursive=True):
                    leaves.add(os.path.dirname(p))
            if leaves:
                self.fleets[int(m.group(1))] = sorted(leaves, key=_natural_key)

    def empty(self) -> bool:
        """True if the folder holds none of the known files, itself or in fleet folders."""
        return not any(f in self.top for f in KNOWN_FILES) and not self.fleets

    def leaves_with(self, fname: str, uavs: int | None = None) -> list[tuple[int, str]]:
        """(U, path) of every fleet leaf folder's ``fname`` (of fleet size ``uavs`` only)."""
        fl = self.fleets if uavs is None else {uavs: self.fleets.get(uavs, [])}
        out = []
        for u in sorted(fl):
            out += [
                (u, os.path.join(d, fname)) for d in fl[u] if os.path.isfile(os.path.join(d, fname))
            ]
        return out

    def config(self) -> tuple[str | None, Any]:
        """(path, parsed) of the folder's config.json, else the first fleet folder's."""
        if "config.json" in self.top:
            return self.top["config.json"], read_json(self.top["config.json"])
        for u in sorted(self.fleets):
            for d in self.fleets[u]:
                p = os.path.join(d, "config.json")
                if os.path.isfile(p):
                    return p, read_json(p)
        return None, None


def flatten(obj: Any, prefix: str = "") -> list[tuple[str, Any]]:
    """[(dotted key, leaf value)] of a parsed JSON value. A list of objects is flattened item by
    item, each under ``prefix[NAME]`` (its "name" member, else its index): a sweep's
    ``sweep.learners[ddqn-improved].ddqn.reward``; other lists are leaves."""
    out: list[tuple[str, Any]] = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out += flatten(v, "%s.%s" % (prefix, k) if prefix else str(k))
    elif isinstance(obj, list) and obj and all(isinstance(v, dict) for v in obj):
        for i, v in enumerate(obj):
            out += flatten(v, "%s[%s]" % (prefix, v.get("name", i)))
    else:
        out.append((prefix, obj))
    return out


def config_uavs(cfg: Any) -> int | None:
    """U from a config.json, if it holds a single integer 'uavs' (or 'U') anywhere."""
    if not isinstance(cfg, dict):
        return None
    for key, val in flatten(cfg):
        leaf = key.split(".")[-1]
        if (
            leaf in ("uavs", "U", "num_uavs", "n_uavs")
            and isinstance(val, int)
            and not isinstance(val, bool)
        ):
            return val
    return None


def rel(path: str, root: str) -> str:
    """``path`` relative to ``root`` where possible."""
    try:
        return os.path.relpath(path, root)
    except ValueError:
        return path
