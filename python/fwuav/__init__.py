"""fwuav: fixed-wing UAV cellular access points, as PettingZoo environments over the C++ core.

Factories (all take ``uavs``, ``steps``, ``config`` (a TOML path or a configuration object),
``preset`` ("quick", "paper"), ``overrides`` ({"channel.bandwidth_hz": 10e6}) and ``scenario``
(a scenario file); the PettingZoo ones also ``render_mode`` and ``max_cycles``):

- :func:`aec_env` (also :func:`env`): the paper's turn-based protocol (``AECEnv``),
- :func:`parallel_env`: simultaneous moves (``ParallelEnv``),
- :class:`VectorEnv`: N trials stepped in C++ threads with batched NumPy arrays,
- :func:`load_policy` and the heuristics in :mod:`fwuav.policies` (the policy interface:
  ``act(agent, observation) -> int``, optionally ``start``),
- :func:`evaluate`: a policy flown on the trials of ``fwuav evaluate``, its rows (and
  OUT/episodes.csv) as the CLI writes them; :class:`TrainingLog`: a Python learner's
  training.csv. ``fwuav report`` draws both beside the C++ runs.

The environments need the compiled extension ``fwuav._core`` (``pip install .`` builds it);
importing ``fwuav`` alone does not.

The pure-Python modules (none needs the extension; the report's modules below its command
line need numpy, its figures matplotlib):

  stats      the 95 % confidence interval (Student t, as src/experiments/stats.cc)
  errors     InputError and the warning/error lines of the command-line tools
  csvio      CSV/JSON reading with validation, the CSV headers (standard library only)
  strategies strategy names and their order in figures and tables
  report     the ``fwuav report`` / ``fwuav plot`` pipeline, one job per module (see its
             docstring): ``python3 -m fwuav.report DIR [--out OUTDIR] [--report]``;
             ``fwuav.report.trials`` pairs two strategies trial by trial
"""

from __future__ import annotations

from typing import Any

try:
    from ._version import __version__
except ImportError:  # a source checkout without a build
    __version__ = "0+unknown"

_LAZY = {
    "aec_env": ("aec", "FwuavAECEnv"),
    "env": ("aec", "FwuavAECEnv"),
    "raw_env": ("aec", "FwuavAECEnv"),
    "parallel_env": ("parallel", "FwuavParallelEnv"),
    "VectorEnv": ("vector", "VectorEnv"),
    "load_policy": ("policies", "load_policy"),
    "HeuristicPolicy": ("policies", "HeuristicPolicy"),
    "CheckpointPolicy": ("policies", "CheckpointPolicy"),
    "evaluate": ("evaluation", "evaluate"),
    "PolicyError": ("evaluation", "PolicyError"),
    "TrainingLog": ("training_log", "TrainingLog"),
}

_SUBMODULES = ("_core", "aec", "parallel", "vector", "policies", "render", "evaluation")

__all__ = ["__version__", *sorted(_LAZY)]


def __getattr__(name: str) -> Any:
    """Loads the environment modules (and the extension) on first use."""
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(f".{module}", __name__), attr)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'fwuav' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_LAZY) + list(_SUBMODULES))
