"""Result numbers quoted in the prose of README.md and docs/results*.md, recomputed from the
committed data under docs/data/ with the experiment drivers' own functions: a number that no
longer matches its data fails here (regenerate the data or the sentence, never one alone)."""

from __future__ import annotations

import importlib.util
import json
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
    ("docs/results.md", "docs/data/quick", "docs/figures"),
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


def test_results_sections_are_the_committed_data(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every generated section of docs/results.md (experiments/quick_doc.py: §1's report, §2's
    training blocks, §3's tables, §5's) equals what the drivers write from docs/data/ now."""
    monkeypatch.chdir(REPO)  # the sections name their sources relative to the checkout
    parts = driver("quick_doc").sections(os.path.join("docs", "data"), os.path.join(REPO, "docs"))
    for name, body in parts.items():
        assert generated("docs/results.md", name) == body + "\n", name


def test_worlds_sections_are_the_committed_data(tmp_path: str) -> None:
    """Every generated section of docs/results-worlds.md (experiments/worlds_summary.py: the
    claims per world, the answer, the cost, each world's tables) equals what the driver writes
    from docs/data/worlds/ now (a world not committed yet: "Not yet run"), and each committed
    world's report.md is `fwuav report`'s of its data (checked by running it on a copy)."""
    data = os.path.join(REPO, "docs", "data", "worlds")
    ws = driver("worlds_summary")
    parts = ws.sections(data)
    for name, body in parts.items():
        assert generated("docs/results-worlds.md", name) == body + "\n", name
    for world in ws.WORLDS:
        rel = os.path.join("docs", "data", "worlds", world)
        if not ws.finished(os.path.join(REPO, rel)):
            continue
        copy = os.path.join(tmp_path, rel)
        shutil.copytree(os.path.join(REPO, rel), copy)
        rc = subprocess.run(  # the command of docs/results-worlds.md, from a checkout-like folder
            [
                sys.executable,
                "-m",
                "fwuav.report",
                rel,
                "--out",
                "docs/figures-worlds/" + world,
                "--report",
            ],
            capture_output=True,
            text=True,
            cwd=tmp_path,
        )
        assert rc.returncode == 0, rc.stderr
        with open(os.path.join(REPO, rel, "report.md"), encoding="utf-8") as f:
            assert open(os.path.join(copy, "report.md"), encoding="utf-8").read() == f.read()


def test_readme_python_learner_table() -> None:
    """README's "Learning from Python" table: experiments/python_dqn_summary.py of the committed
    JSON lines of examples/python/independent_dqn.py."""
    data = os.path.join(REPO, "docs", "data", "python-dqn")
    assert generated("README.md", "python-dqn") == driver("python_dqn_summary").summary(data)


DECIMAL = re.compile(r"(?<![\w.])[+-]?\d+\.\d+(?![\w.])")


def numbers(text: str) -> set[str]:
    """The decimal numbers of a text, signs dropped ("+0.034" and "0.034" are one)."""
    return {m.lstrip("+-") for m in DECIMAL.findall(text)}


def generated_blocks(path: str) -> str:
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        text = f.read()
    return "\n".join(
        m.group(1)
        for m in re.finditer(r"<!-- generated: [\w-]+ -->\n(.*?)<!-- end generated", text, re.S)
    )


# (document, paragraph openings, allowed): paragraphs of prose over generated sections, each of
# whose decimal numbers must appear in one of the document's generated sections, or in
# `allowed` (numbers of the paper or of the configuration, not of the data). A paragraph's
# opening is matched exactly, so one that disappears fails too.
READINGS = [
    (
        "docs/results.md",
        (
            "**In short.**",
            "**Headline.** Graded on paired per-trial differences",
            "**Reading.** On these 3 trials per U the ddqn reaches",
            "**Reading.** The paper's ε decay",
            "**Reading.** Mobile users barely change anything",
            "**Reading** (5 training seeds each; Δ paired per trial",
            "Cost grows like the link count",
            "No variant finds orbits more than",
            "**Headline.** ddqn-improved reaches",
            "**Reading.** The **difference reward carries the gain**",
            "With independent learners ddqn-improved",
        ),
        {"0.001"},  # the oracle-strength threshold (test_oracle_strength_table_and_its_reading)
    ),
    (
        "docs/results-marl.md",
        (
            "Qualitative (the numbers are the tables')",
            "**At 10× (U = 6 and 20",
            "- **Who wins.**",
            "- **No library algorithm beats ddqn-improved.**",
            "At U = 6, one training seed per variant",
            "**After the 10× runs at U = 6",
        ),
        set(),
    ),
]


@pytest.mark.parametrize("path, openings, allowed", READINGS)
def test_readings_quote_generated_numbers(
    path: str, openings: tuple[str, ...], allowed: set[str]
) -> None:
    """A number in a reading of a results document is one its generated tables show: a change
    of the data that moves a number fails here until the prose is rewritten."""
    tables = numbers(generated_blocks(path))
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        paragraphs = re.split(r"\n\s*\n", f.read())
    for opening in openings:
        found = [p for p in paragraphs if p.lstrip().startswith(opening)]
        assert len(found) == 1, opening
        missing = numbers(found[0]) - tables - allowed
        assert not missing, (opening, sorted(missing))


def test_results_section_1_says_which_edition_it_shows() -> None:
    """Until the quick sweep's files are complete under docs/data/quick/ (its sweep.csv is the
    last file the sweep writes), docs/results.md §1 says it shows the 2026-12-17 edition; once
    they are, §1 is generated from them (test_report_of_the_committed_data_is_current takes
    docs/results.md then) and says so no more."""
    complete = os.path.isfile(os.path.join(REPO, "docs", "data", "quick", "sweep.csv"))
    old = "**This section is the 2026-12-17 edition's**" in doc("docs/results.md")
    assert old != complete


def test_readme_paper_run_cost() -> None:
    """README's cost of the paper-protocol run: the training seconds per UAV and episode at
    U = 4..12 and the hours of the whole run, from docs/data/paper/uNN/timing.json."""
    import json

    per_uav, total = {}, 0.0
    for u in range(2, 21, 2):
        with open(os.path.join(REPO, "docs", "data", "paper", "u%02d" % u, "timing.json")) as f:
            t = json.load(f)
        per_uav[u] = t["train_s_per_episode"] / u
        total += t["train_s"] + t["eval_s"]
    mid = [per_uav[u] for u in range(4, 13, 2)]
    text = "%.2f–%.2f s per UAV and episode at U = 4..12" % (min(mid), max(mid))
    assert text == "0.30–0.33 s per UAV and episode at U = 4..12"
    readme = doc("README.md")
    assert text in readme
    assert "took %.1f h of training and evaluation in all" % (total / 3600) in readme


def test_readme_oracle_cost() -> None:
    """README's oracle cost per trial: the default search's wall seconds per job in
    docs/data/oracle-strength/times.txt over the job's trials (10, 4 at U = 20)."""
    times = driver("oracle_strength_summary").read_times(
        os.path.join(REPO, "docs", "data", "oracle-strength", "times.txt")
    )
    per_trial = {u: times[("default", u)] / (4 if u == 20 else 10) for u in (2, 10, 20)}
    text = "Costs one core %.1f s per trial at U = 2, %.1f s at U = 10 and %.0f s at U = 20" % (
        per_trial[2],
        per_trial[10],
        per_trial[20],
    )
    assert text == "Costs one core 0.5 s per trial at U = 2, 9.6 s at U = 10 and 50 s at U = 20"
    assert text in doc("README.md")


def test_readme_quick_sweep_cost() -> None:
    """README's cost of the quick sweep: the training and evaluation seconds of its jobs, summed
    from docs/data/quick/**/timing.json (the "all" row of docs/results.md §1's cost table)."""
    timings = driver("paper_summary").timings(os.path.join(REPO, "docs", "data", "quick"))
    train = sum(t["train_s"] for _, _, t in timings)
    evaluate = sum(t["eval_s"] for _, _, t in timings)
    text = "%d jobs took %.0f s of training and %.0f s of evaluation" % (
        len(timings),
        train,
        evaluate,
    )
    assert text in doc("README.md"), text


def test_readme_channel_model_speeds() -> None:
    """README's channel-model table (between its ``checked: channel-model-speeds`` markers) is
    section 4 of docs/data/bench/channel-models-zen3.txt: BM_EnvStepModel medians per commit
    (rows prefixed by it, a9144ae before and 036aac5 after), links/s in millions, the mean over
    the four rounds, and the ratio to the paper model (model 0) of the same commit; the
    sentence on the targets gives the after-ranges and UMi-AV power-mean's rounds; the paper
    kernel's old/new figures of the paragraph below it are section 1's BM_EnvStep rows."""
    import re
    from collections import defaultdict

    path = os.path.join(REPO, "docs", "data", "bench", "channel-models-zen3.txt")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    runs: dict[tuple[str, int, int], list[float]] = defaultdict(list)
    for c, m, los, v in re.findall(
        r"^(\w+) BM_EnvStepModel/model:(\d)/los:(\d)/uavs:20_median .*links_per_s=([\d.]+)M/s",
        text.split("# Section 4")[1],
        re.M,
    ):
        runs[(c, int(m), int(los))].append(float(v))
    assert len(runs) == 20 and all(len(v) == 4 for v in runs.values())
    rate = {k: sum(v) / len(v) for k, v in runs.items()}
    models = {0: "paper", 1: "al-hourani (urban)", 2: "3gpp-uma-av", 3: "3gpp-umi-av"}
    modes = {0: "db-mean", 1: "power-mean", 2: "sampled"}
    before, after = "a9144ae", "036aac5"
    rows = []
    for m, los in [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (3, 0), (3, 1), (1, 2), (2, 2), (3, 2)]:
        b, a = rate[(before, m, los)], rate[(after, m, los)]
        mode = "(every link LoS)" if m == 0 else modes[los]
        rows.append(
            "| %s | %s | %.1f M | %.2f | %.1f M | %.2f |"
            % (models[m], mode, b, b / rate[(before, 0, 0)], a, a / rate[(after, 0, 0)])
        )
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        raw = f.read()
    block = raw.split("<!-- checked: channel-model-speeds -->\n")[1].split("\n<!-- end")[0]
    assert block.splitlines()[2:] == rows
    readme = doc("README.md")
    ratio = {
        (m, los): rate[(after, m, los)] / rate[(after, 0, 0)]
        for m in (1, 2, 3)
        for los in (0, 1, 2)
    }
    met = [ratio[k] for k in [(1, 0), (1, 1), (2, 0), (2, 1), (3, 0), (3, 1)]]
    sampled = [ratio[(m, 2)] for m in (1, 2, 3)]
    # What the sentence says: sampled >= 1/8, all six mean models >= 1/2, UMi power-mean lowest.
    assert min(sampled) >= 1 / 8 and min(met) >= 1 / 2 and min(met) == ratio[(3, 1)]
    rounds = [
        a / p for a, p in zip(runs[(after, 3, 1)], runs[(after, 0, 0)], strict=True)
    ]  # the rounds in file order, each against its own paper row
    for phrase in (
        "(they run at %.3f–%.3f)" % (min(sampled), max(sampled)),
        "(%.3f–%.3f)" % (min(met), max(met)),
        "UMi-AV power-mean, ranged %.2f–%.2f over the rounds" % (min(rounds), max(rounds)),
        "(%.1f M against %.1f M links/s before, ≥ 0.95×)"
        % (rate[(after, 0, 0)], rate[(before, 0, 0)]),
    ):
        assert phrase in readme, phrase
    assert rate[(after, 0, 0)] >= 0.95 * rate[(before, 0, 0)]
    old = [float(v) for v in re.findall(r"^OLD .*links_per_s=([\d.]+)M/s", text, re.M)]
    new = [float(v) for v in re.findall(r"^NEW .*links_per_s=([\d.]+)M/s", text, re.M)]
    sentence = "%s M against %s M links/s (%.2f–%.2f×)" % (
        " / ".join("%.1f" % v for v in old),
        " / ".join("%.1f" % v for v in new),
        min(n / o for o, n in zip(old, new, strict=True)),
        max(n / o for o, n in zip(old, new, strict=True)),
    )
    assert sentence in readme, sentence
    oracle = re.findall(r"^ORACLE (\w+) user_s ([\d.]+)", text, re.M)
    slow = [float(t) for c, t in oracle if c == "2918e88"]
    fast = [float(t) for c, t in oracle if c != "2918e88"]
    cpu = "took %.1f and %.1f s of CPU with 2918e88 and %.1f and %.1f s with 303385f" % (
        *slow,
        *fast,
    )
    assert cpu in readme, cpu


def test_marl_env_share_numbers() -> None:
    """The env's shares in real training runs, in bench/torchrl_bench_results.md's table and
    docs/results-marl.md's sentence, are the committed jobs' timing.json values."""
    folder = os.path.join(REPO, "docs", "data", "bench", "marl-env-share")
    shares = {}
    for algo in ("mappo", "qmix"):
        with open(os.path.join(folder, "%s-u10-seed0-timing.json" % algo), encoding="utf-8") as f:
            t = json.load(f)
        assert abs(t["env_share"] - t["env_s"] / t["train_wall_s"]) < 1e-12
        shares[algo] = t
    bench = doc(os.path.join("bench", "torchrl_bench_results.md"))
    for name, algo in (("MAPPO", "mappo"), ("QMIX", "qmix")):
        t = shares[algo]
        row = "| %s | 10 | %.1f s | %.2f s | %.1f %% | %.0f |" % (
            name,
            t["train_wall_s"],
            t["env_s"],
            100 * t["env_share"],
            t["env_steps_per_s"],
        )
        assert row in bench, row
    marl = doc(os.path.join("docs", "results-marl.md"))
    sentence = '(bench/torchrl_bench_results.md, "In training runs"): %.1f %% and %.1f %%.' % (
        100 * shares["mappo"]["env_share"],
        100 * shares["qmix"]["env_share"],
    )
    assert sentence in marl, sentence
