"""Tables of the page "Comparison with the baselines", from real runs of ``compare``.

    python docs/gen/comparison.py [--quick] [--render] [--out DIR]

Runs ``voltage-asmc compare configs/scara.yaml`` (and, in full mode, the same on
configs/ur5.yaml) through the command line, keeps the table it prints, and reads the
written result folders back to measure what the paper claims in Section V. Writes:

* ``comparison_scara.md``: the table ``compare`` prints, unedited;
* ``comparison_claims.md``: the paper's claims against the measured figures;
* ``comparison_dsmc.md``: why the DSMC never slides (the reaching condition of eq. 34);
* ``comparison_ur5.md``: the same ranking on the UR5 (full mode only).

``--quick`` shortens every run to 3 s (steady window from 1 s) and skips the UR5.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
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
    provenance,
)

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

QUICK = ["--set", "simulation.duration=3", "--set", "metrics.steady_after=1"]
NAMES = ("asmc", "smc", "dsmc")
#: the metrics of each run that the claims and the UR5 summary take (per joint)
CLAIMED = (
    "chattering",
    "steady_rms_error",
    "steady_max_error",
    "disturbance_peak_error",
    "max_abs_voltage",
    "saturation_fraction",
)
QUICK_NOTE = "3 s runs, steady window from 1 s, no UR5"


def run_compare(config: str, out: Path, quick: bool) -> str:
    """``voltage-asmc compare CONFIG --out OUT --no-plots``; returns what it prints."""
    cmd = [sys.executable, "-m", "voltage_asmc.cli", "compare", config, "--out", str(out)]
    cmd += ["--no-plots", *(QUICK if quick else [])]
    env = {"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin", "COLUMNS": "200"}
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    return done.stdout


def _array(values: list[float | None]) -> np.ndarray:
    """The stored per-joint values back as floats (None -> NaN)."""
    return np.asarray(values, dtype=float)


def _range(values) -> str:
    """min to max over joints; "n/a" if a run cannot give the metric (e.g. no
    disturbance in a quick run)."""
    if np.isnan(values).any():
        return "n/a"
    lo, hi = float(np.min(values)), float(np.max(values))
    return fmt(lo) if fmt(lo) == fmt(hi) else f"{fmt(lo)} to {fmt(hi)}"


def settle_time(result: va.Result, tol: float = 1e-3) -> np.ndarray:
    """Per joint, the last time before the disturbance at which |e| > tol [s]."""
    e = np.abs(result["q_d"] - result["q"])
    t = result.t
    start = result.config.get("disturbance", {}).get("start", t[-1])
    before = t < (start if isinstance(start, int | float) else np.min(start))
    out = []
    for j in range(e.shape[1]):
        above = np.nonzero(before & (e[:, j] > tol))[0]
        out.append(t[above[-1]] if above.size else 0.0)
    return np.asarray(out)


def dsmc_reaching(result: va.Result) -> dict:
    """The reaching condition of eq. (34), abs(delta1 Phi + Phi_dot) <= L, on the log.

    Phi = Y + d = U - q_ddot (eq. 7, U the applied voltage), with q_ddot and Phi_dot
    as central differences of the logged q_dot and Phi; from t = 1 s on. Returns delta1,
    L and one record per joint.
    """
    gains = result.config["controller"]
    delta1 = float(np.mean(gains["rho1"])) + float(np.mean(gains["b1"]))
    L = float(np.mean(gains["L"]))
    t = result.t
    q_ddot = np.gradient(result["q_dot"], t, axis=0)
    phi = result["U"] - q_ddot
    phi_dot = np.gradient(phi, t, axis=0)
    cond = np.abs(delta1 * phi + phi_dot)
    late = t >= 1.0
    sigma2 = result["sigma2"]
    flips = np.sum(np.diff(np.sign(sigma2), axis=0) != 0, axis=0)
    joints = []
    for j, joint in enumerate(result.joint_names):
        c = cond[late, j]
        joints.append(
            {
                "joint": joint,
                "rms_phi": float(np.sqrt(np.mean(phi[late, j] ** 2))),
                "median_condition": float(np.median(c)),
                "share_above_L": float(np.mean(c > L)),
                "max_abs_sigma2": float(np.max(np.abs(sigma2[late, j]))),
                "sign_changes_sigma2": int(flips[j]),
            }
        )
    return {"delta1": delta1, "L": L, "joints": joints}


def study(config: str, quick: bool) -> tuple[str, dict[str, va.Result], float]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "compare"
        start = time.perf_counter()
        table = run_compare(config, out, quick)
        wall = time.perf_counter() - start
        runs = {name: va.load_result(out / name) for name in NAMES}
    return table, runs, wall


def metrics_of(runs: dict[str, va.Result]) -> dict[str, dict[str, list[float | None]]]:
    """{controller: {metric: per-joint values}} of the metrics in CLAIMED."""
    return {n: {k: joint_values(runs[n].metrics[k]) for k in CLAIMED} for n in NAMES}


def measure(quick: bool, out: Path) -> dict:
    """The compare runs: the printed table, the claimed metrics of each controller, the
    settle times, the DSMC's reaching condition, the walls [s]; the UR5 (full mode) as a
    list of one record."""
    printed, runs, wall = study("configs/scara.yaml", quick)
    scara = {
        "printed": printed,
        "wall_s": wall,
        "duration_s": float(runs["asmc"].config["simulation"]["duration"]),
        "control_period_s": float(runs["asmc"].config["simulation"]["control_period"]),
        "U_max_min": float(np.min(runs["asmc"].config["motors"]["U_max"])),
        "metrics": metrics_of(runs),
        "settle_time_s": {n: settle_time(runs[n]).tolist() for n in ("asmc", "dsmc")},
        "dsmc_reaching": dsmc_reaching(runs["dsmc"]),
    }
    ur5 = []
    if not quick:
        _, runs, wall = study("configs/ur5.yaml", quick)
        ur5.append({"wall_s": wall, "metrics": metrics_of(runs)})
    return {"quick_args": QUICK if quick else [], "scara": scara, "ur5": ur5}


def _metric(metrics: dict, key: str) -> dict[str, np.ndarray]:
    return {n: _array(metrics[n][key]) for n in NAMES}


def claims(scara: dict) -> str:
    """The paper's claims of Section V next to the measured ratios (ranges over joints)."""
    m = scara["metrics"]
    chat = _metric(m, "chattering")
    steady = _metric(m, "steady_rms_error")
    steady_max = _metric(m, "steady_max_error")
    peak = _metric(m, "disturbance_peak_error")
    u_max = max(float(np.max(v)) for v in _metric(m, "max_abs_voltage").values())
    sat = max(float(np.max(v)) for v in _metric(m, "saturation_fraction").values())
    limit = scara["U_max_min"]
    settle = {n: _array(v) for n, v in scara["settle_time_s"].items()}
    rows = [
        [
            "SMC chatters, the proposed controller does not (Figs. 5, 8)",
            "chattering SMC / proposed",
            _range(chat["smc"] / chat["asmc"]),
        ],
        [
            "DSMC chatters much less than SMC (Fig. 10)",
            "chattering DSMC / SMC",
            _range(chat["dsmc"] / chat["smc"]),
        ],
        [
            "the proposed controller tracks better than DSMC in steady state",
            "steady_rms_error DSMC / proposed",
            _range(steady["dsmc"] / steady["asmc"]),
        ],
        [
            "",
            "steady_max_error DSMC / proposed",
            _range(steady_max["dsmc"] / steady_max["asmc"]),
        ],
        [
            "the proposed controller rejects the disturbance better than DSMC (Figs. 4, 9)",
            "disturbance_peak_error DSMC / proposed",
            _range(peak["dsmc"] / peak["asmc"]),
        ],
        [
            "SMC tracks well",
            "steady_rms_error SMC / proposed",
            _range(steady["smc"] / steady["asmc"]),
        ],
        [
            f"voltages inside +-{limit:g} V",
            "largest abs(U) of all runs [V]; largest saturated share",
            f"{fmt(u_max)}; {fmt(sat)}",
        ],
        [
            "the proposed controller tracks better than DSMC in the transient",
            "last time abs(e) > 1e-3 before the pulse, proposed / DSMC [s]",
            f"{_range(settle['asmc'])} / {_range(settle['dsmc'])}",
        ],
        [
            "(not claimed) DSMC against the proposed controller on chattering",
            "chattering DSMC / proposed",
            _range(chat["dsmc"] / chat["asmc"]),
        ],
    ]
    Ts = scara["control_period_s"]
    head = ["claim of Section V", "measured", f"value at Ts = {Ts * 1e3:g} ms (range over joints)"]
    return md_table(head, rows)


def dsmc_table(reaching: dict) -> str:
    rows = [
        [
            j["joint"],
            fmt(j["rms_phi"]),
            fmt(j["median_condition"]),
            f"{100 * j['share_above_L']:.0f} %",
            fmt(j["max_abs_sigma2"]),
            j["sign_changes_sigma2"],
        ]
        for j in reaching["joints"]
    ]
    head = [
        "joint",
        "rms Phi [V]",
        f"median abs(delta1 Phi + Phi_dot), delta1 = {reaching['delta1']:g}",
        f"share above L = {reaching['L']:g}",
        "max abs(sigma_2)",
        "sign changes of sigma_2",
    ]
    return md_table(head, rows, "lrrrrr")


def ur5_summary(metrics: dict) -> str:
    chat = _metric(metrics, "chattering")
    steady = _metric(metrics, "steady_rms_error")
    u_max = max(float(np.max(v)) for v in _metric(metrics, "max_abs_voltage").values())
    rows = [
        ["steady_rms_error DSMC / proposed", _range(steady["dsmc"] / steady["asmc"])],
        ["steady_rms_error SMC / proposed", _range(steady["smc"] / steady["asmc"])],
        ["chattering SMC / proposed", _range(chat["smc"] / chat["asmc"])],
        ["chattering DSMC / SMC", _range(chat["dsmc"] / chat["smc"])],
        ["largest abs(U) of all runs [V]", fmt(u_max)],
    ]
    return md_table(
        ["on configs/ur5.yaml (6 joints, the paper's gains)", "range over joints"], rows
    )


def render(data: dict) -> dict[str, str]:
    quick_args = data["quick_args"]
    suffix = " " + " ".join(quick_args) if quick_args else ""
    command = f"voltage-asmc compare configs/scara.yaml --no-plots{suffix}"
    scara = data["scara"]
    what = (
        f"What `compare` prints (its title line dropped): three {scara['duration_s']:g} s "
        f"runs, {scara['wall_s']:.0f} s wall including the start-up, with `--no-plots` (the "
        "figures and the reports take longer)."
    )
    table = "\n".join(ln for ln in scara["printed"].splitlines() if not ln.startswith("#"))
    ratios = "Ratios of the metrics of the three runs above, per joint."
    log = "From the DSMC run's log (t >= 1 s): q_ddot and Phi_dot by central differences."

    def closing(what: str) -> str:
        return provenance(what, command, data, QUICK_NOTE)

    fragments = {
        "comparison_scara.md": f"{table.strip()}\n\n{closing(what)}",
        "comparison_claims.md": f"{claims(scara)}\n{closing(ratios)}",
        "comparison_dsmc.md": f"{dsmc_table(scara['dsmc_reaching'])}\n{closing(log)}",
    }
    for ur5 in data["ur5"]:
        what = (
            "Ratios of the metrics of `voltage-asmc compare configs/ur5.yaml --no-plots` "
            f"({ur5['wall_s']:.0f} s wall)."
        )
        fragments["comparison_ur5.md"] = (
            ur5_summary(ur5["metrics"])
            + "\n"
            + provenance(what, "voltage-asmc compare configs/ur5.yaml --no-plots", data)
        )
    return fragments


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
