"""Result numbers quoted in the prose of README.md and docs/results*.md, recomputed from the
committed data under docs/data/ with the experiment drivers' own functions: a number that no
longer matches its data fails here (regenerate the data or the sentence, never one alone)."""

from __future__ import annotations

import importlib.util
import os
import sys
from types import ModuleType

from exp_util import EXPERIMENTS, REPO

from fwuav.stats import mean_ci95

IMPROVED = os.path.join(REPO, "docs", "data", "improved", "eval")


def driver(name: str) -> ModuleType:
    """An experiments/ driver imported as a module (they are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(EXPERIMENTS, name + ".py"))
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def doc(path: str) -> str:
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        return " ".join(f.read().split())  # sentences wrap: compare with single spaces


def share_range(ratios: dict[int, dict[int, float]]) -> str:
    """ "LO–HI" of the per-U means over seeds, in % with one decimal (as improved_summary)."""
    means = [100 * mean_ci95(list(per_seed.values())).mean for per_seed in ratios.values()]
    return "%.1f–%.1f" % (min(means), max(means))


def test_improved_learner_shares_of_oracle_transit() -> None:
    """README and docs/results.md §5: both learners' % of oracle-transit over U = 2..20, the
    mean over the 5 training seeds per U (docs/data/improved/eval)."""
    ratios, _, _ = driver("improved_summary").learner_ratios(IMPROVED)
    assert sorted(ratios["improved"]) == list(range(2, 21, 2))
    improved, ddqn = share_range(ratios["improved"]), share_range(ratios["quick"])
    assert (improved, ddqn) == ("96.9–98.1", "87.8–95.5")  # summary.md's table, by eye
    readme = doc("README.md")
    assert (
        f"**{improved} % of oracle-transit's EE at every U = 2..20** (the paper's ddqn: {ddqn} %)"
        in readme
    )


def test_improved_learner_cost_ratio() -> None:
    """README and docs/results.md §5: improved's training wall time per episode over the ddqn's,
    the range over every (U, threads) of cost.txt."""
    summary = driver("improved_summary")
    cost = summary.cost_seconds(IMPROVED)
    ratios = [
        cost[("improved", u, t)] / cost[("quick", u, t)] for (v, u, t) in cost if v == "quick"
    ]
    text = "%.2f–%.2f ×" % (min(ratios), max(ratios))
    assert text == "0.95–1.23 ×"
    assert f"for {text} the ddqn's wall time per training episode" in doc("README.md")
    assert f"costs {text} the paper's ddqn per training" in doc("docs/results.md")


def generated(path: str, name: str) -> str:
    """The text between a document's generated markers NAME."""
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        text = f.read()
    start = "<!-- generated: %s -->\n" % name
    return text[text.index(start) + len(start) : text.index("<!-- end generated: %s -->" % name)]


def test_oracle_strength_table_and_its_reading() -> None:
    """docs/results.md §3: the oracle-strength table is summary.md's of the committed data, and
    the prose's "no variant ... more than 0.001 % better on average, at most one trial of a fleet
    size improves" holds for it."""
    data = os.path.join(REPO, "docs", "data", "oracle-strength")
    table = driver("oracle_strength_summary").summary(data)
    assert generated("docs/results.md", "oracle-strength") == table
    rows = [line.split(" | ") for line in table.splitlines()[2:]]
    gains = [float(r[3].split(" %")[0]) for r in rows]
    improved = [int(r[4]) for r in rows]
    assert max(gains) <= 0.001 and max(improved) == 1
    text = doc("docs/results.md")
    assert "No variant finds orbits more than 0.001 % better on average" in text
