"""The figures of one run besides errors and voltages: reference (Fig. 2),
disturbance (Fig. 3), Legendre coefficients (Fig. 6), the estimator and every
other logged controller state; and :func:`result_figures`, all of them."""

from __future__ import annotations

from matplotlib.figure import Figure

from ..result import Result
from ..signals import SIGNALS
from ..task_space import result_task_space
from .errors import error_figure, error_view_figures, unit_groups
from .finish import finish
from .labels import controller_title, symbol, units_text
from .style import joints_figure, lines_legend, look, new_figure, plot, style, xlabel_bottom
from .task import task_figure
from .voltages import voltage_figure

#: Signals of the plant, the reference and the voltages (everything else a controller logged).
PLANT_SIGNALS = frozenset(SIGNALS)


def reference_figure(result: Result) -> Figure:
    """q_d(t) of eq. (31) (paper Fig. 2): one axis per joint unit."""
    with style():
        groups = unit_groups(result, "q_d")
        fig, axes = new_figure(len(groups))
        for ax, (unit, joints) in zip(axes[:, 0], groups, strict=True):
            for i in joints:
                plot(
                    ax,
                    result.t,
                    result["q_d"][:, i],
                    label=result.joint_names[i],
                    **look(i, result.n),
                )
            ax.set_ylabel(f"$q_d$ [{unit}]")
        lines_legend(fig, axes, "Reference trajectory $q_d$, eq. (31)")
        xlabel_bottom(fig, axes)
        return fig


def disturbance_figure(result: Result) -> Figure:
    """d(t) [V] entering the voltage equation (3) (paper Fig. 3)."""
    ylabel = f"$d$ [{units_text(result.units['d'])}]"
    return joints_figure(result, result["d"], ylabel, "External disturbance $d$, eq. (3)")


def coefficient_look(k: int, count: int) -> dict:
    """The look of coefficient k of ``count``: a shade of one sequential colour map
    (dark to light) with its own dash and marker, so that the joints' colours of the
    other figures keep their one meaning."""
    from matplotlib import colormaps

    shade = colormaps["cividis"](0.85 * k / max(count - 1, 1))
    return {**look(k, count), "color": shade}


def legendre_figure(result: Result, name: str = "P_hat") -> Figure:
    """Legendre coefficients P_hat (one column per joint, eqs. 14-16 and the
    corrected law of eq. 23) (paper Fig. 6): one axis per joint, one line per
    coefficient p_0..p_m."""
    with style():
        P = result[name]  # (N, m+1, n)
        fig, axes = new_figure(result.n)
        unit = result.units[name][0]
        terms = P.shape[1]
        for i, ax in enumerate(axes[:, 0]):
            for k in range(terms):
                plot(
                    ax,
                    result.t,
                    P[:, k, i],
                    label=rf"$\hat p_{{{k}}}$",
                    **coefficient_look(k, terms),
                )
            ax.set_ylabel(rf"$\hat P$ [{unit}]")
            ax.set_title(result.joint_names[i])
        lines_legend(fig, axes, "Legendre coefficients $\\hat P$, eqs. (14)-(16)", min(6, terms))
        xlabel_bottom(fig, axes)
        return fig


def states_figure(result: Result, names: list[str], title: str) -> Figure:
    """Per-joint internal states of shape (N, n): one axis per state, one line per joint."""
    with style():
        fig, axes = new_figure(len(names))
        for ax, name in zip(axes[:, 0], names, strict=True):
            units = result.units.get(name, ["-"] * result.n)
            for i, joint in enumerate(result.joint_names):
                plot(ax, result.t, result[name][:, i], label=joint, **look(i, result.n))
            ax.set_ylabel(f"{symbol(name)} [{units_text(units)}]")
        lines_legend(fig, axes, title)
        xlabel_bottom(fig, axes)
        return fig


def state_matrix_figure(result: Result, name: str) -> Figure:
    """A state with several values per joint, shape (N, k, n): one axis per joint."""
    with style():
        X = result[name].reshape(len(result.t), -1, result.n)
        fig, axes = new_figure(result.n)
        units = result.units.get(name, ["-"] * result.n)
        for i, ax in enumerate(axes[:, 0]):
            for k in range(X.shape[1]):
                plot(ax, result.t, X[:, k, i], label=f"{name}[{k}]", **look(k, X.shape[1]))
            ax.set_ylabel(f"{symbol(name)} [{units[i]}]")
            ax.set_title(result.joint_names[i])
        title = f"{controller_title(result.controller)}: {name}"
        lines_legend(fig, axes, title, min(4, X.shape[1]))
        xlabel_bottom(fig, axes)
        return fig


def controller_states(result: Result) -> list[str]:
    """The internal states a controller logged: the signals its class declares in
    ``logged`` (or, for a controller not registered in this process, every
    signal that is not a plant or reference one)."""
    from ...controllers import REGISTRY

    cls = REGISTRY.get(result.controller)
    logged = None if cls is None else set(cls.logged)
    return [k for k in result.signals if k not in PLANT_SIGNALS and (logged is None or k in logged)]


def result_figures(result: Result) -> dict[str, Figure]:
    """Every figure of one run, name -> Figure (see the package docstring)."""
    from ...controllers.asmc import ASMC  # its Legendre estimator has figures of its own

    figs = {
        "reference": reference_figure(result),
        "disturbance": disturbance_figure(result),
        "errors": error_figure(result),
        "voltages": voltage_figure(result),
    }
    states = controller_states(result)
    title = controller_title(result.controller)
    if result.controller == ASMC.name and "P_hat" in states:
        figs["legendre"] = legendre_figure(result)
        est: list[str] = [k for k in ("eps_hat", "rho_hat") if k in states]
        if est:
            figs["estimator"] = states_figure(result, est, f"Adaptive estimates, {title}")
        states = [k for k in states if k not in ("P_hat", *est)]
    per_joint = [k for k in states if result[k].ndim == 2]
    if per_joint:
        figs["states"] = states_figure(result, per_joint, f"Controller states, {title}")
    for k in states:
        if result[k].ndim > 2:
            figs[f"state_{k}"] = state_matrix_figure(result, k)
    from .drive import drive_figures  # theta - q and T, when the plant had them

    figs.update(drive_figures(result))
    task = result_task_space(result)  # a frame's path (trajectory: {type: cartesian})
    figs.update(error_view_figures(result))
    d = result["d"] if "d" in result.signals else None
    with style():
        figs = {name: finish(fig, result.t, d) for name, fig in figs.items()}
    if task is not None:  # not a time axis: x is a position
        figs["task_path"] = task_figure(task)
    return figs
