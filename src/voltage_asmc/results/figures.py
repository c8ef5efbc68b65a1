"""Figures of a run (the paper's Figs. 2-10) and overlays of several runs.

Every figure is a :class:`matplotlib.figure.Figure` built without pyplot (no
global state, no display: files are rendered by the Agg/SVG/PDF canvases),
one style for all, sized for a single printed column (3.5 in wide, 8 pt
text). Axis labels carry units: rad or m by joint type (``Result.units``),
V, s. Joint names from the URDF label the lines.

One run (:func:`result_figures`):

* ``reference``: q_d(t), eq. (31) (Fig. 2), one axis per joint unit;
* ``disturbance``: d(t) entering eq. (3) (Fig. 3);
* ``errors``: e = q_d - q per joint unit (Figs. 4, 7, 9);
* ``voltages``: applied U and commanded U_cmd with the +-U_max band, one
  axis per joint (Figs. 5, 8, 10);
* for the proposed controller, ``legendre``: the columns of P_hat, one axis
  per joint (Fig. 6), and ``estimator``: eps_hat (eq. 27) and rho_hat
  (eq. 29);
* ``states``: every other internal state the controller logs (one axis per
  state; states with more than one value per joint get a figure each,
  ``state_<name>``, one axis per joint).

Several runs (:func:`overlay_figures`): ``compare_errors``, ``compare_voltages``
(every run on shared axes, one axis per joint) and ``compare_disturbance``
(errors and voltages zoomed on the disturbance window).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from contextlib import contextmanager
from pathlib import Path

import matplotlib as mpl
import numpy as np
from cycler import cycler
from matplotlib.figure import Figure

from .result import Result
from .signals import SIGNALS

FORMATS = ("png", "svg", "pdf")

#: Okabe-Ito colours (distinguishable with colour-vision deficiency), paired
#: with line styles so that the lines stay apart in a grey-scale print.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"]
DASHES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1, 1, 1, 1, 1)), "-", "--"]

WIDTH = 3.5  # single column [in]
ROW = 1.25  # height per axis row [in]

STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "legend.title_fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 0.9,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "grid.linewidth": 0.4,
    "grid.alpha": 0.5,
    "legend.frameon": False,
    "legend.handlelength": 2.2,
    "axes.prop_cycle": cycler(color=COLORS) + cycler(linestyle=DASHES),
    "figure.dpi": 100,
    "savefig.dpi": 300,
    "pdf.fonttype": 42,  # embed TrueType: editable text in PDF
    "svg.fonttype": "none",
    "axes.formatter.limits": (-3, 4),
}

#: Signals of the plant, the reference and the voltages (everything else a controller logged).
PLANT_SIGNALS = frozenset(SIGNALS)

#: Decimate long series to at most this many points per line, keeping the
#: min and max of each bucket (chattering stays visible, SVG/PDF stay small).
MAX_POINTS = 4000


@contextmanager
def style():
    """The figures' rc settings, applied while figures are built."""
    with mpl.rc_context(STYLE):
        yield


def decimate(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS):
    """(t, y) with at most ``max_points`` samples: per bucket the min and the max
    of y in time order (an envelope-preserving decimation for plotting only)."""
    t, y = np.asarray(t), np.asarray(y)
    n = len(t)
    if n <= max_points:
        return t, y
    size = -(-n // ((max_points - 2) // 2))  # samples per bucket (ceil), first+last kept
    buckets = -(-n // size)
    padded = np.concatenate([y, np.full(buckets * size - n, y[-1])]).reshape(buckets, size)
    base = np.arange(buckets) * size
    lo = base + np.argmin(padded, axis=1)
    hi = base + np.argmax(padded, axis=1)
    idx = np.unique(np.minimum(np.concatenate([lo, hi, [0, n - 1]]), n - 1))
    return t[idx], y[idx]


def _plot(ax, t, y, **kw):
    tt, yy = decimate(t, y)
    return ax.plot(tt, yy, **kw)[0]


def _new_figure(rows: int, cols: int = 1, width: float = WIDTH) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(width, 0.45 + ROW * rows), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False)
    return fig, axes


def _finish(fig: Figure, axes: Iterable, xlabel: str = "t [s]") -> Figure:
    axes = list(np.ravel(axes))
    rows = fig.axes[0].get_gridspec().nrows if fig.axes else 1
    for ax in axes:
        if ax.get_subplotspec().rowspan.stop == rows:
            ax.set_xlabel(xlabel)
    return fig


def _unit_groups(result: Result, signal: str = "q") -> list[tuple[str, list[int]]]:
    """Joints grouped by unit (rad joints together, m joints together), in order."""
    groups: dict[str, list[int]] = {}
    for i, u in enumerate(result.units[signal]):
        groups.setdefault(u, []).append(i)
    return list(groups.items())


def _title(fig: Figure, text: str) -> None:
    fig.suptitle(text, fontsize=8)


def _look(i: int) -> dict:
    """Colour and dash of line i (joint i keeps its look on every axis)."""
    return {"color": COLORS[i % len(COLORS)], "ls": DASHES[i % len(DASHES)]}


def _joint_tag(ax, name: str) -> None:
    """The joint's name as a handle-less legend in the axis' upper-left corner."""
    ax.legend(handles=[], title=name, loc="upper left", borderaxespad=0.2)


def _figure_legend(fig: Figure, ax, ncols: int, title: str) -> None:
    """One legend for the kinds of line shared by every axis, above the axes,
    headed by the figure's title."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="outside upper center",
        ncols=ncols,
        title=title,
        title_fontsize=8,
    )


# ------------------------------------------------------------------ one run


def reference_figure(result: Result) -> Figure:
    """q_d(t) of eq. (31) (paper Fig. 2): one axis per joint unit."""
    with style():
        groups = _unit_groups(result, "q_d")
        fig, axes = _new_figure(len(groups))
        for ax, (unit, joints) in zip(axes[:, 0], groups, strict=True):
            for i in joints:
                _plot(ax, result.t, result["q_d"][:, i], label=result.joint_names[i], **_look(i))
            ax.set_ylabel(f"$q_d$ [{unit}]")
            ax.legend(loc="best", ncols=min(3, len(joints)))
        _title(fig, "Reference trajectory")
        return _finish(fig, axes)


def disturbance_figure(result: Result) -> Figure:
    """d(t) [V] entering the voltage equation (3) (paper Fig. 3)."""
    with style():
        fig, axes = _new_figure(1)
        ax = axes[0, 0]
        for i, name in enumerate(result.joint_names):
            _plot(ax, result.t, result["d"][:, i], label=name, **_look(i))
        ax.set_ylabel(f"$d$ [{result.units['d'][0]}]")
        ax.legend(loc="best", ncols=min(3, result.n))
        _title(fig, "External disturbance")
        return _finish(fig, axes)


def error_figure(result: Result) -> Figure:
    """Tracking errors e = q_d - q, eq. (8) (paper Figs. 4, 7, 9), per joint unit."""
    with style():
        groups = _unit_groups(result)
        fig, axes = _new_figure(len(groups))
        e = result["q_d"] - result["q"]
        for ax, (unit, joints) in zip(axes[:, 0], groups, strict=True):
            for i in joints:
                _plot(ax, result.t, e[:, i], label=result.joint_names[i], **_look(i))
            ax.set_ylabel(f"$e = q_d - q$ [{unit}]")
            ax.legend(loc="best", ncols=min(3, len(joints)))
        _title(fig, f"Tracking errors ({result.controller})")
        return _finish(fig, axes)


def _u_max(result: Result) -> np.ndarray | None:
    motors = result.config.get("motors", {}) if result.config else {}
    if "U_max" not in motors:
        return None
    from ..config import per_joint

    return per_joint(motors["U_max"], result.n, "motors.U_max")


def _band(ax, u_max: float | None, label: bool) -> None:
    if u_max is None:
        return
    ax.axhspan(-u_max, u_max, color="0.85", alpha=0.35, lw=0, zorder=0)
    ax.axhline(u_max, color="0.35", lw=0.7, ls=":", label=r"$\pm U_{max}$" if label else None)
    ax.axhline(-u_max, color="0.35", lw=0.7, ls=":")


def _voltage_limits(ax, u_max: float) -> None:
    """Show the band with room for the legend tag; follow commanded voltages
    beyond it up to 3 U_max (further spikes are clipped, the applied U never is)."""
    lo, hi = ax.dataLim.y0, ax.dataLim.y1
    top = min(max(1.45 * u_max, 1.05 * hi + 0.25 * u_max), 3 * u_max)
    bottom = max(min(-1.2 * u_max, 1.05 * lo), -3 * u_max)
    ax.set_ylim(bottom, top)


def voltage_figure(result: Result) -> Figure:
    """Applied U (saturated) and commanded U_cmd [V] with the +-U_max band,
    one axis per joint (paper Figs. 5, 8, 10)."""
    with style():
        fig, axes = _new_figure(result.n)
        u_max = _u_max(result)
        for i, ax in enumerate(axes[:, 0]):
            _plot(ax, result.t, result["U"][:, i], label="$U$ applied", color=COLORS[0], lw=1.3)
            _plot(
                ax,
                result.t,
                result["U_cmd"][:, i],
                label=r"$U_{cmd}$ commanded",
                color=COLORS[1],
                ls="--",
                lw=0.8,
            )
            _band(ax, None if u_max is None else float(u_max[i]), label=True)
            ax.set_ylabel("$U$ [V]")
            _joint_tag(ax, result.joint_names[i])
            if u_max is not None:
                _voltage_limits(ax, u_max[i])
        _figure_legend(fig, axes[0, 0], 3, f"Control voltages ({result.controller})")
        return _finish(fig, axes)


def legendre_figure(result: Result, name: str = "P_hat") -> Figure:
    """Legendre coefficients P_hat (one column per joint, eqs. 14-16 and the
    corrected law of eq. 23) (paper Fig. 6): one axis per joint, one line per
    coefficient p_0..p_m."""
    with style():
        P = result[name]  # (N, m+1, n)
        fig, axes = _new_figure(result.n)
        unit = result.units[name][0]
        for i, ax in enumerate(axes[:, 0]):
            for k in range(P.shape[1]):
                _plot(ax, result.t, P[:, k, i], label=rf"$\hat p_{{{k}}}$", **_look(k))
            ax.set_ylabel(rf"$\hat P$ [{unit}]")
            _joint_tag(ax, result.joint_names[i])
        _figure_legend(fig, axes[0, 0], min(6, P.shape[1]), "Legendre coefficients")
        return _finish(fig, axes)


_SYMBOLS = {
    "eps_hat": r"$\hat\varepsilon$",
    "rho_hat": r"$\hat\rho$",
    "Y_hat": r"$\hat Y$",
    "s": "$s$",
}


def _symbol(name: str) -> str:
    return _SYMBOLS.get(name, name.replace("_", r"\_"))


def states_figure(result: Result, names: list[str], title: str) -> Figure:
    """Per-joint internal states of shape (N, n): one axis per state, one line per joint."""
    with style():
        fig, axes = _new_figure(len(names))
        for ax, name in zip(axes[:, 0], names, strict=True):
            units = result.units.get(name, ["-"] * result.n)
            for i, joint in enumerate(result.joint_names):
                _plot(ax, result.t, result[name][:, i], label=joint, **_look(i))
            unit = ", ".join(dict.fromkeys(units))  # e.g. "rad/s, m/s" for mixed joints
            ax.set_ylabel(f"{_symbol(name)} [{unit}]")
            ax.legend(loc="best", ncols=min(3, result.n))
        _title(fig, title)
        return _finish(fig, axes)


def state_matrix_figure(result: Result, name: str) -> Figure:
    """A state with several values per joint, shape (N, k, n): one axis per joint."""
    with style():
        X = result[name].reshape(len(result.t), -1, result.n)
        fig, axes = _new_figure(result.n)
        units = result.units.get(name, ["-"] * result.n)
        for i, ax in enumerate(axes[:, 0]):
            for k in range(X.shape[1]):
                _plot(ax, result.t, X[:, k, i], label=f"{name}[{k}]", **_look(k))
            ax.set_ylabel(f"{_symbol(name)} [{units[i]}]")
            _joint_tag(ax, result.joint_names[i])
        _figure_legend(fig, axes[0, 0], min(4, X.shape[1]), f"{result.controller}: {name}")
        return _finish(fig, axes)


def controller_states(result: Result) -> list[str]:
    """The internal states a controller logged: the signals its class declares in
    ``logged`` (or, for a controller not registered in this process, every
    signal that is not a plant or reference one)."""
    from ..controllers import REGISTRY

    cls = REGISTRY.get(result.controller)
    logged = None if cls is None else set(cls.logged)
    return [k for k in result.signals if k not in PLANT_SIGNALS and (logged is None or k in logged)]


def result_figures(result: Result) -> dict[str, Figure]:
    """Every figure of one run, name -> Figure (see the module docstring)."""
    from ..controllers.asmc import ASMC  # its Legendre estimator has figures of its own

    figs = {
        "reference": reference_figure(result),
        "disturbance": disturbance_figure(result),
        "errors": error_figure(result),
        "voltages": voltage_figure(result),
    }
    states = controller_states(result)
    if result.controller == ASMC.name and "P_hat" in states:
        figs["legendre"] = legendre_figure(result)
        est = [k for k in ("eps_hat", "rho_hat") if k in states]
        if est:
            figs["estimator"] = states_figure(result, est, "Adaptive estimates")
        states = [k for k in states if k not in ("P_hat", *est)]
    per_joint = [k for k in states if result[k].ndim == 2]
    if per_joint:
        figs["states"] = states_figure(
            result, per_joint, f"Controller states ({result.controller})"
        )
    for k in states:
        if result[k].ndim > 2:
            figs[f"state_{k}"] = state_matrix_figure(result, k)
    return figs


# ------------------------------------------------------------------ several runs


def _check_same_joints(results: Mapping[str, Result]) -> Result:
    if not results:
        raise ValueError("no results to compare")
    first = next(iter(results.values()))
    for name, r in results.items():
        if list(r.joint_names) != list(first.joint_names):
            raise ValueError(
                f"result '{name}' has joints {r.joint_names}, expected {first.joint_names}"
            )
    return first


def compare_errors_figure(results: Mapping[str, Result]) -> Figure:
    """Tracking errors e = q_d - q of every run on shared axes, one axis per joint."""
    first = _check_same_joints(results)
    with style():
        fig, axes = _new_figure(first.n)
        for i, ax in enumerate(axes[:, 0]):
            for k, (name, r) in enumerate(results.items()):
                _plot(ax, r.t, r["q_d"][:, i] - r["q"][:, i], label=name, **_look(k))
            ax.set_ylabel(f"$e$ [{first.units['q'][i]}]")
            _joint_tag(ax, first.joint_names[i])
        _figure_legend(fig, axes[0, 0], min(4, len(results)), "Tracking errors")
        return _finish(fig, axes)


def compare_voltages_figure(results: Mapping[str, Result]) -> Figure:
    """Applied voltages U of every run on shared axes, with the +-U_max band."""
    first = _check_same_joints(results)
    u_max = _u_max(first)
    with style():
        fig, axes = _new_figure(first.n)
        for i, ax in enumerate(axes[:, 0]):
            for k, (name, r) in enumerate(results.items()):
                _plot(ax, r.t, r["U"][:, i], label=name, **_look(k))
            _band(ax, None if u_max is None else float(u_max[i]), label=True)
            ax.set_ylabel("$U$ [V]")
            _joint_tag(ax, first.joint_names[i])
            if u_max is not None:
                _voltage_limits(ax, u_max[i])
        _figure_legend(fig, axes[0, 0], min(4, len(results) + 1), "Applied voltages")
        return _finish(fig, axes)


def disturbance_window(result: Result, pad: float | None = None) -> tuple[float, float] | None:
    """(t0, t1) in s: the span where d != 0 widened by ``pad`` before and 2 ``pad``
    after (default pad: half the span), clipped to the run; None if d = 0 throughout."""
    on = np.flatnonzero(np.any(result["d"] != 0, axis=1))
    if len(on) == 0:
        return None
    # from the first sample with d != 0 to the first sample after the last one
    a = float(result.t[on[0]])
    b = float(result.t[min(on[-1] + 1, len(result.t) - 1)])
    width = max(b - a, 1e-3)
    pad = 0.5 * width if pad is None else pad
    return max(float(result.t[0]), a - pad), min(float(result.t[-1]), b + 2 * pad)


def compare_disturbance_figure(results: Mapping[str, Result]) -> Figure | None:
    """Errors (left) and applied voltages (right) of every run, zoomed on the
    disturbance window; one row per joint. None if no run has a disturbance."""
    first = _check_same_joints(results)
    windows = [w for w in (disturbance_window(r) for r in results.values()) if w is not None]
    if not windows:
        return None
    t0, t1 = min(w[0] for w in windows), max(w[1] for w in windows)
    with style():
        fig = Figure(figsize=(2 * WIDTH, 0.45 + ROW * first.n), layout="constrained")
        axes = fig.subplots(first.n, 2, sharex=True, squeeze=False)
        for k, (name, r) in enumerate(results.items()):
            keep = (r.t >= t0) & (r.t <= t1)
            t = r.t[keep]
            for i in range(first.n):
                _plot(axes[i, 0], t, (r["q_d"] - r["q"])[keep, i], label=name, **_look(k))
                _plot(axes[i, 1], t, r["U"][keep, i], label=name, **_look(k))
        for i in range(first.n):
            axes[i, 0].set_ylabel(f"$e$ [{first.units['q'][i]}]")
            axes[i, 1].set_ylabel("$U$ [V]")
            for ax in axes[i]:
                _joint_tag(ax, first.joint_names[i])
                ax.set_xlim(t0, t1)
        _figure_legend(
            fig, axes[0, 0], min(6, len(results)), f"Disturbance window, {t0:.3g} s to {t1:.3g} s"
        )
        return _finish(fig, axes)


def overlay_figures(results: Mapping[str, Result]) -> dict[str, Figure]:
    """Overlays of several runs (name -> Result), name -> Figure."""
    figs = {
        "compare_errors": compare_errors_figure(results),
        "compare_voltages": compare_voltages_figure(results),
    }
    zoom = compare_disturbance_figure(results)
    if zoom is not None:
        figs["compare_disturbance"] = zoom
    return figs


# ------------------------------------------------------------------ files


def check_format(fmt: str) -> str:
    """``fmt`` if it is one of :data:`FORMATS`, else a :class:`ConfigError`."""
    from ..errors import ConfigError

    if fmt not in FORMATS:
        raise ConfigError(f"--format '{fmt}' is not a figure format; allowed: {', '.join(FORMATS)}")
    return fmt


def save_figures(
    figs: Mapping[str, Figure], folder: str | Path, fmt: str = "png"
) -> dict[str, Path]:
    """Write each figure as ``folder/<name>.<fmt>`` (folder created); name -> path."""
    check_format(fmt)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = {}
    with style():
        for name, fig in figs.items():
            path = folder / f"{name}.{fmt}"
            fig.savefig(path, format=fmt)
            paths[name] = path
    return paths


def write_figures(result: Result, folder: str | Path, fmt: str = "png") -> dict[str, Path]:
    """Write every figure of one run into ``folder`` (e.g. ``DIR/figures``)."""
    return save_figures(result_figures(result), folder, fmt)


def compare_figures(
    results: Mapping[str, Result], folder: str | Path, fmt: str = "png"
) -> dict[str, Path]:
    """Write the overlays of several runs (name -> Result) into ``folder``
    (e.g. ``DIR/figures``); name -> path."""
    return save_figures(overlay_figures(results), folder, fmt)
