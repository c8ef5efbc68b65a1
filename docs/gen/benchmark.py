"""Tables of the page "Benchmark", from a real run of ``voltage-asmc benchmark``.

    python docs/gen/benchmark.py [--quick] [--out DIR]

Runs ``configs/benchmark.yaml`` through the command line (``--jobs 2``) and reads its
``leaderboard.json``:

* ``benchmark_leaderboard.md``: per scenario and robot, the controllers ranked by max |e|
  after the settle time, with the RMS error, the effort and the chattering;
* ``benchmark_findings.md``: what the leaderboard shows, in sentences computed from it: the
  winner of each scenario on each robot, and every place where the proposed controller
  (``asmc``) loses, to whom and by what factor;
* ``benchmark_timing.md``: the wall time of the whole command and its number of runs;
* ``benchmark_extended_*.md``: the same three for the scenarios that
  ``configs/benchmark-extended.yaml`` adds (drive effects, sample periods);
* ``benchmark_heatmap.png`` beside the fragments' folder (``docs/``): the report's heatmap.

``--quick`` runs the same file shortened: 2 s runs (the pulse from 1 s to 1.5 s, the
payload at 0.5 s) on the SCARA only.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

import yaml
from _common import ROOT, ensure_src_on_path, fmt, generator_main, md_table, provenance, run_timed

SPEC = ROOT / "configs" / "benchmark.yaml"
EXTENDED = ROOT / "configs" / "benchmark-extended.yaml"
QUICK_NOTE = "2 s runs on the SCARA only, the pulse from 1 s to 1.5 s, the payload at 0.5 s"
COMMAND = "voltage-asmc benchmark configs/benchmark.yaml"
PROPOSED = "asmc"


def quick_spec(folder: Path, source: Path = SPEC) -> Path:
    """A shipped benchmark file, shortened (see the module's docstring)."""
    spec = yaml.safe_load(source.read_text())
    if "base" in spec:  # the extended file: its base's robots, set and gains
        base = yaml.safe_load((source.parent / spec.pop("base")).read_text())
        spec = {**base, **spec, "scenarios": spec["scenarios"]}
    spec["robots"] = {  # the quick run takes the SCARA alone (--robots scara)
        name: str((SPEC.parent / file).resolve()) for name, file in spec["robots"].items()
    }
    spec.pop("out", None)
    spec["set"] = {**spec.get("set", {}), "simulation.duration": 2.0,
                   "metrics.steady_after": 0.5, "disturbance.start": 1.0,
                   "disturbance.width": 0.5}  # fmt: skip
    spec["settle"] = 0.2
    if isinstance(spec.get("gains"), str):
        spec["gains"] = str((SPEC.parent / spec["gains"]).resolve())
    for scenario in spec["scenarios"].values():
        if scenario and "plant.payload" in scenario:
            scenario["plant.payload"] = {**scenario["plant.payload"], "time": 0.5}
    path = folder / source.name
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def _value(row: dict, key: str) -> float:
    value = row.get(key)
    return math.nan if value is None else float(value)


def _cell(row: dict, key: str) -> str:
    value = _value(row, key)
    return fmt(value) if math.isfinite(value) else "-"


def ranked(rows: list[dict], robot: str, scenario: str) -> list[dict]:
    """The rows of one robot and scenario, best first; runs that did not finish last."""
    mine = [r for r in rows if r["robot"] == robot and r["scenario"] == scenario]
    return sorted(mine, key=lambda r: (not math.isfinite(_value(r, "max_error")),
                                       _value(r, "max_error")))  # fmt: skip


def leaderboard(rows: list[dict], robots: list[str], scenarios: list[str]) -> str:
    parts = []
    for scenario in scenarios:
        body = []
        for robot in robots:
            for rank, r in enumerate(ranked(rows, robot, scenario), start=1):
                done = r["status"] == "ok"
                body.append([robot, rank if done else "-", f"`{r['controller']}`",
                             _cell(r, "max_error"), _cell(r, "rms_error"),
                             _cell(r, "effort"), _cell(r, "chattering"),
                             _cell(r, "saturation_time"), r["status"]])  # fmt: skip
        head = ["robot", "rank", "controller", "max abs(e) after settle [rad, m]",
                "RMS e [rad, m]", "effort [V]", "chattering [V/s]", "saturated [s]",
                "status"]  # fmt: skip
        parts.append(f"#### {scenario}\n\n" + md_table(head, body, "lrlrrrrrl"))
    return "\n".join(parts)


def findings(rows: list[dict], robots: list[str], scenarios: list[str]) -> str:
    lines = []
    for scenario in scenarios:
        for robot in robots:
            order = [r for r in ranked(rows, robot, scenario) if r["status"] == "ok"]
            lost = [r["controller"] for r in ranked(rows, robot, scenario) if r["status"] != "ok"]
            if not order:
                lines.append(f"- **{scenario}, {robot}**: no controller finished.")
                continue
            best = order[0]
            text = f"- **{scenario}, {robot}**: `{best['controller']}` tracks best " \
                   f"(max abs(e) {fmt(_value(best, 'max_error'))})"  # fmt: skip
            mine = next((r for r in order if r["controller"] == PROPOSED), None)
            if mine is not None and mine is not best:
                factor = _value(mine, "max_error") / _value(best, "max_error")
                place = order.index(mine) + 1
                text += f"; the proposed `{PROPOSED}` is #{place}, {fmt(factor)}x its error"
            if lost:
                text += f"; did not finish: {', '.join(f'`{n}`' for n in lost)}"
            lines.append(text + ".")
    losses = []
    for scenario in scenarios:
        for robot in robots:
            for r in ranked(rows, robot, scenario):
                if r["controller"] != PROPOSED or r["status"] != "ok":
                    continue
                for other in ranked(rows, robot, scenario):
                    if other["status"] != "ok" or other is r:
                        continue
                    for key, what in (("effort", "voltage effort"),
                                      ("chattering", "chattering")):  # fmt: skip
                        a, b = _value(r, key), _value(other, key)
                        if b < a / 2:
                            losses.append((robot, scenario, other["controller"], what, a / b))
    if losses:
        worst: dict[tuple, tuple] = {}
        for robot, scenario, name, what, factor in losses:
            key = (name, what)
            if key not in worst or factor > worst[key][2]:
                worst[key] = (robot, scenario, factor)
        lines.append("")
        lines.append(
            f"Where `{PROPOSED}` spends more than twice another controller's voltage effort "
            "or chattering (the largest factor over every robot and scenario):"
        )
        for (name, what), (robot, scenario, factor) in sorted(worst.items()):
            lines.append(f"- `{name}`: {fmt(factor)}x lower {what} ({robot}, {scenario}).")
    return "\n".join(lines) + "\n"


def run_benchmark_cli(spec: Path, out: Path, extra: list[str]) -> tuple[list[dict], dict, float]:
    """``voltage-asmc benchmark SPEC --jobs 2 --out OUT [extra]``: (rows, the written
    ``benchmark.yaml``, wall [s])."""
    cmd = [sys.executable, "-m", "voltage_asmc.cli", "benchmark", str(spec),
           "--jobs", "2", "--out", str(out), *extra]  # fmt: skip
    _, wall = run_timed(cmd)
    rows = json.loads((out / "leaderboard.json").read_text())
    return rows, yaml.safe_load((out / "benchmark.yaml").read_text()), wall


#: the fields of a leaderboard row that the fragments show (figures: a number or None)
FIELDS = ("robot", "controller", "scenario", "status")
FIGURES = ("max_error", "rms_error", "effort", "chattering", "saturation_time")


def _record(row: dict) -> dict:
    """A leaderboard row as stored: its names and status, its figures (None: none)."""
    record = {k: row[k] for k in FIELDS}
    for key in FIGURES:
        value = _value(row, key)
        record[key] = value if math.isfinite(value) else None
    return record


def study(spec: Path, command: str, extra: list[str], out: Path) -> dict:
    """Run one benchmark file: its command, rows (leaderboard order), robots, scenarios,
    controllers and wall [s]."""
    rows, written, wall = run_benchmark_cli(spec, out, extra)
    return {
        "command": command,
        "rows": [_record(r) for r in rows],
        "robots": list(written["robots"]),
        "scenarios": list(written["scenarios"]),
        "controllers": list(written["controllers"]),
        "wall_s": wall,
    }


def measure(quick: bool, out: Path) -> dict:
    """Both benchmark files (``benchmark`` and ``benchmark_extended``, see the module's
    docstring); writes the heatmap of the first beside ``out``."""
    ensure_src_on_path()
    extended = yaml.safe_load(EXTENDED.read_text())["scenarios"]
    only = ["--scenarios", ",".join(extended)]
    part = ["--robots", "scara"] if quick else []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        spec = quick_spec(folder, SPEC) if quick else SPEC
        main_data = study(spec, COMMAND, part, folder / "benchmark")
        _heatmap(folder / "benchmark", spec, out.parent / "benchmark_heatmap.png")
        spec = quick_spec(folder, EXTENDED) if quick else EXTENDED
        command = f"voltage-asmc benchmark configs/benchmark-extended.yaml {' '.join(only)}"
        extended_data = study(spec, command, only + part, folder / "benchmark_extended")
    return {"benchmark": main_data, "benchmark_extended": extended_data}


def render(data: dict) -> dict[str, str]:
    fragments = {}
    for name in ("benchmark", "benchmark_extended"):
        part = data[name]
        rows, robots, scenarios = part["rows"], part["robots"], part["scenarios"]
        command = part["command"]
        note = provenance(f"`{command}` ({len(rows)} runs, `--jobs 2`).", command,
                          data, QUICK_NOTE)  # fmt: skip
        fragments[f"{name}_leaderboard.md"] = leaderboard(rows, robots, scenarios) + "\n" + note
        fragments[f"{name}_findings.md"] = findings(rows, robots, scenarios) + "\n" + note
        timing = md_table(["runs", "robots x controllers x scenarios", "wall [s]"],
                          [[len(rows), f"{len(robots)} x {len(part['controllers'])} x "
                            f"{len(scenarios)}", fmt(part["wall_s"])]], "rlr")  # fmt: skip
        fragments[f"{name}_timing.md"] = timing + "\n" + note
    return fragments


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


def _heatmap(out: Path, spec: Path, target: Path) -> None:
    """The report's heatmap (of the benchmark in ``out``) as a PNG for the page."""
    from voltage_asmc.results.figures.style import style
    from voltage_asmc.studies.benchmark_report import heatmap
    from voltage_asmc.studies.benchmark_spec import load_benchmark

    rows = json.loads((out / "leaderboard.json").read_text())
    bm = load_benchmark(spec, only={"robots": sorted({r["robot"] for r in rows})})
    target.parent.mkdir(parents=True, exist_ok=True)
    with style():
        heatmap(rows, bm).savefig(target, dpi=200)
    print(f"written {target}")


if __name__ == "__main__":
    sys.exit(main())
