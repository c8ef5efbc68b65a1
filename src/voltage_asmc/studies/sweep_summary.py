"""The summary of a sweep: ``summary.md`` (median and worst per group) and
``summary.png`` (box plots), from the rows of ``sweep.csv``.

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


def boxplot(path: Path, stats: list[GroupStats], metric: str, joints: list[str], units):
    """Box plots of the metric per grid value (x) and controller (colour), one panel per joint.

    Drawn on a bare Agg :class:`~matplotlib.figure.Figure`: no pyplot, so the
    caller's backend and open figures are left alone."""
    import matplotlib
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    labels = list(dict.fromkeys(", ".join(g.values.values()) or "all runs" for g in stats))
    keys = ", ".join(stats[0].values) if stats else ""
    controllers = list(dict.fromkeys(g.controller for g in stats))
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    width = 0.8 / len(controllers) if controllers else 0.8
    fig = Figure(
        figsize=(max(5.0, 0.55 * len(labels) * max(1, len(controllers)) + 2.0), 2.4 * len(joints))
    )
    axes = fig.subplots(len(joints), 1, sharex=True, squeeze=False)
    values = np.concatenate([g.samples.ravel() for g in stats]) if stats else np.array([])
    values = values[np.isfinite(values)]
    # error metrics of a robustness sweep often span decades
    log = values.size > 0 and values.min() > 0 and values.max() / values.min() > 100
    for j, ax in enumerate(axes[:, 0]):
        for g in stats:
            c = controllers.index(g.controller)
            x = labels.index(", ".join(g.values.values()) or "all runs")
            x += (c - (len(controllers) - 1) / 2) * width
            if not len(g.samples):  # every run of the group failed
                ax.text(
                    x,
                    0.04,
                    "failed",
                    transform=ax.get_xaxis_transform(),
                    ha="center",
                    fontsize=7,
                    color=colours[c % len(colours)],
                    rotation=90,
                )
                continue
            column = g.samples[:, j]
            box = ax.boxplot(
                column[np.isfinite(column)],
                positions=[x],
                widths=width * 0.85,
                patch_artist=True,
                manage_ticks=False,
                medianprops={"color": "black"},
            )
            for patch in box["boxes"]:
                patch.set_facecolor(colours[c % len(colours)])
                patch.set_alpha(0.6)
            # the runs themselves, so that a narrow box still shows its controller
            ax.plot(np.full(column.shape, x), column, ".", ms=3, color=colours[c % len(colours)])
        ax.set_ylabel(f"{joints[j]}\n[{METRICS[metric][0].format(q=units[j])}]")
        if log:
            ax.set_yscale("log")
        ax.grid(True, axis="y", alpha=0.3)
    bottom = axes[-1, 0]
    bottom.set_xticks(range(len(labels)), labels, rotation=30 if len(labels) > 6 else 0)
    bottom.set_xlabel(keys or "all runs")
    handles = [
        Patch(facecolor=colours[i % len(colours)], alpha=0.6) for i in range(len(controllers))
    ]
    axes[0, 0].legend(handles, controllers, title="controller", fontsize=8, loc="best")
    axes[0, 0].set_title(f"{metric} of the ok runs")
    fig.tight_layout()
    with atomic_file(path, "wb") as f:
        fig.savefig(f, dpi=110, format="png")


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
