"""Tables of the page "Gain tuning", from real runs of ``voltage-asmc tune``.

    python docs/gen/tune.py [--quick] [--out DIR]

Runs ``voltage-asmc tune configs/tune-scara.yaml --jobs 2`` (and, in full mode, the
same study serially with ``--jobs 1``), reads ``trials.csv``, then simulates the tuned
``best.yaml`` and the config's own gains for the full ``simulation.duration``. Writes
``tune_study.md`` (the baseline and the best trial) and ``tune_check.md`` (the tuned
gains against the paper's on the full run: the IAE, the steady RMS error outside the
pulse's response, the disturbance peak error, the voltage and the chattering).

``--quick`` tunes a copy of the config with 4 trials of 2 s runs and checks on 3 s runs.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import yaml
from _common import (
    ROOT,
    ensure_src_on_path,
    fmt,
    generator_main,
    joint_values,
    md_table,
    provenance,
    run_cli,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

CONFIG = ROOT / "configs" / "tune-scara.yaml"
QUICK_NOTE = "4 trials of 2 s runs, checked on 3 s runs"
#: the normalised cost terms of trials.csv
TERMS = ("iae", "effort", "chattering")
#: the metrics of the check table, in its order
CHECKED = (
    "iae",
    "steady_rms_error",
    "disturbance_peak_error",
    "rms_voltage",
    "chattering",
    "max_abs_voltage",
)


def config_file(folder: Path, quick: bool) -> Path:
    """The tuning config, or (quick) a shortened copy with absolute paths."""
    if not quick:
        return CONFIG
    data = yaml.safe_load(CONFIG.read_text())
    if "base" in data:  # the config extends another one, relative to its own folder
        data["base"] = str((CONFIG.parent / data["base"]).resolve())
    else:
        data["robot"]["urdf"] = str((CONFIG.parent / data["robot"]["urdf"]).resolve())
    data["output"] = {"dir": str(folder / "scara")}
    data["simulation"] = {**data.get("simulation", {}), "duration": 3.0}
    data["metrics"] = {**data.get("metrics", {}), "steady_after": 1.0}
    data["tune"].update(trials=4, duration=2.0, startup_trials=2)
    copy = folder / CONFIG.name
    copy.write_text(yaml.safe_dump(data, sort_keys=False))
    return copy


def run_tune(config: Path, out: Path, jobs: int) -> tuple[list[dict[str, str]], float]:
    """``voltage-asmc tune CONFIG --jobs N --out OUT``; (rows of trials.csv, wall [s])."""
    args = ["tune", str(config), "--jobs", str(jobs), "--out", str(out)]
    return run_cli(args, out / "trials.csv")


def _number(text: str) -> float | None:
    """A number of trials.csv (None: empty or not finite)."""
    value = float(text) if text else math.nan
    return value if math.isfinite(value) else None


def gain_keys(rows: list[dict[str, str]]) -> list[str]:
    return [k for k in rows[0] if k.startswith("controller.")]


def trials_of(rows: list[dict[str, str]], keys: list[str]) -> list[dict]:
    """The rows of trials.csv as records: number, gains (in the order of ``keys``), the
    normalised terms, cost, state and baseline."""
    return [
        {
            "number": int(r["number"]),
            "gains": [_number(r[k]) for k in keys],
            **{term: _number(r[term]) for term in TERMS},
            "cost": _number(r["cost"]),
            "state": r["state"],
            "baseline": r["baseline"] == "true",
        }
        for r in rows
    ]


def result_metrics(result: va.Result) -> dict[str, list[float | None]]:
    """The metrics of :data:`CHECKED` of a run, per joint (None: not available)."""
    return {key: joint_values(result.metrics[key]) for key in CHECKED}


def measure(quick: bool, out: Path) -> dict:
    """The study (``--jobs 2``, and in full mode ``--jobs 1``): its trials and wall [s];
    then the check: the metrics of the tuned and the config's own gains on the full run,
    its duration and steady_after [s]."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        config = config_file(folder, quick)
        rows, wall = run_tune(config, folder / "tune", 2)
        serial, serial_wall = ([], None) if quick else run_tune(config, folder / "serial", 1)
        keys = gain_keys(rows)
        cfg = va.load_config(config)
        tuned = va.simulate(va.load_config(folder / "tune" / "best.yaml"))
        paper = va.simulate(cfg)
    return {
        "gain_keys": keys,
        "trials": trials_of(rows, keys),
        "wall_s": wall,
        "serial_trials": trials_of(serial, keys),
        "serial_wall_s": serial_wall,
        "check": {
            "duration_s": cfg.simulation.duration,
            "steady_after_s": cfg.metrics.steady_after,
            "paper": result_metrics(paper),
            "tuned": result_metrics(tuned),
        },
    }


def best_trial(trials: list[dict]) -> dict:
    ok = [t for t in trials if t["state"] == "ok" and t["cost"] is not None]
    return min(ok, key=lambda t: (t["cost"], t["number"]))


def study_table(keys: list[str], trials: list[dict], serial: list[dict]) -> str:
    base = next(t for t in trials if t["baseline"])
    best = best_trial(trials)
    head = ["gains", "trial", *(k.removeprefix("controller.") for k in keys)]
    head += ["IAE", "effort", "chattering", "cost J"]

    def line(label: str, trial: dict) -> list[str]:
        cells = [label, str(trial["number"]), *(f"{g:.4g}" for g in trial["gains"])]
        cells += [fmt(trial[term]) for term in TERMS]
        cost = fmt(trial["cost"], 4)
        return cells + [f"**{cost}**" if trial is best else cost]

    table = [line("the config's own (baseline)", base)]
    table.append(line("best, `--jobs 2`", best))
    if serial:
        table.append(line("best, `--jobs 1`", best_trial(serial)))
    note = (
        "\nIAE, effort and chattering are the joint means of the terms divided by the "
        "baseline's (so 1 at the baseline); J is their weighted sum.\n"
    )
    return md_table(head, table) + note


def check_table(check: dict) -> str:
    def joints(values: list[float | None]) -> str:
        return " / ".join(fmt(v) for v in values)

    rows = []
    for label, key in (("the paper's", "paper"), ("tuned (best.yaml)", "tuned")):
        m = check[key]
        rows.append([label, *(joints(m[k]) for k in CHECKED)])
    steady = f"t ≥ {check['steady_after_s']:g} s outside the pulse's response"
    head = [
        "gains",
        "IAE joint1 / 2 / 3",
        f"steady RMS error, {steady} [rad / rad / m]",
        "disturbance peak error [rad / rad / m]",
        "rms_voltage [V]",
        "chattering [V/s]",
        "max abs(U) [V]",
    ]
    peaks = [v for key in ("paper", "tuned") for v in check[key]["disturbance_peak_error"]]
    absent = " n/a: no pulse acts before the run ends." if None in peaks else ""
    return md_table(head, rows) + (
        f"\nUnits of the errors: rad (joints 1-2) and m (joint 3); IAE in rad s and m s.{absent}\n"
    )


def render(data: dict) -> dict[str, str]:
    trials, serial = data["trials"], data["serial_trials"]
    what = f"{len(trials)} trials, {data['wall_s']:.0f} s wall with `--jobs 2`"
    if data["serial_wall_s"] is not None:
        what += f", {data['serial_wall_s']:.0f} s with `--jobs 1`"
    cmd = "voltage-asmc tune configs/tune-scara.yaml --jobs 2"
    study = study_table(data["gain_keys"], trials, serial)
    study += "\n" + provenance(what + ".", cmd, data, QUICK_NOTE)

    check = data["check"]
    duration = check["duration_s"]
    what = f"`simulate` of best.yaml and of the config's own gains, {duration:g} s each."
    cmd = "voltage-asmc simulate results/scara-tune/best.yaml"
    text = check_table(check) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return {"tune_study.md": study, "tune_check.md": text}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
