"""Table and figure of the sample period Ts on the page "Comparison with the baselines".

    python docs/gen/sampling.py [--quick] [--out DIR] [--sweep DIR]

Runs ``voltage-asmc sweep configs/sweep-sampling.yaml`` (the proposed controller and the
SMC of eq. (32) at Ts = 0.1, 0.2, 0.5, 1 and 2 ms, RK4 step 0.1 ms) through the command
line and reads its sweep.csv; then the SMC at Ts = 1 ms with one plant figure changed at a
time (the inductance L, the link masses, Gamma) to measure what sets its steady error.
Writes ``sampling_ratios.md``, ``sampling_cause.md`` and the figure ``docs/img/sampling.png``.

The SMC's sliding variable cannot stay closer to zero than one sample's switch allows:
a switch of U by 2 Gamma changes the joint acceleration by about 2 Gamma / a (a of
voltage_asmc.sim.stability.linear, the true gain from volts to q_ddot, not eq. (7)'s 1),
so s moves by about Gamma Ts / a per sample and e = s / lambda in steady state. The
tables give rms(e) a lambda / (Gamma Ts), which that account says stays of order one.

``--quick`` shortens every run to 3 s (steady window from 1 s); ``--sweep DIR`` reads the
sweep.csv of a finished ``voltage-asmc sweep configs/sweep-sampling.yaml --out DIR``
instead of running it again.
"""

from __future__ import annotations

import argparse
import csv
import functools
import subprocess
import sys
import tempfile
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
from voltage_asmc.sim import build  # noqa: E402
from voltage_asmc.sim.stability.linear import joint_plants  # noqa: E402

SCARA = ROOT / "configs" / "scara.yaml"
SWEEP = "configs/sweep-sampling.yaml"
QUICK = ["simulation.duration=3", "metrics.steady_after=1"]
QUICK_NOTE = "3 s runs, steady window from 1 s"
#: the docs' figures (docs/generated/ is not part of the site: its fragments are included)
FIGURES = ROOT / "docs" / "img"


def figure_path(out: Path, name: str) -> Path:
    """docs/img/<name> for the docs' own fragments, else beside the fragments in ``out``."""
    folder = FIGURES if out.resolve() == GENERATED.resolve() else out
    folder.mkdir(parents=True, exist_ok=True)
    return folder / name


JOINTS = ["joint1", "joint2", "joint3"]
GAMMA, LAMBDA = 10.0, 10.0  # the SMC's gains in configs/scara.yaml


def run_sweep(out: Path, quick: bool) -> list[dict]:
    """``voltage-asmc sweep configs/sweep-sampling.yaml --out OUT``; the rows of sweep.csv."""
    cmd = [sys.executable, "-m", "voltage_asmc.cli", "sweep", SWEEP, "--out", str(out)]
    cmd += ["--jobs", "2", *(a for o in (QUICK if quick else []) for a in ("--set", o))]
    env = {"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin", "COLUMNS": "200"}
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    with open(out / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


def per_ts(rows: list[dict]) -> dict[float, dict[str, dict[str, np.ndarray]]]:
    """Ts -> controller -> metric -> per-joint values."""
    out: dict = {}
    for row in rows:
        if row["status"] != "ok":
            raise SystemExit(f"run {row['run_id']} failed: {row['error']}")
        Ts = float(row["simulation.control_period"])
        metrics = {}
        for key in ("steady_rms_error", "steady_max_error", "chattering"):
            metrics[key] = np.array([float(row[f"{key}_{j}"]) for j in JOINTS])
        out.setdefault(Ts, {})[row["controller.type"]] = metrics
    return dict(sorted(out.items()))


def _range(values) -> str:
    lo, hi = float(np.min(values)), float(np.max(values))
    return fmt(lo) if fmt(lo) == fmt(hi) else f"{fmt(lo)} to {fmt(hi)}"


def band(rms: np.ndarray, a: np.ndarray, Ts: float, gamma=GAMMA) -> np.ndarray:
    """rms(e) a lambda / (Gamma Ts): the SMC's steady error in units of one sample's switch."""
    return rms * a * LAMBDA / (gamma * Ts)


def by_ts(sweep: list[dict]) -> dict[float, dict[str, dict[str, np.ndarray]]]:
    """The stored records of the sweep as :func:`per_ts` gives them."""
    return {
        r["Ts"]: {
            name: {key: np.asarray(values) for key, values in metrics.items()}
            for name, metrics in r["controllers"].items()
        }
        for r in sweep
    }


def ratios_table(data: dict, a: np.ndarray) -> str:
    rows = []
    for Ts, runs in data.items():
        smc, asmc = runs["smc"], runs["asmc"]
        rows.append([
            f"{Ts * 1e3:g}",
            _range(smc["steady_rms_error"] / asmc["steady_rms_error"]),
            _range(smc["steady_max_error"] / asmc["steady_max_error"]),
            _range(smc["chattering"] / asmc["chattering"]),
            per_joint(smc["steady_rms_error"]),
            per_joint(asmc["steady_rms_error"]),
            per_joint(band(smc["steady_rms_error"], a, Ts), 2),
        ])  # fmt: skip
    head = ["Ts [ms]", "steady_rms_error SMC / proposed", "steady_max_error SMC / proposed",
            "chattering SMC / proposed", "SMC steady_rms_error", "proposed steady_rms_error",
            "SMC rms(e) a lambda / (Gamma Ts)"]  # fmt: skip
    return md_table(head, rows, "rllllll")


CAUSES = [
    ("the paper's SMC (L/R = 0.79 ms)", []),
    ("L / 10 (L/R = 0.079 ms)", ["motors.L=0.0001"]),
    ("link masses x 4 (a larger)", ["plant.mass_scale=4"]),
    ("Gamma = 5", ["controller.gamma=5"]),
]


def cause_runs(quick: bool) -> tuple[list[dict], float]:
    """The SMC at Ts = 1 ms, RK4 step 0.1 ms as in the sweep (R/L x step = 1.26 with L/10,
    inside RK4's stable range), one plant figure or gain changed at a time: per run its
    label, a, Gamma and steady_rms_error per joint; the wall time [s]."""
    rows, start = [], time.perf_counter()
    for label, sets in CAUSES:
        overrides = ["controller={type: smc}", "simulation.step=0.0001", *sets]
        setup = build(va.load_config(SCARA, overrides + (QUICK if quick else [])))
        a, gamma = joint_plants(setup).a, setup.controller.gamma
        rms = va.simulate(setup).metrics["steady_rms_error"]
        rows.append({"label": label, "a": [float(v) for v in a],
                     "gamma": [float(v) for v in np.broadcast_to(gamma, np.shape(a))],
                     "steady_rms_error": [float(v) for v in rms]})  # fmt: skip
    return rows, time.perf_counter() - start


def cause_table(causes: list[dict]) -> str:
    rows = []
    base = None
    for run in causes:
        a, gamma = np.asarray(run["a"]), np.asarray(run["gamma"])
        rms = np.asarray(run["steady_rms_error"])
        base = rms if base is None else base
        rows.append([run["label"], per_joint(a), per_joint(rms), per_joint(rms / base, 2),
                     per_joint(band(rms, a, 1e-3, gamma), 2)])  # fmt: skip
    head = ["SMC at Ts = 1 ms", "a [V s^2/rad, V s^2/m]", "steady_rms_error",
            "against the paper's SMC", "rms(e) a lambda / (Gamma Ts)"]  # fmt: skip
    return md_table(head, rows)


def figure(data: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    Ts = np.array(list(data)) * 1e3
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(7.5, 3.2), constrained_layout=True)
    for j, joint in enumerate(JOINTS):
        smc = np.array([data[t]["smc"]["steady_rms_error"][j] for t in data])
        asmc = np.array([data[t]["asmc"]["steady_rms_error"][j] for t in data])
        ax1.loglog(Ts, smc, "o-", color=f"C{j}", label=f"SMC {joint}")
        ax1.loglog(Ts, asmc, "s--", color=f"C{j}", label=f"proposed {joint}")
        ratio = np.array([data[t]["smc"]["chattering"][j] / data[t]["asmc"]["chattering"][j]
                          for t in data])  # fmt: skip
        ax2.loglog(Ts, smc / asmc, "o-", color=f"C{j}", label=f"steady rms error, {joint}")
        ax2.loglog(Ts, ratio, "^:", color=f"C{j}", label=f"chattering, {joint}")
    ax2.axhline(1.0, color="0.5", lw=0.8)
    ax1.set(xlabel="Ts [ms]", ylabel="steady_rms_error [rad | m]")
    ax2.set(xlabel="Ts [ms]", ylabel="SMC / proposed")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def measure(quick: bool, out: Path, sweep: Path | None = None) -> dict:
    """The sweep (or the sweep.csv in ``sweep``) per Ts and controller, the figure from
    it, a at q0, and the four runs of the SMC."""
    start = time.perf_counter()
    if sweep is not None:  # a finished `voltage-asmc sweep configs/sweep-sampling.yaml`
        with open(sweep / "sweep.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        wall = sum(float(r["wall_time_s"]) for r in rows)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            rows = run_sweep(Path(tmp) / "sweep", quick)
        wall = time.perf_counter() - start
    data = per_ts(rows)
    figure(data, figure_path(out, "sampling.png"))
    records = [
        {
            "Ts": Ts,
            "controllers": {
                name: {key: [float(v) for v in values] for key, values in metrics.items()}
                for name, metrics in runs.items()
            },
        }
        for Ts, runs in data.items()
    ]
    a = joint_plants(build(va.load_config(SCARA))).a
    causes, causes_wall = cause_runs(quick)
    return {
        "sweep": records,
        "sweep_runs": len(rows),
        "sweep_wall_s": wall,
        "a": [float(v) for v in a],
        "causes": causes,
        "causes_wall_s": causes_wall,
    }


def render(data: dict) -> dict[str, str]:
    a = np.asarray(data["a"])
    what = (f"From `sweep.csv` of {data['sweep_runs']} runs ({data['sweep_wall_s']:.0f} s of "
            f"run time); ratios per joint, range over joints; a = {per_joint(a)} V s^2/rad "
            "from the plant at q0.")  # fmt: skip
    suffix = " " + " ".join(f"--set {o}" for o in QUICK) if data["quick"] else ""
    cmd = f"voltage-asmc sweep {SWEEP}{suffix}"
    ratios = ratios_table(by_ts(data["sweep"]), a) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    what = f"{len(data['causes'])} runs of the SMC ({data['causes_wall_s']:.0f} s wall)."
    cmd = 'voltage-asmc simulate configs/scara.yaml --set "controller={type: smc}" ' \
          "--set simulation.step=0.0001 --set motors.L=0.0001"  # fmt: skip
    cause = cause_table(data["causes"]) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return {"sampling_ratios.md": ratios, "sampling_cause.md": cause}


def main(argv: list[str] | None = None) -> int:
    # --sweep is this generator's own option; generator_main takes the others
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--sweep", type=Path)
    args, rest = ap.parse_known_args(argv)
    return generator_main(__doc__, functools.partial(measure, sweep=args.sweep), render, rest)


if __name__ == "__main__":
    sys.exit(main())
