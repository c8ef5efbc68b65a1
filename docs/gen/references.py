"""The table of the page "References": the shipped point-to-point and task-space configs.

    python docs/gen/references.py [--quick] [--out DIR]

Runs ``voltage_asmc.simulate`` on configs/scara.yaml (the paper's reference, for
scale), configs/scara-ptp.yaml (a quintic pick-and-place cycle) and
configs/ur5-circle.yaml (the UR5's tool on a circle, resolved by IK), the
same runs as ``voltage-asmc simulate <config>``, and writes ``references.md``: the
feasibility check (the highest back-EMF K_hat |q_d_dot| against U_max), the joint
tracking errors (the RMS over the run, and ``steady_max_error``: the max abs(e) in the
steady window outside the disturbance's response) and, for the circle, the tool's
distance from the path asked for.

``--quick`` shortens each run to 3 s.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from _common import (
    ROOT,
    ensure_src_on_path,
    fmt,
    generator_main,
    joint_values,
    md_table,
    per_joint,
    provenance,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

CONFIGS = ["scara.yaml", "scara-ptp.yaml", "ur5-circle.yaml"]
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]


def run(name: str, quick: bool) -> dict:
    """One config's run: the feasibility check's worst joint, the errors, the walls."""
    cfg = va.load_config(ROOT / "configs" / name, QUICK if quick else [])
    start = time.perf_counter()
    setup = va.build(cfg)
    built = time.perf_counter() - start
    (emf,) = [c for c in setup.checks if c.details.get("check") == "back_emf"]
    worst = int(np.argmax(emf.details["ratio"]))
    result = va.simulate(setup)
    m = result.metrics
    task = "task_frame" in m
    return {
        "config": name,
        "type": cfg.trajectory.type,
        "peak_back_emf_V": float(emf.details["peak_back_emf_V"][worst]),
        "U_max_V": float(emf.details["U_max_V"][worst]),
        "worst_joint": emf.details["joints"][worst],
        "rms_error": joint_values(m["rms_error"]),
        "steady_max_error": joint_values(m["steady_max_error"]),
        "task_frame": m["task_frame"] if task else "",
        "task_error_rms_m": float(m["task_error_rms_m"]) if task else None,
        "task_error_max_m": float(m["task_error_max_m"]) if task else None,
        "build_wall_s": built,
        "run_wall_s": float(m["wall_time_s"]),
    }


def measure(quick: bool, out: Path) -> dict:
    """One record per config (:func:`run`), and the wall of all of them [s]."""
    start = time.perf_counter()
    runs = [run(name, quick) for name in CONFIGS]
    return {"runs": runs, "wall_s": time.perf_counter() - start}


def row(r: dict) -> list[str]:
    task = "-"
    if r["task_frame"]:
        task = (f"{r['task_frame']}: {fmt(1e3 * r['task_error_rms_m'])} / "
                f"{fmt(1e3 * r['task_error_max_m'])}")  # fmt: skip
    return [
        f"`configs/{r['config']}`",
        r["type"],
        f"{fmt(r['peak_back_emf_V'])} V of {fmt(r['U_max_V'])} V ({r['worst_joint']})",
        per_joint(r["rms_error"]),
        per_joint(r["steady_max_error"]),
        task,
        f"{r['build_wall_s']:.1f} / {r['run_wall_s']:.1f}",
    ]


def render(data: dict) -> dict[str, str]:
    head = [
        "config",
        "type",
        "highest back-EMF K̂ q̇_d (feasibility)",
        "RMS error [rad, m]",
        "max steady error, t ≥ 5 s outside the disturbance [rad, m]",
        "tool from the path, RMS / max [mm]",
        "build / run wall [s]",
    ]
    text = md_table(head, [row(r) for r in data["runs"]], "llrrrrr")
    what = f"`voltage-asmc simulate` of each config; {data['wall_s']:.0f} s wall."
    cmd = "python docs/gen/references.py"
    return {"references.md": text + "\n" + provenance(what, cmd, data, "3 s runs")}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
