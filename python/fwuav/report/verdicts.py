"""How the claims check grades a claim (model.md §8): the statistical rules, in one place.

- **Paired per trial.** Two strategies are compared on the trials both flew (the same
  evaluation seed, world, U and episode; ``TrialTable.pairs``), through the per-trial
  differences a − b: their mean, its Student-t 95 % CI (``fwuav.stats.mean_ci95``, as in the
  rest of the project) and the two-sided one-sample t-test of mean 0 (``paired_test``).
- **Over seeds when several.** When a is a learner and its rows at a U come from two or more
  files (training seeds: a sweep's uNN/seedK/), each file's mean difference over its trials is
  taken first and the test is over those per-seed means (n = seeds): the uncertainty of a
  learner is mostly its training seed's. With one file the test is over its trials and the
  result is marked "one trained policy" (its CI is over trials, not over training seeds).
  Comparisons whose a is a heuristic pool the trials of all files: heuristics have no
  training randomness. A seed whose mean difference has the other sign than the mean over
  seeds is reported as a ranking flip.
- **Holm over fleet sizes.** Per-U verdicts are Holm-corrected over the fleet sizes of the
  claim (family-wise 5 %; ``holm``, ``grade_per_u``), the same way in every claim graded per U
  (1, 5, 9). A claim that needs a fixed small set of tests all to pass (3, 6) uses each at
  95 %: an intersection-union test needs no correction.
- **Verdicts.** At one U: yes if the adjusted p <= 0.05 and the mean is in the claimed
  direction, no if it is significant the other way, else tied (the data cannot tell the two
  apart at 95 %). A claim "at every U" (``combine``): yes if every U is yes, partly if some are,
  with none yes: no if some U is no, else tied.
- **Differences of means over different trials** (one strategy at two fleet sizes: claims 3
  and 6) are not paired: Welch's CI (``fwuav.stats.welch_diff_ci95``) over the per-trial
  values, or over the per-seed means of a learner with several seeds (``welch_between``).

scipy (the report extra) gives the t distribution; it is imported when a p-value is first
computed, so importing this module needs only numpy.
"""

import importlib
import math
from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

from fwuav.report.trials import TrialTable
from fwuav.stats import DiffCi, mean_ci95, sample_mean, student_t975, welch_diff_ci95
from fwuav.strategies import is_learner

ALPHA = 0.05  # the family-wise error rate of a claim, and the level of each test of 3 and 6

# The paragraph below the report's claims table (markdown.py): how the verdicts are graded.
GRADING_NOTE = (
    "How the verdicts are graded (fwuav.report.verdicts): a comparison of two strategies is "
    "paired per trial (the same evaluation seed, world, U and episode): the mean of the "
    "per-trial differences with its Student-t 95 % CI and a two-sided t-test. A learner with "
    "several training seeds at a U is tested over the seeds (each seed's mean difference over "
    "its trials, n = seeds; a seed whose difference has the other sign is a ranking flip); "
    "with one trained policy over its trials. The per-U verdicts of claims 1, 5 and 9 are "
    "Holm-corrected over the fleet sizes of the claim (family-wise 5 %); claims 3 and 6 need "
    "a fixed few tests all to pass and use each at 95 % (an intersection-union test). "
    '"tied": the difference is not significant at that level, so the data cannot tell the '
    "two apart; a claim at every U is yes if every U is yes, partly if some are, else no if "
    "some U is no, else tied."
)


class Paired(NamedTuple):
    """The one-sample test of mean 0 of paired differences: their mean, the half-width of its
    Student-t 95 % CI, their number and the two-sided p-value."""

    mean: float
    ci95: float
    n: int
    p: float

    @property
    def t(self) -> float:
        """The t statistic mean / (s / sqrt(n)); +-inf for a zero spread around a non-zero
        mean, nan for n < 2 or a zero spread around 0."""
        if self.n < 2 or not math.isfinite(self.mean):
            return math.nan
        if self.ci95 == 0.0:
            return math.nan if self.mean == 0.0 else math.copysign(math.inf, self.mean)
        return self.mean * student_t975(self.n - 1) / self.ci95


def _t_sf(t: float, dof: int) -> float:
    """P(T > t) for Student's t with ``dof`` degrees of freedom (scipy)."""
    try:
        # import_module: scipy ships no type information (its t is Any to mypy either way).
        stats = importlib.import_module("scipy.stats")
    except ImportError as exc:
        raise ImportError(
            "the claims check needs scipy (%s); install it with pip install 'fwuav[report]'" % exc
        ) from exc
    return float(stats.t.sf(t, dof))


def paired_test(diffs: Sequence[float]) -> Paired:
    """Mean, 95 % CI half-width (``mean_ci95``), n and two-sided p-value of the one-sample
    t-test of mean 0 of the finite ``diffs``: p = 2 P(T_{n-1} > |t|), t = mean / (s / sqrt(n)).
    p = 1 for n < 2 or all differences 0; p = 0 for a zero spread around a non-zero mean."""
    x = [float(v) for v in diffs if math.isfinite(float(v))]
    m, ci, n = mean_ci95(x)
    if n < 2:
        return Paired(m, ci, n, 1.0)
    ss = sum((v - m) ** 2 for v in x)
    if ss == 0.0:
        return Paired(m, ci, n, 1.0 if m == 0.0 else 0.0)
    t = m / math.sqrt(ss / (n - 1) / n)
    return Paired(m, ci, n, min(1.0, 2.0 * _t_sf(abs(t), n - 1)))


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values, in input order: with the m p-values sorted
    ascending, adj_(i) = max_{j <= i} min(1, (m - j + 1) p_(j))."""
    m = len(pvalues)
    order = sorted(range(m), key=lambda k: pvalues[k])
    out = [0.0] * m
    running = 0.0
    for j, k in enumerate(order):  # j = 0 .. m-1: the factor m - j
        running = max(running, min(1.0, (m - j) * pvalues[k]))
        out[k] = running
    return out


def verdict(paired: Paired, adjusted_p: float, direction: int = 1) -> str:
    """ "yes" if ``adjusted_p`` <= 0.05 and the mean is in the claimed ``direction`` (+1: > 0,
    -1: < 0), "no" if significant the other way, else "tied"."""
    if adjusted_p <= ALPHA and math.isfinite(paired.mean) and paired.mean != 0.0:
        return "yes" if paired.mean * direction > 0 else "no"
    return "tied"


def combine(per_u: Mapping[int, str]) -> str:
    """The verdict of a claim at every U from its per-U verdicts: "yes" if every U is yes,
    "partly" if some but not all are, with none yes "no" if some U is no, else "tied"; "n/a"
    without fleet sizes."""
    v = list(per_u.values())
    if not v:
        return "n/a"
    if all(x == "yes" for x in v):
        return "yes"
    if "yes" in v:
        return "partly"
    return "no" if "no" in v else "tied"


class Graded(NamedTuple):
    """One U of a claim graded per U: its test, the Holm-adjusted p-value and the verdict."""

    test: Paired
    p_holm: float
    verdict: str


def grade_per_u(tests: Mapping[int, Paired], direction: int = 1) -> dict[int, Graded]:
    """{U: Graded} of a claim graded per U: Holm over its fleet sizes, then ``verdict``."""
    us = sorted(tests)
    adjusted = holm([tests[u].p for u in us])
    out = {}
    for u, a in zip(us, adjusted, strict=True):
        out[u] = Graded(tests[u], a, verdict(tests[u], a, direction))
    return out


# What a test is over: "seeds" (per-seed means of a learner, n = seeds), "one policy" (one
# trained policy of a learner, n = its trials) or "trials" (a heuristic's trials of all files).
OVER_SEEDS, ONE_POLICY, OVER_TRIALS = "seeds", "one policy", "trials"


class Compared(NamedTuple):
    """A paired comparison at one U: the test of the differences, what it is over
    (OVER_SEEDS, ONE_POLICY, OVER_TRIALS), each seed's mean difference (over seeds only) and
    whether some seed's mean has the other sign than the mean over seeds."""

    test: Paired
    over: str
    seed_means: tuple[float, ...]
    flip: bool


def _sign(x: float) -> int:
    return (x > 0) - (x < 0)


def compare(
    table: TrialTable,
    a: str,
    b: str,
    metric: str = "norm_ee",
    *,
    over_seeds: bool | None = None,
    diff: Callable[[float, float], float] | None = None,
) -> dict[int, Compared]:
    """{U: Compared} of ``diff(a's value, b's value)`` per trial (default a − b; a non-finite
    result drops the trial), paired by ``table.pairs(a, b, metric)``.

    Over seeds (``over_seeds``; by default when a is a learner): at a U where a's rows come
    from two or more files (training seeds), each file's mean difference first, then the test
    over those means; with one file, over its trials (ONE_POLICY). Otherwise the trials of all
    files pooled (OVER_TRIALS). Fleet sizes without a finite difference are absent."""
    f = diff if diff is not None else (lambda x, y: x - y)
    seeds = is_learner(a) if over_seeds is None else over_seeds
    out: dict[int, Compared] = {}
    for u, per_file in table.pairs(a, b, metric).items():
        per = [
            [d for d in (f(x, y) for x, y in pairs) if math.isfinite(d)]
            for pairs in per_file.values()
        ]
        per = [d for d in per if d]
        if not per:
            continue
        if seeds and len(per) >= 2:
            means = tuple(sample_mean(d) for d in per)
            test = paired_test(means)
            flip = any(_sign(m) != _sign(test.mean) for m in means)
            out[u] = Compared(test, OVER_SEEDS, means, flip)
        else:
            pooled = [d for ds in per for d in ds]
            out[u] = Compared(paired_test(pooled), ONE_POLICY if seeds else OVER_TRIALS, (), False)
    return out


def samples(table: TrialTable, strategy: str, u: int, metric: str = "norm_ee") -> list[list[float]]:
    """``strategy``'s finite values of ``metric`` at U, one list per file that has any."""
    out = []
    for per in table.rows.values():
        got = [
            v[metric]
            for trial, v in per.get(strategy, [])
            if trial[-2] == u and math.isfinite(v[metric])
        ]
        if got:
            out.append(got)
    return out


def welch_between(
    table: TrialTable, strategy: str, u0: int, u1: int, metric: str = "norm_ee", scale: float = 1.0
) -> tuple[DiffCi, str] | None:
    """scale × (mean at U = u0 − mean at U = u1) of ``strategy`` with its Welch 95 % CI (the
    two fleet sizes fly different trials: not paired), and what it is over: a learner's
    per-seed means when both fleet sizes have two or more files (OVER_SEEDS), else the trials
    (ONE_POLICY for a learner, OVER_TRIALS for a heuristic). None with fewer than 2 values on
    a side."""
    s0, s1 = samples(table, strategy, u0, metric), samples(table, strategy, u1, metric)
    if is_learner(strategy) and len(s0) >= 2 and len(s1) >= 2:
        x0 = [scale * sample_mean(v) for v in s0]
        x1 = [scale * sample_mean(v) for v in s1]
        over = OVER_SEEDS
    else:
        x0 = [scale * v for vs in s0 for v in vs]
        x1 = [scale * v for vs in s1 for v in vs]
        over = ONE_POLICY if is_learner(strategy) else OVER_TRIALS
    if len(x0) < 2 or len(x1) < 2:
        return None
    return welch_diff_ci95(x0, x1), over


def basis(results: Sequence[Compared]) -> str:
    """What the tests of a claim are over, as text: "one trained policy; CI over trials",
    "over N training seeds; CI over seeds", "trials pooled", or those that occur, joined."""
    parts = []
    kinds = [r.over for r in results]
    if ONE_POLICY in kinds:
        parts.append("one trained policy; CI over trials")
    seeds = sorted({len(r.seed_means) for r in results if r.over == OVER_SEEDS})
    if seeds:
        parts.append("over %s training seeds; CI over seeds" % "/".join(map(str, seeds)))
    if OVER_TRIALS in kinds:
        parts.append("trials pooled")
    return "; ".join(parts)
