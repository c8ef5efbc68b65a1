"""Tables of the page "Beyond the paper", from real runs of configs/scara.yaml.

    python docs/gen/beyond.py [--quick] [--out DIR]

Each table is a set of ``voltage_asmc.simulate`` runs of configs/scara.yaml with
``--set``-style overrides (the same as ``voltage-asmc simulate configs/scara.yaml
--set ...``). Writes ``beyond_bases.md``, ``beyond_terms.md``, ``beyond_switching.md``,
``beyond_sensors.md``, ``beyond_payload.md`` and ``beyond_delay.md``.

``--quick`` shortens every run to 3 s (steady window from 1 s, the payload event at 1 s).
"""

from __future__ import annotations

import sys
import time
import timeit
from collections.abc import Sequence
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
from voltage_asmc.controllers.basis import make_basis  # noqa: E402

SCARA = ROOT / "configs" / "scara.yaml"
PAYLOAD = ROOT / "configs" / "scara-payload.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]
QUICK_NOTE = "3 s runs, steady window from 1 s"
SMC = '"controller={type: smc}"'


def run(overrides: Sequence[str], quick: bool, config=SCARA) -> va.Result:
    extra = QUICK if quick else []
    cfg = va.load_config(config, overrides=[o.strip('"') for o in overrides] + extra)
    return va.simulate(cfg)


def command(overrides: Sequence[str], config: str = "configs/scara.yaml") -> str:
    sets = " ".join(f"--set {o}" for o in overrides)
    return f"voltage-asmc simulate {config} {sets}".strip()


def metrics(result: va.Result, *keys: str) -> dict[str, list[float | None]]:
    """{key: per-joint values} of the run's metrics ``keys``."""
    return {key: joint_values(result.metrics[key]) for key in keys}


# ------------------------------------------------------------------ bases


def basis_cost(name: str, terms: int, calls: int = 20_000) -> float:
    """Mean cost of one Basis.evaluate call, in place [us]."""
    basis = make_basis(name, terms, np.pi / 14)
    out = np.empty(basis.size)
    times = np.linspace(0.0, 28.0, calls)
    best = min(timeit.repeat(lambda: [basis.evaluate(t, out) for t in times], number=1, repeat=3))
    return best / calls * 1e6


def measure_bases(quick: bool) -> dict:
    cases = [
        ("legendre (m = 4)", "legendre", 4),
        ("chebyshev (m = 4)", "chebyshev", 4),
        ("fourier (2 harmonics)", "fourier", 2),
    ]
    rows = []
    for label, name, terms in cases:
        r = run([f"controller.basis={name}", f"controller.terms={terms}"], quick)
        rows.append(
            {
                "label": label,
                **metrics(r, "steady_rms_error", "rms_voltage", "chattering"),
                "basis_cost_us": basis_cost(name, terms),
            }
        )
    return {"rows": rows}


def render_bases(data: dict) -> str:
    rows = [
        [
            r["label"],
            per_joint(r["steady_rms_error"]),
            per_joint(r["rms_voltage"]),
            per_joint(r["chattering"]),
            f"{r['basis_cost_us']:.1f}",
        ]
        for r in data["rows"]
    ]
    head = [
        "basis",
        "steady_rms_error joint1 / 2 / 3",
        "rms_voltage [V]",
        "chattering [V/s]",
        "basis cost [us/sample]",
    ]
    return md_table(head, rows)


def measure_terms(quick: bool) -> dict:
    rows = []
    for m_ in (0, 1, 2, 3, 4, 6, 8):
        r = run([f"controller.terms={m_}"], quick)
        keys = ("steady_rms_error", "steady_max_error", "chattering")
        rows.append({"terms": m_, "default": m_ == 4, **metrics(r, *keys)})
    return {"rows": rows}


def render_terms(data: dict) -> str:
    rows = [
        [
            f"{r['terms']}" + (" (default)" if r["default"] else ""),
            per_joint(r["steady_rms_error"]),
            per_joint(r["steady_max_error"]),
            per_joint(r["chattering"]),
        ]
        for r in data["rows"]
    ]
    head = [
        "terms m (zeta_0..zeta_m)",
        "steady_rms_error joint1 / 2 / 3",
        "steady_max_error",
        "chattering [V/s]",
    ]
    return md_table(head, rows)


# ------------------------------------------------------------------ switching


def measure_switching(quick: bool) -> dict:
    cases = [
        ("sign (eq. 32)", []),
        ("sat, phi = 0.005", ["controller.switching=sat", "controller.phi=0.005"]),
        ("sat, phi = 0.02", ["controller.switching=sat", "controller.phi=0.02"]),
        ("sat, phi = 0.1", ["controller.switching=sat", "controller.phi=0.1"]),
        ("tanh, phi = 0.02", ["controller.switching=tanh", "controller.phi=0.02"]),
    ]
    rows = []
    for label, sets in cases:
        r = run([SMC, *sets], quick)
        rows.append({"label": label, **metrics(r, "chattering", "steady_rms_error")})
    return {"rows": rows}


def render_switching(data: dict) -> str:
    rows = [
        [r["label"], per_joint(r["chattering"], 2), per_joint(r["steady_rms_error"], 2)]
        for r in data["rows"]
    ]
    head = ["SMC switching", "chattering [V/s] joint1 / 2 / 3", "steady_rms_error joint1 / 2 / 3"]
    return md_table(head, rows)


# ------------------------------------------------------------------ sensors


def velocity_error(result: va.Result, after: float) -> list[float | None]:
    """rms of q_dot_meas - q_dot for t >= after, per joint ([] without a velocity
    estimate)."""
    if "q_dot_meas" not in result.signals:
        return []
    late = result.t >= after
    diff = result["q_dot_meas"][late] - result["q_dot"][late]
    return joint_values(np.sqrt(np.mean(diff**2, axis=0)))


COARSE = ["sensors.counts_per_rev=4096", "sensors.metres_per_count=1e-5"]
FINE = ["sensors.counts_per_rev=131072", "sensors.metres_per_count=1e-6"]
FILTERED = ["sensors.velocity=filtered", "sensors.filter_time_constant=0.002"]
LEVANT = ["sensors.velocity=levant", "sensors.levant_L=20", "sensors.levant_substeps=4"]
NOISE = ["sensors.noise_std=1e-5"]


def measure_sensors(quick: bool) -> dict:
    cases = [
        ("ideal (the paper)", []),
        ("4096 counts/rev, 10 um/count, velocity measured", COARSE),
        ("same encoder, `filtered`, tau = 2 ms", COARSE + FILTERED),
        ("same encoder, `levant`, L = 20, 4 substeps", COARSE + LEVANT),
        ("2^17 counts/rev, 1 um/count, `filtered`, tau = 2 ms", FINE + FILTERED),
        ("2^17 counts/rev, 1 um/count, `levant`, L = 20, 4 substeps", FINE + LEVANT),
        ("noise 1e-5 rad or m, `filtered`, tau = 2 ms", NOISE + FILTERED),
        ("noise 1e-5 rad or m, `levant`, L = 20, 4 substeps", NOISE + LEVANT),
    ]
    rows = []
    for label, sets in cases:
        r = run(sets, quick)
        after = r.config["metrics"]["steady_after"]
        rows.append(
            {
                "label": label,
                **metrics(r, "steady_rms_error", "rms_voltage", "chattering"),
                "velocity_error": velocity_error(r, after),
            }
        )
    return {"rows": rows}


def render_sensors(data: dict) -> str:
    rows = [
        [
            r["label"],
            per_joint(r["steady_rms_error"]),
            per_joint(r["rms_voltage"]),
            per_joint(r["chattering"], 2),
            per_joint(r["velocity_error"], 2) if r["velocity_error"] else "0",
        ]
        for r in data["rows"]
    ]
    head = [
        "sensors",
        "steady_rms_error joint1 / 2 / 3",
        "rms_voltage [V]",
        "chattering [V/s]",
        "rms of q_dot_meas - q_dot (steady window)",
    ]
    return md_table(head, rows) + "\n" + f"Example: `{command(COARSE + FILTERED)}`\n"


# ------------------------------------------------------------------ payload


def after_event(result: va.Result, t0: float) -> dict[str, list[float | None]]:
    """RMS and max of abs(e) and max abs(U) for t >= t0, per joint."""
    late = result.t >= t0
    e = np.abs(result["q_d"][late] - result["q"][late])
    return {
        "rms_error": joint_values(np.sqrt(np.mean(e**2, axis=0))),
        "max_abs_error": joint_values(np.max(e, axis=0)),
        "max_abs_voltage": joint_values(np.max(np.abs(result["U"][late]), axis=0)),
    }


def measure_payload(quick: bool) -> dict:
    extra = QUICK if quick else []
    t0 = 1.0 if quick else 14.0
    nominal = va.run_comparison(va.load_config(SCARA, overrides=extra))
    at = ["plant.payload.time=1"] if quick else []
    loaded = va.run_comparison(va.load_config(PAYLOAD, overrides=extra + at))
    rows = []
    for name in ("asmc", "smc", "dsmc"):
        for label, runs in (("nominal", nominal), ("+ 2 kg", loaded)):
            rows.append({"controller": name, "plant": label, **after_event(runs[name], t0)})
    return {"event_s": t0, "rows": rows}


def render_payload(data: dict) -> str:
    keys = ("rms_error", "max_abs_error", "max_abs_voltage")
    rows = [[r["controller"], r["plant"], *(per_joint(r[k]) for k in keys)] for r in data["rows"]]
    head = [
        "controller",
        "plant",
        "rms error [rad, rad, m]",
        "max abs(e) [rad, rad, m]",
        "max abs(U) [V]",
    ]
    text = md_table(head, rows)
    return text + (
        f"\nAll after the event (t >= {data['event_s']:g} s), joint1 / joint2 / joint3; "
        "computed from the logged q, q_d and U of `voltage-asmc compare "
        "configs/scara-payload.yaml` and `voltage-asmc compare configs/scara.yaml`.\n"
    )


# ------------------------------------------------------------------ input delay


def measure_delay(quick: bool) -> dict:
    cases = [
        ("asmc", 0.0),
        ("asmc", 0.001),
        ("asmc", 0.002),
        ("asmc", 0.005),
        ("asmc", 0.010),
        ("asmc", 0.020),
        ("asmc", 0.050),
        ("smc", 0.0),
        ("smc", 0.002),
        ("smc", 0.005),
        ("dsmc", 0.0),
        ("dsmc", 0.005),
        ("dsmc", 0.020),
    ]
    rows = []
    for name, seconds in cases:
        sets = [f'"controller={{type: {name}}}"', f"simulation.input_delay={seconds:g}"]
        r = run(sets, quick)
        keys = ("steady_rms_error", "rms_voltage", "saturation_fraction", "chattering")
        rows.append({"controller": name, "input_delay_s": seconds, **metrics(r, *keys)})
    return {"rows": rows}


def render_delay(data: dict) -> str:
    rows = []
    for r in data["rows"]:
        sat = r["saturation_fraction"]
        voltage = per_joint(r["rms_voltage"])
        if any(sat):
            voltage += (
                " (saturated " + " / ".join(f"{100 * s:.0f}" for s in sat) + " % of the time)"
            )
        seconds = r["input_delay_s"]
        label = "0" if seconds == 0 else f"{seconds * 1e3:g} ms"
        steady = per_joint(r["steady_rms_error"])
        rows.append([r["controller"], label, steady, voltage, per_joint(r["chattering"], 2)])
    head = [
        "controller",
        "input_delay",
        "steady_rms_error joint1 / 2 / 3",
        "rms_voltage [V]",
        "chattering [V/s]",
    ]
    return md_table(head, rows)


# ------------------------------------------------------------------ main

#: fragment -> (measure, render, what the provenance line says, the command it gives)
TABLES = {
    "beyond_bases.md": (
        measure_bases,
        render_bases,
        "Three runs of configs/scara.yaml, one per basis; basis cost: `Basis.evaluate` "
        "timed over 20,000 calls (best of 3).",
        command(["controller.basis=fourier", "controller.terms=2"]),
    ),
    "beyond_terms.md": (
        measure_terms,
        render_terms,
        "The proposed controller on configs/scara.yaml with m + 1 Legendre terms.",
        command(["controller.terms=6"]),
    ),
    "beyond_switching.md": (
        measure_switching,
        render_switching,
        "The paper's SMC on configs/scara.yaml with each switching function.",
        command([SMC, "controller.switching=sat", "controller.phi=0.1"]),
    ),
    "beyond_sensors.md": (
        measure_sensors,
        render_sensors,
        "The proposed controller on configs/scara.yaml with each sensor model.",
        command(COARSE + FILTERED),
    ),
    "beyond_payload.md": (
        measure_payload,
        render_payload,
        "Each controller on the nominal plant and with the 2 kg payload.",
        "voltage-asmc compare configs/scara-payload.yaml",
    ),
    "beyond_delay.md": (
        measure_delay,
        render_delay,
        "Each controller on configs/scara.yaml with the input delay.",
        command(["simulation.input_delay=0.01"]),
    ),
}


def measure(quick: bool, out: Path) -> dict:
    """{"tables": {fragment: what its study measured, with its wall [s]}}."""
    tables = {}
    for name, (study, *_) in TABLES.items():
        start = time.perf_counter()
        data = study(quick)
        tables[name] = {**data, "wall_s": time.perf_counter() - start}
    return {"tables": tables}


def render(data: dict) -> dict[str, str]:
    out = {}
    for name, (_, table, what, cmd) in TABLES.items():
        measured = data["tables"][name]
        text = table(measured)
        what = f"{what} {measured['wall_s']:.0f} s wall for the table."
        out[name] = text + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return out


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
