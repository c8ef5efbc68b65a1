"""The summary of a sweep: ``summary.md`` (median and worst per group) and
``summary.png`` (points, and box plots for large groups), from the rows of ``sweep.csv``.

A group is one controller at one value of the other grid keys; random keys
vary inside a group. Every metric of :data:`voltage_asmc.results.metrics.METRICS` is
"lower is better", so the worst run of a group is the one with the largest
value. Failed runs are counted, not averaged.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..results.atomic import atomic_file, atomic_write_text
from ..results.metrics import METRICS
from .engine import CONTROLLER_TYPE as CONTROLLER_KEY
from .engine import metric_column

if TYPE_CHECKING:
    from .sweep_spec import Sweep


@dataclass
class GroupStats:
    """One controller at one grid value: the metric of its ok runs, (runs, n joints)."""

    controller: str
    values: dict[str, str]  # grid key -> value (CSV text), controller.type left out
    runs: int
    failed: int
    samples: np.ndarray

    @property
    def median(self) -> np.ndarray:
        return np.nanmedian(self.samples, axis=0) if len(self.samples) else self._nan()

    @property
    def worst(self) -> np.ndarray:
        return np.nanmax(self.samples, axis=0) if len(self.samples) else self._nan()

    def _nan(self) -> np.ndarray:
        return np.full(self.samples.shape[1], np.nan)

    @property
    def label(self) -> str:
        return ", ".join(f"{k}={v}" for k, v in self.values.items()) or "all runs"


def summarize(
    rows: list[dict[str, str]],
    grid_keys: list[str],
    default_controller: str,
    metric: str,
    joints: list[str],
) -> list[GroupStats]:
    """Group the rows (in run order) and collect ``<metric>_<joint>`` of the ok runs."""
    others = [k for k in grid_keys if k != CONTROLLER_KEY]
    groups: dict[tuple, list[dict[str, str]]] = {}
    for row in rows:
        controller = row.get(CONTROLLER_KEY, default_controller)
        groups.setdefault((controller, *(row[k] for k in others)), []).append(row)
    stats = []
    for (controller, *vals), members in groups.items():
        ok = [r for r in members if r["status"] == "ok"]
        columns = [metric_column(metric, j) for j in joints]
        samples = np.array(
            [[_number(r.get(c, "")) for c in columns] for r in ok], dtype=float
        ).reshape(len(ok), len(joints))
        stats.append(
            GroupStats(
                controller,
                dict(zip(others, vals, strict=True)),
                len(members),
                len(members) - len(ok),
                samples,
            )
        )
    return stats


def _number(text: str) -> float:
    """A metric cell; empty (a joint this run did not have) -> NaN."""
    return float(text) if text else float("nan")


def _fmt(x: float) -> str:
    return "-" if not np.isfinite(x) else f"{x:.4g}"


def markdown(
    stats: list[GroupStats],
    rows: list[dict[str, str]],
    sweep: Sweep,
    metric: str,
    joints: list[str],
    units: list[str],
) -> str:
    """The text of ``summary.md``."""
    unit_of = [METRICS[metric][0].format(q=u) for u in units]
    others = [k for k in sweep.grid_keys if k != CONTROLLER_KEY]
    ok = sum(r["status"] == "ok" for r in rows)
    lines = [
        "# Sweep summary",
        "",
        f"Sweep `{sweep.file}` on the base config `{sweep.base}`: {len(rows)} runs, "
        f"{ok} ok, {len(rows) - ok} failed.",
        "",
        f"Metric `{metric}` ({METRICS[metric][1]}), per joint: median and worst (largest) "
        "over the ok runs of each group (one controller at one grid value"
        + (
            f"; the {len(sweep.keys) - len(sweep.grid_keys)} random keys vary inside it"
            if sweep.spec.random is not None
            else ""
        )
        + ").",
        "",
    ]
    head = ["controller", *others, "runs", "failed"]
    for j, u in zip(joints, unit_of, strict=True):
        head += [f"{j} median [{u}]", f"{j} worst [{u}]"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join("---" for _ in head) + "|")
    for g in stats:
        cells = [g.controller, *g.values.values(), str(g.runs), str(g.failed)]
        for med, worst in zip(g.median, g.worst, strict=True):
            cells += [_fmt(med), _fmt(worst)]
        lines.append("| " + " | ".join(cells) + " |")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        lines += ["", "## Failed runs", "", "| run_id | values | error |", "|---|---|---|"]
        for r in failed:
            vals = ", ".join(f"{k}={r[k]}" for k in sweep.keys)
            err = r["error"] if len(r["error"]) <= 300 else r["error"][:297] + "..."
            lines.append(f"| {r['run_id']} | {vals} | {err.replace('|', '/')} |")
    return "\n".join(lines) + "\n"


#: A group gets a box plot from this many ok runs on; fewer are drawn as points only.
BOX_MIN_SAMPLES = 8

#: Units [..] of config keys that sweeps vary (the x axis of the summary).
KEY_UNITS = {
    "disturbance.amplitude": "V",
    "disturbance.offset": "V",
    "disturbance.start": "s",
    "disturbance.width": "s",
    "disturbance.period": "s",
    "disturbance.frequency": "Hz",
    "disturbance.phase": "rad",
    "trajectory.amplitude": "rad | m",
    "trajectory.offset": "rad | m",
    "trajectory.period": "s",
    "motors.R": "ohm",
    "motors.L": "H",
    "motors.Km": "N m/A",
    "motors.Jm": "kg m^2",
    "motors.Bm": "N m s/rad",
    "motors.r": "-",
    "motors.U_max": "V",
    "plant.mass_scale": "-",
    "simulation.control_period": "s",
    "simulation.step": "s",
    "simulation.input_delay": "s",
    "metrics.steady_after": "s",
    "initial.q": "rad | m",
    "initial.q_dot": "rad/s | m/s",
    "controller.lambda": "1/s",
}


def key_label(key: str) -> str:
    """A swept key with its unit, e.g. ``disturbance.amplitude [V]``."""
    unit = KEY_UNITS.get(key)
    return f"{key} [{unit}]" if unit else key


def summary_figure(stats: list[GroupStats], metric: str, joints: list[str], units):
    """The metric per grid value (x) and controller (colour and marker), one panel
    per joint: every ok run as a point, and a box plot for groups with at least
    :data:`BOX_MIN_SAMPLES` runs (a box of one or two samples is a flat line)."""
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from ..results.figures import controller_title
    from ..results.figures.style import WIDTH, look, style

    labels = list(dict.fromkeys(_value_label(g) for g in stats))
    controllers = list(dict.fromkeys(g.controller for g in stats))
    keys = list(stats[0].values) if stats else []
    width = 0.8 / max(1, len(controllers))
    values = np.concatenate([g.samples.ravel() for g in stats]) if stats else np.array([])
    values = values[np.isfinite(values)]
    # error metrics of a robustness sweep often span decades
    log = values.size > 0 and values.min() > 0 and values.max() / values.min() > 100
    unit_of = [METRICS[metric][0].format(q=u) for u in units]
    with style():
        fig = Figure(
            figsize=(
                max(WIDTH, 0.35 * len(labels) * len(controllers) + 1.2),
                0.9 + 1.5 * len(joints),
            ),
            layout="constrained",
        )
        axes = fig.subplots(len(joints), 1, sharex=True, squeeze=False)[:, 0]
        for j, ax in enumerate(axes):
            for g in stats:
                c = controllers.index(g.controller)
                x = labels.index(_value_label(g)) + (c - (len(controllers) - 1) / 2) * width
                _group(ax, x, width, g, j, look(c, len(controllers)))
            ax.set_ylabel(f"{joints[j]} [{unit_of[j]}]")
            if log:
                ax.set_yscale("log")
            ax.grid(False, axis="x")
        axes[-1].set_xticks(range(len(labels)), labels, rotation=30 if len(labels) > 6 else 0)
        axes[-1].set_xlabel(", ".join(key_label(k) for k in keys))
        handles = [
            Line2D([], [], ls="none", marker=look(c)["marker"], color=look(c)["color"])
            for c in range(len(controllers))
        ]
        fig.legend(
            handles,
            [controller_title(c) for c in controllers],
            loc="outside upper center",
            ncols=min(len(controllers), 2),
            title=f"{metric}: {METRICS[metric][1]}",
        )
    return fig


def _value_label(g: GroupStats) -> str:
    """The tick of a group: its grid values (the keys are in the axis label)."""
    return ", ".join(g.values.values()) or "all runs"


def _group(ax, x: float, width: float, g: GroupStats, j: int, looks: dict) -> None:
    """One group of one joint at x: points, a median tick, a box if there are enough."""
    if not len(g.samples):  # every run of the group failed
        ax.text(
            x,
            0.04,
            "failed",
            transform=ax.get_xaxis_transform(),
            ha="center",
            fontsize=6,
            color=looks["color"],
            rotation=90,
        )
        return
    column = g.samples[:, j]
    column = column[np.isfinite(column)]
    many = len(column) >= BOX_MIN_SAMPLES
    if many:
        box = ax.boxplot(
            column,
            positions=[x],
            widths=width * 0.8,
            patch_artist=True,
            manage_ticks=False,
            showfliers=False,
            medianprops={"color": "black"},
            zorder=2.0,
        )
        for patch in box["boxes"]:
            patch.set_facecolor(looks["color"])
            patch.set_alpha(0.3)
    elif len(column) > 1:  # the median as a short bar across the points
        ax.hlines(np.median(column), x - 0.3 * width, x + 0.3 * width, color="black", lw=0.8)
    # deterministic spread, so that equal values stay countable
    spread = np.linspace(-0.25, 0.25, len(column)) * width if len(column) > 1 else [0.0]
    ax.plot(
        x + np.asarray(spread),
        column,
        ls="none",
        marker=looks["marker"],
        ms=2.0 if many else 3.5,
        color=looks["color"],
        alpha=0.35 if many else 1.0,
        zorder=1.5,
    )


def boxplot(path: Path, stats: list[GroupStats], metric: str, joints: list[str], units):
    """Write :func:`summary_figure` to ``path`` (PNG, atomically).

    Drawn on a bare Agg :class:`~matplotlib.figure.Figure`: no pyplot, so the
    caller's backend and open figures are left alone."""
    fig = summary_figure(stats, metric, joints, units)
    with atomic_file(path, "wb") as f:
        fig.savefig(f, dpi=150, format="png")


def write_summary(
    out: Path,
    stats: list[GroupStats],
    rows: list[dict[str, str]],
    sweep: Sweep,
    metric: str,
    joints: list[str],
    units: list[str],
) -> None:
    """Write ``summary.md`` and ``summary.png`` into ``out`` (each atomically)."""
    atomic_write_text(out / "summary.md", markdown(stats, rows, sweep, metric, joints, units))
    boxplot(out / "summary.png", stats, metric, joints, units)
