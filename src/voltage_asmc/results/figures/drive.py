"""The figures of the drive effects a run's plant had (``plant:``): ``deflection``, the
elastic joints' theta - q (one axis per joint unit), and ``temperature``, the motors'
winding temperature T. A run without them has neither."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from .errors import unit_groups
from .style import joints_figure, lines_legend, look, new_figure, plot, style, xlabel_bottom


def deflection_figure(result: Result) -> Figure:
    """theta - q [rad | m] of the elastic joints (``plant.elasticity``)."""
    with style():
        groups = unit_groups(result, "q")
        fig, axes = new_figure(len(groups))
        defl = result["theta"] - result["q"]
        for ax, (unit, joints) in zip(axes[:, 0], groups, strict=True):
            for i in joints:
                plot(ax, result.t, defl[:, i], label=result.joint_names[i], **look(i, result.n))
            ax.set_ylabel(rf"$\theta - q$ [{unit}]")
        lines_legend(fig, axes, r"Joint deflection $\theta - q$ (elastic joints)")
        xlabel_bottom(fig, axes)
        return fig


def temperature_figure(result: Result) -> Figure:
    """The winding temperature T [degC] of every motor (``plant.thermal``)."""
    return joints_figure(result, result["T"], r"$T$ [°C]", "Winding temperature $T$ of the motors")


def drive_figures(result: Result) -> dict[str, Figure]:
    """name -> Figure for the drive effects the run logged (none for a rigid, cold plant)."""
    figs = {}
    if "theta" in result.signals:
        figs["deflection"] = deflection_figure(result)
    if "T" in result.signals:
        figs["temperature"] = temperature_figure(result)
    return figs
