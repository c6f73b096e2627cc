"""Result numbers quoted in the prose of README.md and docs/results*.md, recomputed from the
committed data under docs/data/ with the experiment drivers' own functions: a number that no
longer matches its data fails here (regenerate the data or the sentence, never one alone)."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from types import ModuleType

import pytest
from exp_util import EXPERIMENTS, REPO

from fwuav.stats import mean_ci95

IMPROVED = os.path.join(REPO, "docs", "data", "improved", "eval")


def driver(name: str) -> ModuleType:
    """An experiments/ driver imported as a module (they are scripts, not a package; some
    import each other, as when run from their folder)."""
    if EXPERIMENTS not in sys.path:
        sys.path.insert(0, EXPERIMENTS)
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


# (document, data folder, figure folder): the documents whose report sections are generated.
GENERATED_DOCS = [
    ("docs/results-paper.md", "docs/data/paper", "docs/figures-paper"),
]


@pytest.mark.parametrize("doc_path, data, figures", GENERATED_DOCS)
def test_report_of_the_committed_data_is_current(
    doc_path: str, data: str, figures: str, tmp_path
) -> None:
    """`fwuav report` run anew on the committed data writes the committed report.md, and the
    document's generated sections are that report's: a change that moves a verdict or a number
    fails here until docs/ is regenerated (the commands are in each document)."""
    copy = tmp_path / data
    shutil.copytree(os.path.join(REPO, data), copy)
    rc = subprocess.run(  # from a folder like the checkout, with the same relative paths
        [sys.executable, "-m", "fwuav.report", data, "--out", figures, "--report"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert rc.returncode == 0, rc.stderr
    with open(os.path.join(REPO, data, "report.md"), encoding="utf-8") as f:
        committed = f.read()
    assert (copy / "report.md").read_text(encoding="utf-8") == committed
    paper_doc = driver("paper_doc")
    parts = paper_doc.report_sections(
        os.path.join(REPO, data, "report.md"),
        os.path.join(REPO, data),
        os.path.dirname(os.path.join(REPO, doc_path)),
    )
    for name, body in parts.items():
        assert generated(doc_path, name) == body + "\n", name


def paragraph(path: str, start: str) -> str:
    """The paragraph of a document that starts with ``start`` (single-spaced)."""
    text = doc(path)
    i = text.index(start)
    end = text.find(" ## ", i)
    return text[i : end if end >= 0 else len(text)]


# The numbers the paper document's reading quotes from its claims table (generated from the
# data: test_report_of_the_committed_data_is_current).
PAPER_READING = [
    "U = 12: vs energy-saving +0.006 ± 0.007 tied",
    "U = 20: vs energy-saving +0.000 ± 0.006 tied",
    "max +68.0 % ± 0.7 at U = 2",
    "drop 16.2 ± 0.7 points",
    "mean norm energy - 1 = -36.3 %",
    "mean norm throughput - 1 = -1.1 %",
    "U = 2: +0.533 ± 0.014 (good), U = 20: +0.518 ± 0.007 (good)",
    "decrease +0.015 ± 0.016",
    "from episode 100 of 500 (U = 10, rolling window 50 episodes), by +0.0001 there",
    "first ahead at episode 88; ahead in 99 % of the episodes",
]


def test_paper_reading_quotes_its_claims_table() -> None:
    claims = " ".join(generated("docs/results-paper.md", "claims").split())
    reading = paragraph("docs/results-paper.md", "Graded on paired per-trial differences")
    verdicts = {
        row.split(" | ")[0].strip("| "): row.rsplit(" | ", 2)[-1].strip(" |")
        for row in generated("docs/results-paper.md", "claims").splitlines()
        if row.startswith("| ") and not row.startswith("| #")
    }
    assert verdicts == {
        "1": "partly", "2": "yes", "3": "no", "4a": "yes", "4b": "yes", "5": "yes", "6": "no",
        "7": "yes",
    }  # fmt: skip
    assert "four of the seven claims of model.md §8 (2, 4, 5, 7), one in part (1), and not " \
        "claims 3 and 6" in reading  # fmt: skip
    for quoted in PAPER_READING:
        assert quoted in claims, quoted
        # The reading quotes the numbers (its words around them are its own).
        for number in re.findall(r"[+-]?\d+\.\d+(?: ± \d+\.\d+)?", quoted):
            assert number in reading, (quoted, number)


def test_fig2_sentence_matches_the_orbits() -> None:
    """docs/results-paper.md's Fig. 2 bullet: the ddqn's final heights in u06/steps.csv."""
    import csv

    with open(os.path.join(REPO, "docs", "data", "paper", "u06", "steps.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["strategy"] == "ddqn" and r["episode"] == "0"]
    last = max(int(r["t"]) for r in rows)
    heights = sorted(float(r["height_m"]) for r in rows if int(r["t"]) == last)
    assert heights == [20.0, 20.0, 25.0, 105.0, 165.0, 300.0]
    assert (
        "three of the six UAVs end at 20–25 m, one climbs to the 300 m ceiling and two stay at "
        "105 and 165 m"
    ) in doc("docs/results-paper.md")
