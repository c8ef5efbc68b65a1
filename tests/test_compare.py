"""``voltage-asmc compare``: the paper's comparison (Section V) on configs/scara.yaml.

The three controllers (proposed ASMC, conventional SMC of eq. (32), DSMC of
eqs. (33)-(34)) are run once for this module through the command line; the
claims of Section V are checked with stated margins on what compare
wrote, and the written files against each other.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import voltage_asmc as va
from voltage_asmc.cli import main
from voltage_asmc.controllers.gains import gains_for
from voltage_asmc.errors import ConfigError
from voltage_asmc.results.metrics import METRICS, REPORTED
from voltage_asmc.results.outputs import MANIFEST
from voltage_asmc.studies.compare import (
    comparison_markdown,
    comparison_rows,
    parse_controllers,
    run_comparison,
)

ROOT = Path(__file__).parents[1]
SCARA = ROOT / "configs" / "scara.yaml"
NAMES = ["asmc", "smc", "dsmc"]
JOINTS = ["joint1", "joint2", "joint3"]


def run_cli(args: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(args)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def scara_compare(tmp_path_factory) -> dict:
    """One `voltage-asmc compare configs/scara.yaml` run (three 28 s simulations)."""
    folder = tmp_path_factory.mktemp("compare") / "scara"
    code, stdout, stderr = run_cli(["compare", str(SCARA), "--out", str(folder)])
    assert code == 0, stderr
    with open(folder / "comparison.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    table = {(r["controller"], r["joint"]): {k: float(r[k]) for k in METRICS} for r in rows}
    return {"folder": folder, "stdout": stdout, "rows": rows, "table": table}


def metric(data: dict, name: str, key: str) -> np.ndarray:
    return np.array([data["table"][(name, j)][key] for j in JOINTS])


# ----------------------------------------------------------------- the paper's claims


@pytest.mark.slow
def test_smc_chatters_at_least_100x_the_proposed_controller(scara_compare):
    ratio = metric(scara_compare, "smc", "chattering") / metric(scara_compare, "asmc", "chattering")
    assert np.all(ratio >= 100), ratio


@pytest.mark.slow
def test_dsmc_chatters_at_most_1_percent_of_smc(scara_compare):
    ratio = metric(scara_compare, "dsmc", "chattering") / metric(scara_compare, "smc", "chattering")
    assert np.all(ratio <= 0.01), ratio


@pytest.mark.slow
def test_dsmc_steady_error_at_least_3x_the_proposed_controller(scara_compare):
    ratio = metric(scara_compare, "dsmc", "steady_rms_error") / metric(
        scara_compare, "asmc", "steady_rms_error"
    )
    assert np.all(ratio >= 3), ratio


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_applied_voltage_within_40_volts(scara_compare, name):
    with np.load(scara_compare["folder"] / name / "timeseries.npz") as z:
        U = z["U"]
    assert np.abs(U).max() <= 40.0
    assert np.all(metric(scara_compare, name, "max_abs_voltage") <= 40.0)


# ----------------------------------------------------------------- what compare writes


@pytest.mark.slow
def test_one_result_folder_per_controller_as_simulate_writes(scara_compare):
    folder = scara_compare["folder"]
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        [*NAMES, MANIFEST, "comparison.csv", "comparison.md", "figures", "report.html"]
    )
    overlays = sorted(p.name for p in (folder / "figures").iterdir())
    assert overlays == ["compare_disturbance.png", "compare_errors.png", "compare_voltages.png"]
    for name in NAMES:
        files = sorted(p.name for p in (folder / name).iterdir())
        assert files == [
            MANIFEST,  # each controller's folder is a run result of its own
            "config.yaml",
            "figures",
            "metrics.json",
            "report.html",
            "timeseries.npz",
        ]
        figures = {p.name for p in (folder / name / "figures").iterdir()}
        assert {"errors.png", "voltages.png", "reference.png", "disturbance.png"} <= figures
        assert all((folder / name / "figures" / f).stat().st_size > 1000 for f in figures)
        result = va.load_result(folder / name)
        assert result.controller == name
        assert result.config["controller"]["type"] == name
        assert result.metrics["joint_units"] == ["rad", "rad", "m"]


@pytest.mark.slow
def test_result_configs_hold_the_paper_gains(scara_compare):
    folder = scara_compare["folder"]
    smc = yaml.safe_load((folder / "smc" / "config.yaml").read_text())["controller"]
    assert (smc["lambda"], smc["gamma"]) == (10.0, 10.0)  # Section V, eq. (32)
    dsmc = yaml.safe_load((folder / "dsmc" / "config.yaml").read_text())["controller"]
    assert [dsmc[k] for k in ("rho1", "rho2", "b1", "b2", "L")] == [30, 200, 60, 400, 10]
    asmc = yaml.safe_load((folder / "asmc" / "config.yaml").read_text())["controller"]
    assert (asmc["theta"], asmc["terms"]) == (750.0, 4)  # from configs/scara.yaml


@pytest.mark.slow
def test_csv_has_one_row_per_controller_and_joint_with_the_metrics(scara_compare):
    rows = scara_compare["rows"]
    assert list(rows[0]) == ["joint", "unit", "controller", *METRICS]
    assert sorted((r["controller"], r["joint"]) for r in rows) == sorted(
        (n, j) for n in NAMES for j in JOINTS
    )
    for name in NAMES:
        saved = json.loads((scara_compare["folder"] / name / "metrics.json").read_text())
        for i, joint in enumerate(JOINTS):
            for key in METRICS:
                got, want = scara_compare["table"][(name, joint)][key], saved[key][i]
                if want is None:  # n/a (null in metrics.json): NaN in the table
                    assert math.isnan(got), (name, joint, key)
                else:
                    assert got == want, (name, joint, key)


@pytest.mark.slow
def test_printed_table_equals_comparison_md(scara_compare):
    md = (scara_compare["folder"] / "comparison.md").read_text()
    assert scara_compare["stdout"] == md


@pytest.mark.slow
def test_markdown_rows_and_best_values(scara_compare):
    """comparison.md: the metrics as rows (metric, joint), the controllers as columns."""
    md = (scara_compare["folder"] / "comparison.md").read_text()
    head = next(ln for ln in md.splitlines() if ln.startswith("| metric, joint"))
    assert [c.strip() for c in head.strip("|").split("|")] == ["metric, joint", *NAMES]
    lines = [ln for ln in md.splitlines() if ln.startswith("| ") and ln != head]
    rows = {}
    for line in lines[1:]:  # after the --- line
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    assert len(rows) == len(REPORTED) * len(JOINTS)
    for joint, unit in zip(JOINTS, ["rad", "rad", "m"], strict=True):
        # the proposed controller has the lowest steady error on every joint
        cells = rows[f"steady_rms_error, {joint} [{unit}]"]
        assert [c.startswith("**") for c in cells] == [True, False, False]
        assert not rows[f"chattering, {joint} [V/s]"][1].startswith("**")  # the SMC's
        # a tie of every controller is no win: no bold
        assert rows[f"saturation_fraction, {joint}"] == ["0", "0", "0"]


@pytest.mark.slow
def test_markdown_verdict_in_words(scara_compare):
    """The verdict names the winners of the paper's claims and by what factor."""
    md = (scara_compare["folder"] / "comparison.md").read_text()
    verdict = [ln for ln in md.splitlines() if ln.startswith("- ")]
    assert verdict[0].startswith("- Proposed ASMC has the lowest steady tracking error")
    chattering = next(ln for ln in verdict if "least chattering" in ln)
    assert chattering.startswith("- Dynamic SMC, eqs. (33)-(34) has the least chattering")
    ratio = metric(scara_compare, "smc", "chattering") / metric(scara_compare, "dsmc", "chattering")
    low = f"{round(ratio.min(), -2):,.0f}x"
    assert f"{low} to" in chattering and "below Conventional SMC" in chattering
    assert verdict[-1] == "- Ties (no winner): saturation_fraction = 0 for every controller."


# ----------------------------------------------------------------- gains and errors


def test_gains_come_from_controllers_then_controller_then_paper():
    cfg = va.load_config(SCARA, ["controllers.smc.gamma=5", "controller.lambda=7"])
    assert gains_for(cfg, "smc").gamma == 5.0
    assert gains_for(cfg, "smc").lambda_ == 10.0  # not taken from the asmc block
    assert gains_for(cfg, "asmc").lambda_ == 7.0  # controller: is asmc
    assert gains_for(cfg, "dsmc").L == 10.0  # paper value
    cfg = va.load_config(SCARA, ["controllers=null", "controller={type: smc, gamma: 3}"])
    assert gains_for(cfg, "smc").gamma == 3.0
    assert gains_for(cfg, "dsmc") == gains_for(va.load_config(SCARA), "dsmc")  # paper values
    assert gains_for(cfg, "asmc").theta == 750.0  # paper value, controller: is smc now


def test_short_compare_matches_simulate_and_uses_the_config_gains(tmp_path):
    sets = ["simulation.duration=0.2", "controllers.smc.gamma=5"]
    cfg = va.load_config(SCARA, sets)
    results = run_comparison(cfg, ["asmc", "smc"])
    assert list(results) == ["asmc", "smc"]
    alone = va.simulate(va.load_config(SCARA, [*sets, "controller={type: smc, gamma: 5}"]))
    np.testing.assert_array_equal(results["smc"]["U"], alone["U"])
    assert results["smc"].config["controller"]["gamma"] == 5.0
    rows = comparison_rows(results)
    assert [(r["joint"], r["controller"]) for r in rows[:2]] == [
        ("joint1", "asmc"),
        ("joint1", "smc"),
    ]
    assert comparison_markdown(results).count("\n| rms_error, joint") == 3


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--controllers", "asmc,smcc"], "unknown controller 'smcc'. Did you mean 'smc'?"),
        (["--controllers", "smc,smc"], "listed twice"),
        (["--set", "controllers.smc.gama=3"], "field 'controllers.smc.gama'"),
        (["--set", "controllers.smc.gamma=[1,2]"], "field 'controllers.smc.gamma'"),
        (["--set", "controllers.dsmc.acceleration=exact"], "'measured' or 'filtered'"),
        (["--set", "controllers=[smc]"], "field 'controllers'"),
    ],
)
def test_bad_input_exits_2_with_one_paragraph_and_writes_nothing(tmp_path, args, needle):
    out = tmp_path / "cmp"
    code, stdout, stderr = run_cli(["compare", str(SCARA), "--out", str(out), *args])
    assert code == 2
    assert needle in stderr, stderr
    assert "Traceback" not in stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_parse_controllers():
    assert parse_controllers("asmc, dsmc") == ["asmc", "dsmc"]
    assert parse_controllers(None) == NAMES
    with pytest.raises(ConfigError):
        parse_controllers(" , ")


def test_a_diverging_run_exits_3_naming_the_controller(tmp_path):
    out = tmp_path / "cmp"
    args = ["--controllers", "smc", "--set", "simulation.max_speed=0.01"]
    code, _, stderr = run_cli(["compare", str(SCARA), "--out", str(out), *args])
    assert code == 3
    assert "controller 'smc'" in stderr and "diverged" in stderr, stderr
    assert list(tmp_path.iterdir()) == []
