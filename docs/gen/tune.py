"""Tables of the page "Gain tuning", from real runs of ``voltage-asmc tune``.

    python docs/gen/tune.py [--quick] [--out DIR]

Runs ``voltage-asmc tune configs/tune-scara.yaml --jobs 2`` (and, in full mode, the
same study serially with ``--jobs 1``), reads ``trials.csv``, then simulates the tuned
``best.yaml`` and the config's own gains for the full ``simulation.duration``. Writes
``tune_study.md`` (the baseline and the best trial) and ``tune_check.md`` (the tuned
gains against the paper's on the full run).

``--quick`` tunes a copy of the config with 4 trials of 2 s runs and checks on 3 s runs.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import yaml
from _common import (
    ROOT,
    ensure_src_on_path,
    fmt,
    md_table,
    parser,
    per_joint,
    provenance,
    run_cli,
    write,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

CONFIG = ROOT / "configs" / "tune-scara.yaml"
QUICK_NOTE = "4 trials of 2 s runs, checked on 3 s runs"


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


def best_row(rows: list[dict[str, str]]) -> dict[str, str]:
    ok = [r for r in rows if r["state"] == "ok" and r["cost"]]
    return min(ok, key=lambda r: (float(r["cost"]), int(r["number"])))


def gain_keys(rows: list[dict[str, str]]) -> list[str]:
    return [k for k in rows[0] if k.startswith("controller.")]


def study_table(rows: list[dict[str, str]], serial=None) -> str:
    keys = gain_keys(rows)
    base = next(r for r in rows if r["baseline"] == "true")
    best = best_row(rows)
    head = ["gains", "trial", *(k.removeprefix("controller.") for k in keys)]
    head += ["IAE", "effort", "chattering", "cost J"]

    def line(label, row):
        cells = [label, row["number"], *(f"{float(row[k]):.4g}" for k in keys)]
        cells += [fmt(float(row[t]), 3) for t in ("iae", "effort", "chattering")]
        return cells + [
            f"**{fmt(float(row['cost']), 4)}**" if row is best else fmt(float(row["cost"]), 4)
        ]

    table = [line("the config's own (baseline)", base)]
    table.append(line("best, `--jobs 2`", best))
    if serial is not None:
        sbest = best_row(serial)
        table.append(line("best, `--jobs 1`", sbest))
    note = (
        "\nIAE, effort and chattering are the joint means of the terms divided by the "
        "baseline's (so 1 at the baseline); J is their weighted sum.\n"
    )
    return md_table(head, table) + note


def check_table(tuned: va.Result, paper: va.Result) -> str:
    rows = []
    for label, r in (("the paper's", paper), ("tuned (best.yaml)", tuned)):
        rows.append(
            [
                label,
                per_joint(r.metrics["iae"]),
                per_joint(r.metrics["rms_error_steady"]),
                per_joint(r.metrics["rms_voltage"]),
                per_joint(r.metrics["chattering"]),
                per_joint(r.metrics["max_abs_voltage"]),
            ]
        )
    head = [
        "gains",
        "IAE joint1 / 2 / 3",
        "rms_error_steady",
        "rms_voltage [V]",
        "chattering [V/s]",
        "max abs(U) [V]",
    ]
    return md_table(head, rows) + (
        "\nUnits of the errors: rad (joints 1-2) and m (joint 3); IAE in rad s and m s.\n"
    )


def main(argv: list[str] | None = None) -> int:
    args = parser(__doc__.splitlines()[0]).parse_args(argv)
    quick = args.quick
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        config = config_file(folder, quick)
        rows, wall = run_tune(config, folder / "tune", 2)
        serial, serial_wall = (None, None) if quick else run_tune(config, folder / "serial", 1)
        cfg = va.load_config(config)
        trials = len(rows)
        what = f"{trials} trials, {wall:.0f} s wall with `--jobs 2`"
        if serial_wall is not None:
            what += f", {serial_wall:.0f} s with `--jobs 1`"
        cmd = "voltage-asmc tune configs/tune-scara.yaml --jobs 2"
        text = study_table(rows, serial)
        write(
            args.out, "tune_study.md", text + "\n" + provenance(what + ".", cmd, quick, QUICK_NOTE)
        )

        tuned = va.simulate(va.load_config(folder / "tune" / "best.yaml"))
        paper = va.simulate(cfg)
        duration = cfg.simulation.duration
        what = f"`simulate` of best.yaml and of the config's own gains, {duration:g} s each."
        cmd = "voltage-asmc simulate results/scara-tune/best.yaml"
        text = check_table(tuned, paper)
        write(args.out, "tune_check.md", text + "\n" + provenance(what, cmd, quick, QUICK_NOTE))
    return 0


if __name__ == "__main__":
    sys.exit(main())
