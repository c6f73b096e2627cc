"""Paper Figs. 2-6 (model.md §8) as PNG (200 dpi) and PDF, 3.5 in wide, serif fonts.

  fig2_orbits      3D orbits of 6 UAVs over one episode (ddqn) from steps.csv
  fig3_training    normalised EE per training episode (U = 10 or nearest)
  fig4_ee, fig5_throughput, fig6_energy
                   normalised EE / throughput / energy vs fleet size, mean +- 95 % CI
  fig7_transit     mean orbit radius and height against t per strategy, from steps.csv

Needs numpy and matplotlib (Agg backend). Each figure is written to a temporary file and
renamed, so that no half-written figure is left behind.
"""

import math
import os
from collections.abc import Sequence
from typing import Any

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from fwuav.report.columns import METRIC_LABEL  # noqa: E402
from fwuav.report.flights import Tracks, Transit  # noqa: E402
from fwuav.report.sweep import SweepStats  # noqa: E402
from fwuav.report.training import Training  # noqa: E402
from fwuav.strategies import (  # noqa: E402
    BASELINE,
    LEARNED,
    ORACLES,
    STRATEGY_ORDER,
    seen_strategies,
)

Style = dict[str, Any]

STYLE: dict[str, Style] = {
    "ddqn": dict(
        color="#d62728", marker="o", ls="-", lw=1.6, ms=4.5, mfc=None, label="DDQN (ours)", z=10
    ),
    "ddqn-improved": dict(
        color="#e08a00", marker="P", ls="-", lw=1.6, ms=4.5, mfc=None, label="DDQN, improved", z=9
    ),
    "min-radius": dict(
        color="#000000", marker="s", ls="--", lw=1.0, ms=3.8, mfc="white", label="Min-radius", z=5
    ),
    "hover": dict(
        color="#707070",
        marker="^",
        ls=":",
        lw=1.1,
        ms=4.2,
        mfc="white",
        label="Hovering quad.",
        z=4,
    ),
    "random-walk": dict(
        color="#1f5fbf", marker="v", ls="-.", lw=1.0, ms=4.2, mfc="white", label="Random walk", z=6
    ),
    "energy-saving": dict(
        color="#2a9d3a",
        marker="D",
        ls=(0, (5, 1.5, 1, 1.5, 1, 1.5)),
        lw=1.0,
        ms=3.5,
        mfc="white",
        label="Energy-saving",
        z=7,
    ),
    "oracle": dict(
        color="#7b3fa0", marker="*", ls=(0, (1, 1)), lw=1.0, ms=5.5, mfc=None, label="Oracle", z=8
    ),
    "oracle-transit": dict(
        color="#c04f9a",
        marker="s",
        ls=(0, (3, 1)),
        lw=1.0,
        ms=3.5,
        mfc="white",
        label="Oracle, from r_min",
        z=8,
    ),
}
_BUILTIN_STYLES = frozenset(STYLE)
# Strategies without a style of their own (a user's learners): extra k gets colour k mod 5,
# marker k mod 6 and, from the sixth on, a dashed then dotted line, so no two of the first 30
# share colour and marker, and the first five differ in colour.
_EXTRA_COLORS = ["#8c564b", "#17becf", "#bcbd22", "#e377c2", "#00796b"]
_EXTRA_MARKERS = ["X", "h", "p", "<", ">", "d"]
_EXTRA_LINES: list[str | tuple[int, tuple[int, int]]] = ["-", (0, (4, 1)), (0, (1, 1))]

FIG_W, FIG_H = 3.5, 2.6  # inches
FONT_PT = 8
DPI = 200


_EXTRA_INDEX: dict[str, int] = {}  # each extra strategy's k, kept once given


def style_for(strategy: str) -> Style:
    """Line style of a strategy; names without one get the next extra colour and marker: the
    extras seen so far and not yet styled take the next free k in sorted order, so a name keeps
    its look from figure to figure and no two names share a k."""
    if strategy in STYLE:
        return STYLE[strategy]
    for name in sorted(
        s
        for s in seen_strategies() | {strategy}
        if s not in _BUILTIN_STYLES and s not in _EXTRA_INDEX
    ):
        _EXTRA_INDEX[name] = len(_EXTRA_INDEX)
    k = _EXTRA_INDEX[strategy]
    st = dict(
        color=_EXTRA_COLORS[k % len(_EXTRA_COLORS)],
        marker=_EXTRA_MARKERS[k % len(_EXTRA_MARKERS)],
        ls=_EXTRA_LINES[k // len(_EXTRA_COLORS) % len(_EXTRA_LINES)],
        lw=1.0,
        ms=4.0,
        mfc="white",
        label=strategy,
        z=3,
    )
    STYLE[strategy] = st
    return st


def setup_matplotlib() -> None:
    """Paper-style rcParams (serif 8 pt, inward ticks, embedded TrueType fonts)."""
    plt.rcParams.update(
        {
            "font.family": "serif",
            "font.serif": ["STIXGeneral", "Times New Roman", "Times", "DejaVu Serif"],
            "mathtext.fontset": "stix",
            "font.size": FONT_PT,
            "axes.labelsize": FONT_PT,
            "axes.titlesize": FONT_PT,
            "xtick.labelsize": FONT_PT,
            "ytick.labelsize": FONT_PT,
            "legend.fontsize": FONT_PT,
            "legend.title_fontsize": FONT_PT,
            "axes.linewidth": 0.6,
            "xtick.major.width": 0.6,
            "ytick.major.width": 0.6,
            "xtick.direction": "in",
            "ytick.direction": "in",
            "xtick.top": True,
            "ytick.right": True,
            "grid.linewidth": 0.4,
            "grid.color": "#d0d0d0",
            "legend.handlelength": 2.6,
            "legend.borderaxespad": 0.3,
            "legend.columnspacing": 1.0,
            "legend.handletextpad": 0.4,
            "legend.labelspacing": 0.25,
            "pdf.fonttype": 42,
            "ps.fonttype": 42,
            "savefig.dpi": DPI,
            "figure.dpi": 100,
        }
    )


def save(fig: Figure, outdir: str, name: str) -> list[str]:
    """Write OUTDIR/name.png and .pdf (via temporary files); returns their paths. The PDF
    carries no creation date, so the same data give the same bytes (committed figures stay
    unchanged when nothing moved)."""
    os.makedirs(outdir, exist_ok=True)
    written = []
    for ext in ("png", "pdf"):
        final = os.path.join(outdir, "%s.%s" % (name, ext))
        tmp = os.path.join(outdir, ".%s.%d.tmp.%s" % (name, os.getpid(), ext))
        try:
            meta = {"CreationDate": None} if ext == "pdf" else None
            fig.savefig(tmp, format=ext, dpi=DPI, metadata=meta)
            os.replace(tmp, final)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        written.append(final)
    plt.close(fig)
    return written


def fig_orbits(tracks: Tracks, info: dict[str, Any], outdir: str) -> list[str]:
    """Fig. 2: the 3D orbits of ``tracks`` (see runs.load_orbits)."""
    from mpl_toolkits.mplot3d import Axes3D  # type: ignore[import-untyped]  # noqa: F401

    fig = plt.figure(figsize=(FIG_W, 2.9))
    ax: Any = fig.add_axes((-0.02, 0.0, 0.98, 1.0), projection="3d")  # an Axes3D
    cmap = plt.get_cmap("tab10")
    ls_cycle = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1))]
    xs, ys, hs = [], [], []
    for k, (i, (_t, x, y, h)) in enumerate(sorted(tracks.items())):
        xk, yk = x / 1000.0, y / 1000.0
        ax.plot(
            xk,
            yk,
            h,
            color=cmap(k % 10),
            lw=0.8,
            ls=ls_cycle[k % len(ls_cycle)],
            label="UAV %d" % i,
        )
        ax.scatter(
            [xk[0]],
            [yk[0]],
            [h[0]],
            color=cmap(k % 10),
            marker="o",
            s=14,
            edgecolors="black",
            linewidths=0.5,
            depthshade=False,
            zorder=10,
        )
        xs.append(xk)
        ys.append(yk)
        hs.append(h)
    allx, ally, allh = np.concatenate(xs), np.concatenate(ys), np.concatenate(hs)
    # Same span on x and y so that circular orbits look circular.
    half = 0.5 * 1.08 * max(np.ptp(allx), np.ptp(ally), 0.1)
    cx, cy = 0.5 * (allx.min() + allx.max()), 0.5 * (ally.min() + ally.max())
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_zlim(0.0, max(50.0, math.ceil(allh.max() / 50.0) * 50.0))
    ax.set_xlabel("x (km)", labelpad=-4)
    ax.set_ylabel("y (km)", labelpad=-4)
    ax.set_zlabel("Height (m)", labelpad=-3)
    ax.tick_params(axis="both", which="major", pad=-2)
    ax.tick_params(axis="z", pad=0)
    ax.view_init(elev=24, azim=-60)
    ax.set_box_aspect((1.0, 1.0, 0.55))
    for a in (ax.xaxis, ax.yaxis, ax.zaxis):
        a.pane.set_facecolor((1, 1, 1, 0))
        a.pane.set_edgecolor("#b0b0b0")
        a._axinfo["grid"]["linewidth"] = 0.3
        a._axinfo["grid"]["color"] = "#dddddd"
    handles = [
        Line2D([], [], color="#555555", lw=0.8, label="Trajectory"),
        Line2D(
            [], [], ls="none", marker="o", mfc="#bbbbbb", mec="black", mew=0.5, ms=4, label="Start"
        ),
    ]
    title = None
    if info["strategy"] != LEARNED:
        title = "strategy: %s (no ddqn steps)" % info["strategy"]
    ax.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(0.02, 0.98),
        ncol=2,
        frameon=False,
        title=title,
    )
    return save(fig, outdir, "fig2_orbits")


def _plot_kw(s: str, markers: bool = True) -> dict[str, Any]:
    st = style_for(s)
    kw = dict(color=st["color"], ls=st["ls"], lw=st["lw"], label=st["label"], zorder=st["z"])
    if markers:
        kw.update(
            marker=st["marker"],
            ms=st["ms"],
            mec=st["color"],
            mew=0.8,
            mfc=st["mfc"] if st["mfc"] else st["color"],
        )
    return kw


def fig_training(tr: Training, outdir: str) -> list[str]:
    """Fig. 3: per-episode EE of the first learner (ddqn if present) and rolling means of
    every strategy (every learner: every strategy that is neither a heuristic nor an oracle)."""
    fig, ax = plt.subplots(figsize=(FIG_W, FIG_H), layout="constrained")
    ep = tr.episodes
    n = len(ep)
    mark_every = max(1, n // 8)
    ax.axhline(
        1.0,
        **{k: v for k, v in _plot_kw(BASELINE, markers=False).items() if k != "label"},
        label=style_for(BASELINE)["label"],
    )
    for s in tr.heuristics():
        if s == BASELINE:
            continue
        kw = _plot_kw(s)
        ax.plot(ep, tr.rolling[s], markevery=(mark_every // 2, mark_every), **kw)
    for s in ORACLES:
        if s in tr.rolling:
            ax.plot(ep, tr.rolling[s], markevery=(mark_every // 2, mark_every), **_plot_kw(s))
    learners = tr.learners()
    main = learners[0] if learners else None  # the paper's ddqn when present
    for s in learners[1:]:  # the other learners (ddqn-improved, a Python learner): rolling means
        ax.plot(ep, tr.rolling[s], markevery=(mark_every // 4, mark_every), **_plot_kw(s))
    who = "DDQN" if main == LEARNED else (main or "")
    if main is not None:
        st = style_for(main)
        ax.plot(
            ep,
            tr.series[main],
            color=st["color"],
            lw=0.5,
            alpha=0.3,
            zorder=1,
            label="%s (per episode)" % who,
        )
        ax.plot(ep, tr.rolling[main], markevery=(0, mark_every), **_plot_kw(main))
    ov = tr.overtake_episode(main) if main is not None else None
    if ov is not None:
        ax.axvline(ov, color="#999999", lw=0.6, ls=(0, (2, 2)), zorder=0)
    ax.set_xlim(0 if ep.min() >= 0 else ep.min(), ep.max() + (0.5 if n == 1 else 0))
    ax.set_xlabel("Training episode")
    ax.set_ylabel("Normalised EE (ratio to min-radius)")
    _nice_ylim(ax, [tr.series[s] for s in tr.series] + [np.array([1.0])])
    ax.grid(True, axis="y")
    handles, labels = ax.get_legend_handles_labels()
    first = [style_for(main)["label"], "%s (per episode)" % who] if main is not None else []
    order = _legend_order(labels, extra_first=first + [style_for(s)["label"] for s in learners])
    uu = "U = %d" % tr.uavs if tr.uavs is not None else "U = ?"
    if tr.seeds > 1:
        uu += ", mean of %d seeds" % tr.seeds
    note = "%s, rolling mean of %d episodes" % (uu, tr.window)
    if ov is not None:
        # A long learner name gets a line of its own.
        gap = "\n" if len(who) > 8 else " "
        note += "\n%s%sahead of all heuristics from episode %d" % (who, gap, ov)
    ax.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=3 if max(map(len, labels)) <= 22 else 2,  # long learner names: two columns
        frameon=False,
        fontsize=FONT_PT - 0.5,
        handlelength=2.4,
        columnspacing=0.8,
    )
    place_text(
        ax,
        note,
        [(ep, y) for y in tr.series.values()]
        + [(ep, y) for y in tr.rolling.values()]
        + [(ep, np.ones_like(ep))],
    )
    return save(fig, outdir, "fig3_training")


def place_text(ax: Axes, text: str, series: Sequence[tuple[Any, Any]]) -> None:
    """Put a small note in the axes corner that covers the fewest data points (`series`: (x, y)
    pairs of equal-length sequences or arrays)."""
    # Settle the layout so that the extents below are final; each text then measures itself
    # with the figure's renderer (the Agg canvas's, see matplotlib.use above).
    ax.figure.canvas.draw()
    pts = (
        np.vstack(
            [np.column_stack([np.asarray(x, float), np.asarray(y, float)]) for x, y in series]
        )
        if series
        else np.zeros((0, 2))
    )
    pts = pts[np.isfinite(pts).all(axis=1)]
    disp = ax.transData.transform(pts) if len(pts) else pts
    best = None
    cands = [
        (0.02, 0.97, "left", "top"),
        (0.98, 0.97, "right", "top"),
        (0.02, 0.03, "left", "bottom"),
        (0.98, 0.03, "right", "bottom"),
    ]
    for yy in np.arange(0.9, 0.1, -0.05):
        cands += [(0.02, yy, "left", "center"), (0.98, yy, "right", "center")]

    def draw(x: float, y: float, ha: str, va: str) -> Any:
        """The text box at one candidate place (the probe and the final one are the same)."""
        return ax.text(
            x,
            y,
            text,
            transform=ax.transAxes,
            ha=ha,
            va=va,
            fontsize=FONT_PT - 1,
            color="#333333",
            zorder=20,
            bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.85),
        )

    for x, y, ha, va in cands:
        t = draw(x, y, ha, va)
        bb = t.get_window_extent().expanded(1.05, 1.15)
        inside = 0
        if len(disp):
            inside = int(
                (
                    (disp[:, 0] >= bb.x0)
                    & (disp[:, 0] <= bb.x1)
                    & (disp[:, 1] >= bb.y0)
                    & (disp[:, 1] <= bb.y1)
                ).sum()
            )
        t.remove()
        if best is None or inside < best[0]:
            best = (inside, (x, y, ha, va))
    assert best is not None  # cands is not empty
    draw(*best[1])


def _legend_order(labels: list[str], extra_first: Sequence[str] = ()) -> list[int]:
    """Legend entry indices: ``extra_first``, then the strategies in STRATEGY_ORDER."""
    pri = list(extra_first) + [style_for(s)["label"] for s in STRATEGY_ORDER]

    def key(i: int) -> tuple[int, int]:
        lab = labels[i]
        return (pri.index(lab) if lab in pri else len(pri), i)

    return sorted(range(len(labels)), key=key)


def _nice_ylim(ax: Axes, arrays: Sequence[Any], lo_q: float = 0.0, hi_q: float = 1.0) -> None:
    vals = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
    vals = vals[np.isfinite(vals)]
    if not len(vals):
        return
    lo, hi = np.quantile(vals, lo_q), np.quantile(vals, hi_q)
    span = max(hi - lo, 0.1)
    ax.set_ylim(max(0.0, lo - 0.06 * span) if lo >= 0 else lo - 0.06 * span, hi + 0.06 * span)


def fig_sweep(stats: SweepStats, metric: str, outdir: str, name: str) -> list[str]:
    """Figs. 4-6: ``metric`` vs fleet size per strategy, mean +- 95 % CI (dodged)."""
    fleets = stats.fleets()
    strategies = stats.strategies()
    fig, ax = plt.subplots(figsize=(FIG_W, FIG_H), layout="constrained")
    step = min(np.diff(fleets)) if len(fleets) > 1 else 2.0
    dodge = 0.055 * step
    k_mid = (len(strategies) - 1) / 2.0
    ax.axhline(1.0, color="#bbbbbb", lw=0.5, zorder=0)
    lows, highs = [], []
    for k, s in enumerate(strategies):
        x = np.array(fleets, dtype=float) + (k - k_mid) * dodge
        m = np.array([stats.get(u, s, metric)[0] for u in fleets], dtype=float)
        ci = np.array([stats.get(u, s, metric)[1] for u in fleets], dtype=float)
        ci = np.where(np.isfinite(ci), ci, 0.0)
        ok = np.isfinite(m)
        if not ok.any():
            continue
        kw = _plot_kw(s)
        ax.errorbar(x[ok], m[ok], yerr=ci[ok], capsize=1.8, elinewidth=0.7, capthick=0.7, **kw)
        lows.append(m[ok] - ci[ok])
        highs.append(m[ok] + ci[ok])
    ax.set_xticks(fleets)
    if len(fleets) > 1:
        ax.set_xlim(fleets[0] - 0.5 * step, fleets[-1] + 0.5 * step)
    else:
        ax.set_xlim(fleets[0] - 1, fleets[0] + 1)
    ax.set_xlabel("Number of UAVs $U$")
    ax.set_ylabel("%s (ratio to min-radius)" % METRIC_LABEL[metric])
    lo = min(a.min() for a in lows)
    hi = max(a.max() for a in highs)
    if metric == "norm_energy" and lo > 0 and hi / lo > 3.0:
        # One strategy (typically the hovering quadcopter's energy) is far away: a log
        # axis keeps the fixed-wing strategies distinguishable.
        ax.set_yscale("log")
        ax.set_ylim(lo / 1.12, hi * 1.12)
        ticks = [
            t
            for t in (
                0.1,
                0.2,
                0.3,
                0.4,
                0.5,
                0.6,
                0.8,
                1.0,
                1.5,
                2.0,
                3.0,
                4.0,
                5.0,
                6.0,
                8.0,
                10.0,
            )
            if lo / 1.12 <= t <= hi * 1.12
        ]
        ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    else:
        span = max(hi - lo, 0.1)
        ax.set_ylim(max(0.0, lo - 0.08 * span), hi + 0.08 * span)
    ax.grid(True, axis="y")
    handles, labels = ax.get_legend_handles_labels()
    order = _legend_order(labels, extra_first=[style_for(s)["label"] for s in stats.learners()])
    ncol = 3 if len(labels) > 4 and max(map(len, labels)) <= 22 else 2
    ax.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="lower center",
        bbox_to_anchor=(0.5, 1.01),
        ncol=ncol,
        frameon=False,
        fontsize=FONT_PT - 0.5,
        handlelength=2.4,
        columnspacing=0.8,
    )
    return save(fig, outdir, name)


def fig_transit(transit: Transit, outdir: str) -> list[str]:
    """Fig. 7 (beyond the paper): mean radius (top) and height (bottom) against t per
    strategy, over every UAV and logged episode of ``transit`` (see runs.load_transit)."""
    fig, axes = plt.subplots(2, 1, figsize=(FIG_W, 4.0), sharex=True)
    for s in transit.strategies:
        t, radius, height = transit.series[s]
        kw = _plot_kw(s, markers=False)
        axes[0].plot(t, radius, **kw)
        axes[1].plot(t, height, **kw)
    axes[0].set_ylabel("Mean radius (m)")
    axes[1].set_ylabel("Mean height (m)")
    axes[1].set_xlabel("Timestep t")
    axes[0].set_title("U = %s, %d episode(s) logged" % (transit.uavs or "?", transit.episodes))
    for ax in axes:
        ax.grid(True, lw=0.3, color="#dddddd")
    handles, labels = axes[0].get_legend_handles_labels()
    ncol = 3 if len(labels) <= 6 else 2  # "Oracle, from r_min" needs a wide column
    fig.legend(handles, labels, frameon=False, ncol=ncol, loc="lower center")
    fig.tight_layout(rect=(0, 0.02 + 0.035 * math.ceil(len(labels) / ncol), 1, 1))
    return save(fig, outdir, "fig7_transit")
