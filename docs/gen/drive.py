"""The table of the drive effects (page "Beyond the paper"), from real runs.

    python docs/gen/drive.py [--quick] [--out DIR]

``voltage-asmc compare configs/scara.yaml`` (the proposed controller, the SMC and the
DSMC with the config's gains) on the rigid plant and with each drive effect of
``plant:`` switched on, one at a time: the benchmark scenarios ``elastic`` (joint1's
mode at 14 Hz), ``stiction`` and ``hot-motor`` (R 30 % above R_20 all run). Writes
``beyond_drive.md``. ``--quick`` shortens every run to 3 s (steady window from 1 s).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from _common import (
    ROOT,
    ensure_src_on_path,
    generator_main,
    joint_values,
    md_table,
    per_joint,
    provenance,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402
from voltage_asmc.config.drive import COPPER_ALPHA  # noqa: E402

SCARA = ROOT / "configs" / "scara.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]
#: T(0) = T_amb [degC] at which R = 1.3 R_20: 20 + 0.3 / alpha, alpha = 0.00393 /K
HOT = 96.34
SCENARIOS = {
    "rigid": [],
    "elastic": ["plant.elasticity.stiffness=1.3e4"],
    "stiction": ["plant.friction_static=15.0", "plant.friction_coulomb=10.0"],
    "hot-motor": [
        "plant.thermal.capacity=20.0",
        "plant.thermal.resistance=3.0",
        f"plant.thermal.ambient={HOT}",
        f"plant.thermal.initial={HOT}",
    ],
}


def effect(result: va.Result) -> tuple[str, list[float | None]]:
    """("deflection", max |theta - q|) (elastic), or ("resistance", R(T)/R_20 at the
    end) (hot), or ("", [])."""
    if "theta" in result.signals:
        return "deflection", joint_values(np.abs(result["theta"] - result["q"]).max(axis=0))
    if "T" in result.signals:
        return "resistance", joint_values(1.0 + COPPER_ALPHA * (result["T"][-1] - 20.0))
    return "", []


def measure(quick: bool, out: Path) -> dict:
    """One record per scenario and controller, the scenarios' overrides, the wall [s]."""
    start = time.perf_counter()
    extra = QUICK if quick else []
    rows = []
    for scenario, sets in SCENARIOS.items():
        runs = va.run_comparison(va.load_config(SCARA, overrides=sets + extra))
        for name, result in runs.items():
            met = result.metrics
            kind, effects = effect(result)
            rows.append(
                {
                    "scenario": scenario,
                    "controller": name,
                    "steady_rms_error": joint_values(met["steady_rms_error"]),
                    "disturbance_peak_error": joint_values(met["disturbance_peak_error"]),
                    "saturation_fraction": joint_values(met["saturation_fraction"]),
                    "effect": kind,
                    "effect_values": effects,
                }
            )
    # a list, in the table's order (the data file sorts the keys of a dict)
    scenarios = [{"name": k, "overrides": v} for k, v in SCENARIOS.items()]
    return {"rows": rows, "scenarios": scenarios, "wall_s": time.perf_counter() - start}


def effect_column(row: dict) -> str:
    """max |theta - q| (elastic), or R(T)/R_20 at the end (hot), or '-'."""
    digits = {"deflection": 3, "resistance": 4}.get(row["effect"])
    return per_joint(row["effect_values"], digits) if digits else "-"


def render(data: dict) -> dict[str, str]:
    rows = [
        [
            r["scenario"],
            r["controller"],
            per_joint(r["steady_rms_error"]),
            per_joint(r["disturbance_peak_error"]),
            per_joint(r["saturation_fraction"], 2),
            effect_column(r),
        ]
        for r in data["rows"]
    ]
    head = [
        "scenario",
        "controller",
        "steady_rms_error [rad, rad, m]",
        "disturbance_peak_error",
        "saturated share",
        "max abs(theta - q) / R(T_end)/R_20",
    ]
    text = md_table(head, rows) + (
        "\nJoint1 / joint2 / joint3; the steady window is t >= metrics.steady_after, outside "
        "the pulse's response; disturbance_peak_error is the largest abs(e) in that response. "
        "Overrides of each scenario as `--set` of `voltage-asmc compare configs/scara.yaml`: "
        + "; ".join(
            f"{s['name']}: `{' '.join(s['overrides']) or '(none)'}`" for s in data["scenarios"]
        )
        + ".\n"
    )
    what = f"{len(rows)} runs of the SCARA, {data['wall_s']:.0f} s wall for the table."
    cmd = "python docs/gen/drive.py"
    return {"beyond_drive.md": text + "\n" + provenance(what, cmd, data, "3 s runs")}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
