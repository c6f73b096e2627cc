"""Per-trial rows of episodes.csv files: which trial a row is on, the check that every strategy
of a fleet size is on the same trials, and pairing two strategies trial by trial.

A trial is one evaluation episode of a fleet size U under one evaluation seed and world
(``trial_key``): a learner's rows pair with a heuristic's or an oracle's on the same trial, in
the same file or in another (a sweep evaluates a second learner in uNN/NAME/, the oracles in
uNN/ or a folder of their own). Every paired comparison of the report and of the experiment
drivers goes through ``TrialTable.pairs``.
"""

import functools
import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from fwuav.csvio import read_json
from fwuav.errors import InputError
from fwuav.report.columns import METRICS, TRIAL_COLS, read_csv
from fwuav.stats import MeanCi, finite_mean_ci95
from fwuav.strategies import BASELINE, ORACLE, is_oracle, learners, order_strategies

Trial = tuple[Any, ...]  # trial_key(file) + (U, episode)
Pair = tuple[float, float]  # (value of a, value of b) on one trial


@functools.cache
def config_defaults() -> dict[str, Any]:
    """Every configuration key at its default, by section (the extension's own defaults)."""
    from fwuav import _core  # the report's other modules need only numpy

    defaults: dict[str, Any] = json.loads(_core.load_config(None, "paper", []).to_json())
    return defaults


def with_default_keys(cfg: dict[str, Any]) -> dict[str, Any]:
    """``cfg`` with the keys its sections lack at their defaults: a record written before a key
    existed ran with its default (a new key's default keeps the old behaviour), so it names the
    same trials as a record that has the key at that value (as `fwuav sweep` reads an older
    sweep's config.json when it resumes)."""
    out = dict(cfg)
    for section, members in config_defaults().items():
        have = out.get(section)
        if isinstance(have, dict) and isinstance(members, dict):
            out[section] = {**members, **have}
    return out


def trial_key(path: str) -> tuple[Any, ...]:
    """What names the trials of an episodes.csv: the evaluation seed, the scenario and the
    trial-shaping config of the config.json beside it (all but the learner's, the oracle
    search's and the sweep's settings, which shape no trial once the evaluation seed is known),
    the same for a sweep job of each learner, whose evaluation seeds agree, and for a `fwuav
    simulate` of the oracles with the evaluation's seed; else the file itself (pairing within
    it only)."""
    cfg_path = os.path.join(os.path.dirname(path), "config.json")
    cfg = read_json(cfg_path) if os.path.isfile(cfg_path) else None
    if isinstance(cfg, dict):
        got = cfg.get("run")
        run: dict[str, Any] = got if isinstance(got, dict) else {}
        seed = run.get("eval_seed", cfg.get("seed"))
        if seed is not None:
            world = {
                k: v
                for k, v in with_default_keys(cfg).items()
                if k not in ("run", "ddqn", "oracle", "sweep", "command", "seed", "version")
            }
            return (
                "seed",
                str(seed),
                str(run.get("scenario", "")),
                json.dumps(world, sort_keys=True),
            )
    return ("file", os.path.abspath(path))


class TrialTable:
    """The rows of episodes.csv ``files``, per file and strategy, each on its trial, with the
    ``metrics`` columns (floats)."""

    def __init__(
        self, files: Sequence[str], metrics: Sequence[str] = ("ee_bits_per_j", *METRICS)
    ) -> None:
        self.files = list(files)
        self.metrics = tuple(metrics)
        # rows[file][strategy] = [(trial, {metric: value})], in file order
        self.rows: dict[str, dict[str, list[tuple[Trial, dict[str, float]]]]] = {}
        # (strategy, trial) -> its values; a trial in several files: the last file's
        self._on_trial: dict[tuple[str, Trial], dict[str, float]] = {}
        for p in self.files:
            key = trial_key(p)
            t = read_csv(p, ["episode", "strategy", "uavs", *self.metrics])
            per = self.rows.setdefault(p, {})
            for i in range(len(t["strategy"])):
                u, e = t["uavs"][i], t["episode"][i]
                if not (np.isfinite(u) and np.isfinite(e)):
                    continue
                trial = key + (int(u), int(e))
                values = {m: float(t[m][i]) for m in self.metrics}
                per.setdefault(t["strategy"][i], []).append((trial, values))
                self._on_trial[(t["strategy"][i], trial)] = values

    def strategies(self) -> list[str]:
        """The strategies in the files, in table order."""
        return order_strategies(s for per in self.rows.values() for s in per)

    def value(self, strategy: str, trial: Trial, metric: str) -> float | None:
        """``strategy``'s ``metric`` on ``trial``, None if it has no row there."""
        got = self._on_trial.get((strategy, trial))
        return None if got is None else got[metric]

    def pairs(
        self, a: str, b: str, metric: str = "norm_ee", *, require: bool = False
    ) -> dict[int, dict[str, list[Pair]]]:
        """{U: {file: [(a's value, b's value) per trial]}}: each of ``a``'s rows, file by file
        and in file order, with ``b``'s row on the same trial (from any file). A file groups
        the rows of one trained policy (a sweep's uNN/seedK/, a learner's evaluation), so a
        statistic over training seeds takes each file's mean first. ``a``'s rows whose trial
        ``b`` has no row on are left out (the oracles run on the first K trials only), or with
        ``require`` raise InputError naming the file and the trial. Fleet sizes and files
        without a pair are absent."""
        out: dict[int, dict[str, list[Pair]]] = {}
        for p, per in self.rows.items():
            for trial, values in per.get(a, []):
                other = self.value(b, trial, metric)
                if other is None:
                    if require:
                        raise InputError(
                            "%s: trial (episode %d) at U = %d has a '%s' row but no '%s' row"
                            % (p, trial[-1], trial[-2], a, b)
                        )
                    continue
                out.setdefault(trial[-2], {}).setdefault(p, []).append((values[metric], other))
        return {u: out[u] for u in sorted(out)}


def pooled(per_file: dict[str, list[Pair]]) -> list[Pair]:
    """The pairs of every file, in file order (a CI over trials, not over seeds)."""
    return [x for pairs in per_file.values() for x in pairs]


def ratios(pairs: Sequence[Pair]) -> list[float]:
    """a / b per pair, for the pairs with b > 0."""
    return [x / y for x, y in pairs if y > 0]


def oracle_ratios(files: Sequence[str], reference: str = ORACLE) -> dict[str, dict[int, MeanCi]]:
    """{learner: {U: MeanCi}} of EE_learner / EE_reference per trial (pooled over the files),
    for every learner in the files that has a trial in common with ``reference``."""
    table = TrialTable(files, ["ee_bits_per_j"])
    out: dict[str, dict[int, MeanCi]] = {}
    for s in learners(table.strategies()):
        per_u = table.pairs(s, reference, "ee_bits_per_j")
        got = {u: ratios(pooled(f)) for u, f in per_u.items()}
        got = {u: r for u, r in got.items() if r}
        if got:
            out[s] = {u: finite_mean_ci95(r) for u, r in got.items()}
    return out


def check_trials(files: Sequence[str]) -> None:
    """Every strategy's rows of a fleet size on the same trials, or InputError naming the file,
    the strategy and the trial.

    A trial is (episode, users) of a fleet size U, over all `files` (a sweep's seeds number
    their episodes alike; their trials are told apart by their users). The reference is
    min-radius (every CLI evaluation has it), else the strategy with the most trials. Each
    other strategy's trials must be the reference's: none outside them (rows flown with
    another evaluation seed or configuration) and, but for the oracles (which run on the
    first K trials only), none missing."""
    # trials[U][strategy] = {(episode, users): file of its first row}
    trials: dict[int, dict[str, dict[tuple[int, int], str]]] = {}
    for p in files:
        t = read_csv(p, TRIAL_COLS)
        for i in range(len(t["strategy"])):
            u, e, n = t["uavs"][i], t["episode"][i], t["users"][i]
            if not (np.isfinite(u) and np.isfinite(e) and np.isfinite(n)):
                continue
            per = trials.setdefault(int(u), {}).setdefault(t["strategy"][i], {})
            per.setdefault((int(e), int(n)), p)
    for u in sorted(trials):
        per_s = trials[u]
        if len(per_s) < 2:
            continue
        ordered = order_strategies(per_s)
        ref = BASELINE if BASELINE in per_s else max(ordered, key=lambda s: len(per_s[s]))
        ref_trials = per_s[ref]
        for s in ordered:
            if s == ref:
                continue
            extra = sorted(k for k in per_s[s] if k not in ref_trials)
            if extra:
                e, n = extra[0]
                raise InputError(
                    "%s: strategy '%s', trial (episode %d, users %d) at U = %d is not a trial "
                    "of %s's at U = %d (flown with another seed or configuration?)"
                    % (per_s[s][extra[0]], s, e, n, u, ref, u)
                )
            missing = sorted(k for k in ref_trials if k not in per_s[s])
            if missing and not is_oracle(s):
                e, n = missing[0]
                raise InputError(
                    "%s: strategy '%s' has no row for trial (episode %d, users %d) at U = %d, "
                    "which %s has (in %s)"
                    % (min(per_s[s].values()), s, e, n, u, ref, ref_trials[missing[0]])
                )
