"""The one style of every figure: rc settings, per-line looks, layout helpers.

Figures are single-column (3.5 in wide, 8 pt text) :class:`matplotlib.figure.Figure`
objects built without pyplot. Every line of a multi-line axis gets its own
colour (Okabe-Ito, safe with colour-vision deficiency), dash pattern and
marker; markers of line k sit at a phase of their own along the line, so
that two identical curves stay visible (one's markers never hide the
other's). Legends sit outside the data: one figure legend above the axes,
the joint of a per-joint axis as its title.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from contextlib import contextmanager

import matplotlib as mpl
import numpy as np
from cycler import cycler
from matplotlib.artist import Artist
from matplotlib.figure import Figure, SubFigure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

#: Okabe-Ito colours (distinguishable with colour-vision deficiency), paired
#: with dash patterns and markers so that lines stay apart in grey-scale print.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"]
DASHES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 1)), "--"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]

WIDTH = 3.5  # single column [in]
ROW = 1.25  # height per axis row [in]

STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.titlelocation": "left",
    "axes.titlepad": 2.0,
    "axes.labelsize": 8,
    "legend.fontsize": 8,
    "legend.title_fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "lines.linewidth": 0.9,
    "lines.markersize": 3.0,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "grid.linewidth": 0.4,
    "grid.alpha": 0.5,
    "legend.frameon": False,
    "legend.handlelength": 2.6,
    "axes.prop_cycle": cycler(color=COLORS) + cycler(linestyle=DASHES),
    "figure.dpi": 100,
    "savefig.dpi": 300,
    "pdf.fonttype": 42,  # embed TrueType: editable text in PDF
    "svg.fonttype": "none",
    "axes.formatter.limits": (-3, 4),
}

#: markers of a line every this share of its samples (eight per line)
MARK_SPACING = 0.125

#: Decimate long series to at most this many points per line, keeping the
#: min and max of each bucket (chattering stays visible, SVG/PDF stay small).
MAX_POINTS = 4000

#: A signal swinging more often than this [1/s] (full swings between its
#: extremes, from the total variation) is drawn as a band, not a line.
CHATTER_RATE = 20.0

#: Buckets of the chattering band (min, max and mean of each bucket).
BAND_BUCKETS = 400


@contextmanager
def style():
    """The figures' rc settings, applied while figures are built and saved."""
    with mpl.rc_context(STYLE):
        yield


def look(k: int, count: int = 1) -> dict:
    """Colour, dash and marker of line ``k`` of ``count`` on an axis (joint k keeps
    its look on every axis); ``markevery`` here is (phase, spacing) as shares of
    the line's samples, turned into sample indices by :func:`plot`."""
    return {
        "color": COLORS[k % len(COLORS)],
        "ls": DASHES[k % len(DASHES)],
        "marker": MARKERS[k % len(MARKERS)],
        "markevery": (MARK_SPACING * (k % max(count, 1) + 0.5) / max(count, 1), MARK_SPACING),
    }


def decimate(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS):
    """(t, y) with at most about ``max_points`` samples: per bucket the min and the
    max of y in time order (an envelope-preserving decimation for plotting only).
    NaN samples (gaps in a line) stay gaps: one NaN is kept per bucket that has any."""
    t, y = np.asarray(t), np.asarray(y)
    n = len(t)
    if n <= max_points:
        return t, y
    size = -(-n // ((max_points - 2) // 2))  # samples per bucket (ceil), first+last kept
    buckets = -(-n // size)
    padded = np.concatenate([y, np.full(buckets * size - n, y[-1])]).reshape(buckets, size)
    nan = np.isnan(padded)
    base = np.arange(buckets) * size
    lo = base + np.argmin(np.where(nan, np.inf, padded), axis=1)
    hi = base + np.argmax(np.where(nan, -np.inf, padded), axis=1)
    holes = nan.any(axis=1)
    gaps = base[holes] + np.argmax(nan[holes], axis=1)
    idx = np.unique(np.minimum(np.concatenate([lo, hi, gaps, [0, n - 1]]), n - 1))
    return t[idx], y[idx]


def plot(ax, t, y, **kw) -> Line2D:
    """One decimated line; a (phase, spacing) ``markevery`` of :func:`look` puts the
    markers at evenly spaced samples (evenly in time, also on a zigzag line)."""
    tt, yy = decimate(t, y)
    mark = kw.get("markevery")
    if isinstance(mark, tuple) and all(isinstance(v, float) for v in mark):
        step = max(1, round(mark[1] * len(tt)))
        kw["markevery"] = (min(round(mark[0] * len(tt)), len(tt) - 1), step)
    return ax.plot(tt, yy, **kw)[0]


def swing_rate(t: np.ndarray, y: np.ndarray) -> float:
    """Full swings per second [1/s]: total variation / (2 x range x duration)."""
    y = np.asarray(y, dtype=float)
    span = float(np.ptp(y)) if len(y) else 0.0
    duration = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    if span <= 0 or duration <= 0:
        return 0.0
    return float(np.sum(np.abs(np.diff(y)))) / (2.0 * span * duration)


def chatters(t: np.ndarray, y: np.ndarray) -> bool:
    """True if ``y`` switches so fast that its line would be a solid block."""
    return swing_rate(t, y) > CHATTER_RATE


def band(ax, t, y, color: str, zorder: float = 1.2) -> float:
    """A chattering signal as its band (min to max per bucket, translucent) and
    the bucket mean (thin line); returns the bucket length [s]."""
    t, y = np.asarray(t), np.asarray(y, dtype=float)
    size = max(1, -(-len(t) // BAND_BUCKETS))
    buckets = len(t) // size
    if buckets < 2:
        ax.plot(t, y, color=color, lw=0.5, alpha=0.5, zorder=zorder)
        return 0.0
    yy = y[: buckets * size].reshape(buckets, size)
    tc = t[: buckets * size].reshape(buckets, size).mean(axis=1)
    ax.fill_between(
        tc, yy.min(axis=1), yy.max(axis=1), color=color, alpha=0.22, lw=0, zorder=zorder
    )
    ax.plot(tc, yy.mean(axis=1), color=color, lw=0.7, alpha=0.9, zorder=zorder + 0.01)
    return float(t[size] - t[0])


def band_handle(color: str) -> tuple[Artist, Artist]:
    """Legend handle of a band: the shaded patch with its mean line on top."""
    return Patch(facecolor=color, alpha=0.22, lw=0), Line2D([], [], color=color, lw=0.7)


def new_figure(rows: int, cols: int = 1, width: float = WIDTH, row: float = ROW):
    """(figure, axes array rows x cols), x shared within each column, constrained layout."""
    fig = Figure(figsize=(width, 0.6 + row * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex="col", squeeze=False)
    return fig, axes


def xlabel_bottom(fig: Figure | SubFigure, axes: Iterable, xlabel: str = "t [s]") -> None:
    """Put ``xlabel`` under the bottom row of ``axes``."""
    axes = list(np.ravel(list(axes)))
    rows = max(ax.get_subplotspec().rowspan.stop for ax in axes)
    for ax in axes:
        if ax.get_subplotspec().rowspan.stop == rows:
            ax.set_xlabel(xlabel)


def legend_columns(count: int, longest: int, width: float = WIDTH) -> int:
    """Columns of a figure legend whose longest label has ``longest`` characters,
    so that the legend fits ``width`` [in] (7 pt text: ~0.06 in per character,
    0.5 in for the handle and the gap)."""
    per_row = int(width // (0.06 * longest + 0.5))
    return max(1, min(count, per_row, 4))


def figure_legend(
    fig: Figure,
    handles: Sequence,
    labels: Sequence[str],
    title: str,
    ncols: int | None = None,
) -> None:
    """One legend above every axis (outside the data), headed by the figure's title."""
    if ncols is None:
        longest = max((len(_plain(s)) for s in labels), default=0)
        ncols = legend_columns(len(labels), longest, fig.get_figwidth())
    fig.legend(list(handles), list(labels), loc="outside upper center", ncols=ncols, title=title)


def _plain(label: str) -> str:
    """A label's visible characters, roughly (mathtext markup dropped)."""
    for token in ("$", "\\", "{", "}", "_", "^", "hat", "mathrm"):
        label = label.replace(token, "")
    return label


def lines_legend(fig: Figure, axes: Iterable, title: str, ncols: int | None = None) -> None:
    """The figure legend of every distinct labelled line of ``axes`` (first occurrence)."""
    seen: dict[str, Artist] = {}
    for ax in np.ravel(list(axes)):
        handles, labels = ax.get_legend_handles_labels()
        for h, lab in zip(handles, labels, strict=True):
            seen.setdefault(lab, h)
    figure_legend(fig, list(seen.values()), list(seen), title, ncols)


def joints_figure(result, values: np.ndarray, ylabel: str, title: str) -> Figure:
    """One axis of ``values`` (samples x joints, e.g. d [V] or T [degC]) against t [s],
    a line per joint coloured as every per-joint figure, the joints' names in the legend."""
    with style():
        fig, axes = new_figure(1, row=ROW * 1.3)
        ax = axes[0, 0]
        for i, name in enumerate(result.joint_names):
            plot(ax, result.t, values[:, i], label=name, **look(i, result.n))
        ax.set_ylabel(ylabel)
        lines_legend(fig, axes, title)
        xlabel_bottom(fig, axes)
        return fig


def caption(fig: Figure, text: str) -> None:
    """A caption under the axes (part of the layout, so never clipped)."""
    fig.supxlabel(text, fontsize=8, wrap=True, ha="center")


def span_note(ax, x0: float, x1: float, label: str | None = None) -> None:
    """Shade [x0, x1] on ``ax`` (e.g. where the disturbance acts)."""
    ax.axvspan(x0, x1, color="0.5", alpha=0.12, lw=0, zorder=0, label=label, gid="disturbance")
