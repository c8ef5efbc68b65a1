"""Tables of the linearised stability condition on the page "Equations as implemented".

    python docs/gen/stability.py [--quick] [--out DIR]

The pre-run stability check (voltage_asmc.sim.stability) of the proposed controller on
configs/scara.yaml as shipped and with the link masses x 20 (``plant.mass_scale=20``),
with the paper's gains and with lambda = 2, and what the runs then do.

Then the voltage-level baselines (vcs, tde, ladrc, fat, ctc) with their default gains on the
same SCARA: their sampled-loop check and a 6 s run each. Writes ``stability_check.md``
and ``stability_baselines.md``.

``--quick`` shortens every run to 3 s (steady window from 1 s).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from _common import ROOT, ensure_src_on_path, fmt, generator_main, md_table, provenance

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402
from voltage_asmc.sim import build  # noqa: E402

SCARA = ROOT / "configs" / "scara.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]
QUICK_NOTE = "3 s runs, steady window from 1 s"
CASES = [
    ("paper's SCARA", []),
    ("link masses x 20", ["plant.mass_scale=20"]),
    ("link masses x 20, lambda = 2", ["plant.mass_scale=20", "controller.lambda=2"]),
]
BASELINES = ["vcs", "tde", "ladrc", "fat", "ctc"]


def finite(x: float) -> float | None:
    """``x``, or None for an infinite figure (no bound, no decay)."""
    return float(x) if math.isfinite(x) else None


def cases(quick: bool) -> tuple[list[dict], float]:
    """Per case its label and, per joint, the check's figures (a, lambda, c, k,
    g = theta max|Psi|^2 + vartheta [V/rad], the two sides, lambda_max) and the run's
    steady_max_error and saturated share; the wall time [s]."""
    out, start = [], time.perf_counter()
    for label, sets in CASES:
        setup = build(va.load_config(SCARA, sets + (QUICK if quick else [])))
        checks = [c for c in setup.checks if c.kind == "stability"]
        metrics = va.simulate(setup).metrics
        joints = []
        for j, check in enumerate(checks):
            d = check.details
            joints.append({
                "joint": d["joint"], "passed": check.passed,
                **{k: float(d[k]) for k in ("a", "lambda", "c", "k", "g", "lhs", "rhs")},
                "lambda_max": finite(d["lambda_max"]),
                "steady_max_error": float(metrics["steady_max_error"][j]),
                "saturation_fraction": float(metrics["saturation_fraction"][j]),
            })  # fmt: skip
        out.append({"label": label, "joints": joints})
    return out, time.perf_counter() - start


def baselines(quick: bool) -> tuple[list[dict], float]:
    """Each baseline's check per joint, and its run: the std of the voltage's steps over
    the last second (a ringing loop swings from sample to sample) and the saturated share;
    the wall time [s]."""
    out, start = [], time.perf_counter()
    duration = 3.0 if quick else 6.0
    for name in BASELINES:
        sets = [f"controller={{type: {name}}}", f"simulation.duration={duration:g}",
                f"metrics.steady_after={duration / 2:g}"]  # fmt: skip
        setup = build(va.load_config(SCARA, sets))
        result = va.simulate(setup)
        late = result.t > duration - 1.0
        swing = np.std(np.diff(result["U"][late], axis=0), axis=0)
        joints = []
        for j, check in enumerate(c for c in setup.checks if c.kind == "stability"):
            d = check.details
            joints.append({
                "joint": d["joint"], "passed": check.passed, "summary": check.summary,
                "spectral_radius": float(d["spectral_radius"]),
                "slowest_time_constant": finite(d["slowest_time_constant"]),
                "swing": float(swing[j]),
                "saturation_fraction": float(result.metrics["saturation_fraction"][j]),
            })  # fmt: skip
        out.append({"controller": name, "duration": duration, "joints": joints})
    return out, time.perf_counter() - start


def measure(quick: bool, out: Path) -> dict:
    """The three cases of the proposed controller and the five baselines."""
    checked, check_wall = cases(quick)
    others, baselines_wall = baselines(quick)
    return {
        "cases": checked,
        "cases_wall_s": check_wall,
        "baselines": others,
        "baselines_wall_s": baselines_wall,
    }


def check_table(cases: list[dict]) -> str:
    rows = []
    for case in cases:
        for j, d in enumerate(case["joints"]):
            lambda_max = d["lambda_max"]
            rows.append([
                case["label"] if j == 0 else "", d["joint"], fmt(d["a"]),
                fmt(d["a"] * d["lambda"]), fmt(d["c"] + d["lambda"] + d["k"]), fmt(d["lhs"]),
                fmt(d["rhs"]), "passed" if d["passed"] else "**failed**",
                fmt(lambda_max) if lambda_max is not None else "none",
                fmt(d["steady_max_error"]), f"{100 * d['saturation_fraction']:.0f} %",
            ])  # fmt: skip
    head = ["case", "joint", "a [V s^2/rad]", "a lambda", "c + lambda + k",
            "(c + lambda + k)(k lambda + g)", "a g lambda", "check", "lambda_max",
            "steady_max_error [rad, m]", "saturated"]  # fmt: skip
    return md_table(head, rows, "llrrrrrlrrr")


def baselines_table(baselines: list[dict]) -> str:
    rows = []
    for run in baselines:
        for j, d in enumerate(run["joints"]):
            tau = d["slowest_time_constant"]
            remedy = d["summary"].split("; ")[-1] if not d["passed"] else ""
            rows.append([
                f"`{run['controller']}`" if j == 0 else "", d["joint"],
                f"{d['spectral_radius']:.5f}", fmt(tau) if tau is not None else "-",
                "passed" if d["passed"] else f"**failed**: {remedy}",
                fmt(d["swing"]), f"{100 * d['saturation_fraction']:.0f} %",
            ])  # fmt: skip
    head = ["controller", "joint", "spectral radius", "slowest mode [s]", "check",
            "std of U steps, last 1 s [V]", "saturated"]  # fmt: skip
    return md_table(head, rows, "llrrlrr")


def render(data: dict) -> dict[str, str]:
    g = data["cases"][-1]["joints"][-1]["g"]  # the last check's (equal in the shipped configs)
    what = (
        "The check `voltage-asmc validate` prints, with g = theta max|Psi|^2 + vartheta = "
        f"{g:.5g} V/rad, and the runs of the three cases ({data['cases_wall_s']:.0f} s wall)."
    )
    cmd = "voltage-asmc simulate configs/scara.yaml --set plant.mass_scale=20"
    check = check_table(data["cases"]) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    what = (
        "The baselines' default gains on configs/scara.yaml, 6 s runs "
        f"({data['baselines_wall_s']:.0f} s wall)."
    )
    cmd = 'voltage-asmc validate configs/scara.yaml --set "controller={type: vcs}"'
    others = baselines_table(data["baselines"]) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return {"stability_check.md": check, "stability_baselines.md": others}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
