"""Tables and figure of the page "What each adaptive term does", from real runs.

    python docs/gen/ablation.py [--quick] [--out DIR]

The proposed controller on configs/scara.yaml (the paper's gains) with one adaptive term
switched off at a time: rho_hat (eta = 0, eq. 29), eps_hat (vartheta = 0, eq. 27), and
P_hat reduced to Psi = [1] (terms = 0, one coefficient p_0 per joint), the last both with
theta = 750 and with theta scaled so that the mean loop gain theta |Psi|^2 over a period of
x = sin(omega0 t) is the full law's. Then the number of Legendre terms m with theta so
normalised. Writes ``ablation_terms.md``, ``ablation_estimates.md``,
``ablation_gain.md`` and the figure ``docs/img/ablation_estimates.png``.

``--quick`` shortens every run to 3 s (steady window from 1 s).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from _common import (
    GENERATED,
    ROOT,
    ensure_src_on_path,
    fmt,
    generator_main,
    md_table,
    per_joint,
    provenance,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402
from voltage_asmc.controllers.basis import make_basis  # noqa: E402
from voltage_asmc.sim.stability.regressor import psi_squared_mean  # noqa: E402

SCARA = ROOT / "configs" / "scara.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]
QUICK_NOTE = "3 s runs, steady window from 1 s"
#: the docs' figures (docs/generated/ is not part of the site: its fragments are included)
FIGURES = ROOT / "docs" / "img"


def figure_path(out: Path, name: str) -> Path:
    """docs/img/<name> for the docs' own fragments, else beside the fragments in ``out``."""
    folder = FIGURES if out.resolve() == GENERATED.resolve() else out
    folder.mkdir(parents=True, exist_ok=True)
    return folder / name


THETA, M = 750.0, 4
OMEGA0 = np.pi / 14


def mean_gain(m: int) -> float:
    """Mean of |Psi|^2 over a period for m + 1 Legendre terms of x = sin(omega0 t)."""
    return psi_squared_mean(make_basis("legendre", m, OMEGA0))


def normalised_theta(m: int) -> float:
    """theta with the full law's mean loop gain: 750 mean|Psi_4|^2 / mean|Psi_m|^2."""
    return THETA * mean_gain(M) / mean_gain(m)


def run(overrides: list[str], quick: bool) -> va.Result:
    return va.simulate(va.load_config(SCARA, overrides + (QUICK if quick else [])))


def command(overrides: list[str]) -> str:
    sets = (f"--set {o}" for o in overrides)
    return " ".join(["voltage-asmc simulate configs/scara.yaml", *sets])


def _cases() -> list[tuple[str, list[str]]]:
    theta0 = normalised_theta(0)
    return [
        ("full law (paper's gains)", []),
        ("rho_hat off (eta = 0)", ["controller.eta=0"]),
        ("eps_hat off (vartheta = 0)", ["controller.vartheta=0"]),
        ("Psi = [1] (terms = 0), theta = 750", ["controller.terms=0"]),
        (
            f"Psi = [1], theta = {theta0:.4g} (mean loop gain kept)",
            ["controller.terms=0", f"controller.theta={theta0:.6g}"],
        ),  # fmt: skip
    ]


def joint_values(values) -> list[float | None]:
    """Per-joint values as data: None for a metric the run cannot give (NaN, e.g. the
    disturbance's peak error of a run that ends before the pulse)."""
    return [None if math.isnan(v) else float(v) for v in values]


def joints(values: list[float | None]) -> str:
    """:func:`per_joint` of stored values ('n/a' for None, as for NaN)."""
    return per_joint([math.nan if v is None else v for v in values])


def case_data(label: str, overrides: list[str], r: va.Result) -> dict:
    """A run of the first table: its label, overrides and per-joint metrics."""
    keys = ("steady_rms_error", "steady_max_error", "disturbance_peak_error", "chattering")
    metrics = {k: joint_values(r.metrics[k]) for k in keys}
    return {"label": label, "overrides": overrides, "metrics": metrics}


def estimates(full: va.Result) -> list[dict]:
    """The estimates of the full law per joint: rho_hat and eps_hat at the end, max
    abs(Y_hat), p_0 where x = sin(omega0 t) = +1 and -1 (7 s and 21 s; None when the run
    is shorter)."""
    t = full.t
    rows = []
    for j, joint in enumerate(full.joint_names):
        p0 = full["P_hat"][:, 0, j]
        at = {f"p0_{s:g}s": float(p0[np.searchsorted(t, s)]) if t[-1] >= s else None
              for s in (7.0, 21.0)}  # fmt: skip
        rows.append({"joint": joint, "rho_hat_end": float(full["rho_hat"][-1, j]),
                     "eps_hat_end": float(full["eps_hat"][-1, j]),
                     "Y_hat_max": float(np.max(np.abs(full["Y_hat"][:, j]))), **at})  # fmt: skip
    return rows


def gain_runs(quick: bool) -> tuple[list[dict], float]:
    """The number of terms m with theta normalised to the full law's mean loop gain, and
    with theta = 750 (the loop gain then grows with m); the wall time [s]."""
    rows, start = [], time.perf_counter()
    for m in (0, 1, 2, 4, 6, 8):
        theta = normalised_theta(m)
        fixed = run([f"controller.terms={m}"], quick).metrics
        norm = run([f"controller.terms={m}", f"controller.theta={theta:.6g}"], quick).metrics
        rows.append(
            {
                "m": m,
                "mean_gain": mean_gain(m),
                "theta": theta,
                "steady_rms_error_fixed": joint_values(fixed["steady_rms_error"]),
                "steady_rms_error_normalised": joint_values(norm["steady_rms_error"]),
            }
        )
    return rows, time.perf_counter() - start


def figure(runs: dict[str, va.Result], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    full = runs["full law (paper's gains)"]
    single = runs["Psi = [1] (terms = 0), theta = 750"]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.0), sharex=True, constrained_layout=True)
    panels = [("rho_hat", "rho_hat [V]"), ("eps_hat", "eps_hat [V]"), ("P_hat", "p_0 [V]")]
    late = full.t >= 0.5  # the y range without the first half second's transient
    for ax, (key, label) in zip(axes, panels, strict=True):
        values = []
        for j, joint in enumerate(full.joint_names):
            y = full[key][:, 0, j] if key == "P_hat" else full[key][:, j]
            ax.plot(full.t, y, lw=1.2, color=f"C{j}", label=f"{joint}, full law")
            values.append(y[late])
            if key == "P_hat":
                y1 = single[key][:, 0, j]
                ax.plot(single.t, y1, lw=1.0, ls="--", color=f"C{j}", label=f"{joint}, Psi = [1]")
                values.append(y1[single.t >= 0.5])
        lo, hi = float(np.min(np.concatenate(values))), float(np.max(np.concatenate(values)))
        pad = 0.08 * (hi - lo or 1.0)
        ax.set_ylim(lo - pad, hi + pad)
        ax.axvspan(10, 12, color="0.9", zorder=0)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[2].legend(ncol=2, fontsize=7)
    axes[-1].set_xlabel("t [s] (grey: the disturbance pulse; y range from t = 0.5 s)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def measure(quick: bool, out: Path) -> dict:
    """The five runs of the first table (and the figure from them), the full law's
    estimates, the twelve runs of the terms table."""
    start = time.perf_counter()
    runs = {label: run(sets, quick) for label, sets in _cases()}
    wall = time.perf_counter() - start
    full = runs["full law (paper's gains)"]
    figure(runs, figure_path(out, "ablation_estimates.png"))
    gain, gain_wall = gain_runs(quick)
    return {
        "cases": [case_data(label, sets, runs[label]) for label, sets in _cases()],
        "cases_wall_s": wall,
        "estimates": estimates(full),
        "pulse": float(full.config["disturbance"]["amplitude"]),
        "gain": gain,
        "gain_wall_s": gain_wall,
    }


def terms_table(cases: list[dict]) -> str:
    rows = []
    for case in cases:
        mt = case["metrics"]
        keys = ("steady_rms_error", "steady_max_error", "disturbance_peak_error", "chattering")
        rows.append([case["label"], *(joints(mt[k]) for k in keys)])
    head = ["law", "steady_rms_error [rad, rad, m]", "steady_max_error",
            "disturbance_peak_error", "chattering [V/s]"]  # fmt: skip
    return md_table(head, rows)


def estimates_table(rows: list[dict], pulse: float) -> str:
    cells = []
    for r in rows:
        p0 = [fmt(r[k]) if r[k] is not None else "-" for k in ("p0_7s", "p0_21s")]
        cells.append([r["joint"], fmt(r["rho_hat_end"]), fmt(r["eps_hat_end"]),
                      fmt(r["Y_hat_max"]), *p0])  # fmt: skip
    head = ["joint", "rho_hat at the end [V]", "eps_hat at the end [V]", "max abs(Y_hat) [V]",
            "p_0 at 7 s [V]", "p_0 at 21 s [V]"]  # fmt: skip
    return md_table(head, cells, "lrrrrr") + f"\nThe pulse is {pulse:g} V on every motor.\n"


def gain_table(gain: list[dict]) -> str:
    rows = [[r["m"], fmt(r["mean_gain"]), fmt(r["theta"]),
             joints(r["steady_rms_error_fixed"]), joints(r["steady_rms_error_normalised"])]
            for r in gain]  # fmt: skip
    head = ["m", "mean abs(Psi)^2", "theta normalised", "steady_rms_error, theta = 750",
            "steady_rms_error, theta normalised"]  # fmt: skip
    return md_table(head, rows, "rrrll")


def render(data: dict) -> dict[str, str]:
    cases = data["cases"]
    cmds = "; ".join(f"`{command(c['overrides'])}`" for c in cases[1:])
    what = (
        f"The proposed controller on configs/scara.yaml, {len(cases)} runs "
        f"({data['cases_wall_s']:.0f} s wall)."
    )
    terms = terms_table(cases) + "\n" + provenance(what, cmds.strip("`"), data, QUICK_NOTE)
    what = "The estimator states of the full law's run above."
    line = provenance(what, command(cases[0]["overrides"]), data, QUICK_NOTE)
    estimates = estimates_table(data["estimates"], data["pulse"]) + "\n" + line
    gain = data["gain"]
    what = (
        f"The proposed controller with m + 1 Legendre terms, {2 * len(gain)} runs "
        f"({data['gain_wall_s']:.0f} s wall)."
    )
    theta6 = next(r["theta"] for r in gain if r["m"] == 6)
    cmd = command(["controller.terms=6", f"controller.theta={theta6:.6g}"])
    return {
        "ablation_terms.md": terms,
        "ablation_estimates.md": estimates,
        "ablation_gain.md": gain_table(gain) + "\n" + provenance(what, cmd, data, QUICK_NOTE),
    }


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
