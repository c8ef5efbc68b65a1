"""Tables of the page "Deploy to a drive": the C export against the Python controller.

    python docs/gen/export_c.py [--quick] [--render] [--out DIR]

* ``export_agreement.md``: on the run of configs/scara.yaml (28 s) with each exportable
  controller, the double and the float export against the Python controller: open loop
  (the logged run replayed through the compiled step: the largest difference of the
  applied voltage U [V] and relative to max |U|) and closed loop
  (``simulate --controller-backend c``: the largest difference of q [rad, m]), with the
  run's largest steady tracking error (``steady_max_error``: the steady window outside
  the disturbance's response) for scale;
* ``export_speed.md``: ``benchmarks/bench_export.py``: ns per ``vasmc_step`` (n = 3 and
  7), the share of a 1 kHz period, the object size, the ratio to the Python step.

``--quick`` shortens the runs to 3 s and runs the benchmark with ``--quick``.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _common import ROOT, ensure_src_on_path, fmt, generator_main, md_table, provenance, run_timed

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402
from voltage_asmc.controllers import Reference  # noqa: E402
from voltage_asmc.controllers.gains import with_controller  # noqa: E402
from voltage_asmc.export.backend import c_controller  # noqa: E402
from voltage_asmc.export.laws import exportable  # noqa: E402
from voltage_asmc.sim import build  # noqa: E402

BENCH = ROOT / "benchmarks" / "bench_export.py"
CONFIG = ROOT / "configs" / "scara.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]


def replay(controller, setup, result) -> np.ndarray:
    """The applied U of ``controller`` fed the logged inputs of every sample."""
    sig, t = result.signals, result.t
    jerk = setup.trajectory(t)[3]
    controller.reset()
    U = np.empty_like(sig["U"])
    for k, tk in enumerate(t):
        ref = Reference(sig["q_d"][k], sig["q_d_dot"][k], sig["q_d_ddot"][k], jerk[k])
        acc = sig["q_d_ddot"][k] - sig["e_ddot"][k] if controller.needs_acceleration else None
        Ia = sig["Ia"][k] if controller.needs_current else None
        controller.compute(tk, sig["q"][k], sig["q_dot"][k], ref, acc, Ia=Ia)
        U[k] = controller.applied
    return U


def agreement(name: str, quick: bool) -> list[dict]:
    """Records (double, float) of one controller on the SCARA run: the largest open-loop
    difference of U and max |U| of the run [V], the largest closed-loop difference of q
    and the run's largest steady_max_error [rad, m]."""
    setup = build(with_controller(va.load_config(CONFIG, QUICK if quick else []), name))
    python = va.simulate(setup)
    U, q = python.signals["U"], python.signals["q"]
    tracking = float(np.max(python.metrics["steady_max_error"]))
    rows = []
    for precision in ("double", "float"):
        c = c_controller(setup.controller, setup.motors.U_max, precision)
        dU = float(np.abs(replay(c, setup, python) - U).max())
        loop = build(with_controller(setup.config, name))
        loop.controller = c
        dq = float(np.abs(va.simulate(loop).signals["q"] - q).max())
        rows.append({"controller": name, "precision": precision, "max_abs_dU": dU,
                     "max_abs_U": float(np.abs(U).max()), "max_abs_dq": dq,
                     "steady_max_error": tracking})  # fmt: skip
    return rows


def agreement_table(rows: list[dict]) -> str:
    cells = [[f"`{r['controller']}`", r["precision"], fmt(r["max_abs_dU"], 2),
              fmt(r["max_abs_dU"] / r["max_abs_U"], 2), fmt(r["max_abs_dq"], 2),
              fmt(r["steady_max_error"], 2)] for r in rows]  # fmt: skip
    head = ["controller", "export", "open loop: max abs(dU) [V]", "relative to max abs(U)",
            "closed loop: max abs(dq) [rad, m]",
            "for scale: steady_max_error [rad, m]"]  # fmt: skip
    return md_table(head, cells, "llrrrr")


def speed_table(rows: list[dict]) -> str:
    cells = []
    for row in rows:
        d, f = row["double"], row["float"]
        static = d["size"]["data"] + d["size"]["bss"]
        cells.append([row["robot"], row["n"], f"`{row['controller']}`", fmt(d["ns_per_step"]),
                      fmt(f["ns_per_step"]), fmt(d["ns_per_step"] / 1e4, 2), d["size"]["text"],
                      f["size"]["text"], static, f"{row['python_over_c']:.0f}x"])  # fmt: skip
    head = ["robot", "n", "controller", "ns/step double", "ns/step float",
            "% of 1 ms (double)", "text [B] double", "text [B] float", "data + bss [B]",
            "Python / C"]  # fmt: skip
    return md_table(head, cells, "llrrrrrrrr")


def measure(quick: bool, out: Path) -> dict:
    """The agreement records of every exportable controller with their wall [s], and the
    benchmark's figures (its rows as a list of records, in its order) with its wall [s]."""
    start = time.perf_counter()
    rows = [r for name in exportable() for r in agreement(name, quick)]
    agreement_wall = time.perf_counter() - start
    duration = va.load_config(CONFIG, QUICK if quick else []).simulation.duration
    with tempfile.TemporaryDirectory() as tmp:
        out_json = Path(tmp) / "bench.json"
        cmd = [sys.executable, str(BENCH), "--json", str(out_json), *(["--quick"] if quick else [])]
        _, bench_wall = run_timed(cmd)
        report = json.loads(out_json.read_text())
    speed = []
    for key, row in report["rows"].items():
        robot, name = key.split("/")
        speed.append({"robot": robot, "controller": name, **row})
    bench = {k: report[k] for k in ("repeats", "passes", "duration_s", "cc")}
    return {
        "agreement": {"duration_s": duration, "rows": rows, "wall_s": agreement_wall},
        "speed": {**bench, "rows": speed, "wall_s": bench_wall},
    }


def render(data: dict) -> dict[str, str]:
    agree = data["agreement"]
    what = (f"The run of configs/scara.yaml ({agree['duration_s']:g} s) per controller,"
            f" Python and C, {agree['wall_s']:.0f} s wall.")  # fmt: skip
    cmd = "voltage-asmc simulate configs/scara.yaml --controller-backend c"
    agreement_md = agreement_table(agree["rows"]) + "\n" + provenance(what, cmd, data, "3 s runs")
    speed = data["speed"]
    what = (f"{speed['repeats']} repeats of {speed['passes']} replays of a "
            f"{speed['duration_s']:g} s logged run per export, compiled with "
            f"{Path(speed['cc']).name} -O2, {speed['wall_s']:.0f} s wall.")  # fmt: skip
    note = provenance(what, "python benchmarks/bench_export.py", data, "a 0.5 s run")
    return {
        "export_agreement.md": agreement_md,
        "export_speed.md": speed_table(speed["rows"]) + "\n" + note,
    }


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
