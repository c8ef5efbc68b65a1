"""The studies' engine in batches (studies/batch_runs.py): the same records for every
batch size and number of workers, equal to the serial engine's to round-off; runs the
batch loop does not take (sensors, input delay, Coulomb friction) on the serial loop
inside a batch; failures recorded per run; batches split by time grid and log budget.

All runs are 0.2 s SCARA runs (configs/scara.yaml shortened).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import yaml

import voltage_asmc as va
from test_engine import comparable, nan_safe
from voltage_asmc.cli import main
from voltage_asmc.studies import batch_runs
from voltage_asmc.studies.batch_runs import batch_size, plan, run_batch_tasks
from voltage_asmc.studies.engine import Task, run_one, run_tasks

ROOT = Path(__file__).parents[1]

#: run id -> values
VALUES = {
    0: {"controller.lambda": 5.0},
    1: {"controller.lambda": -1.0},  # a bad value: ConfigError
    2: {"motors.L": 0.0002, "simulation.max_speed": 50.0},  # diverges
    3: {"controller.type": "dsmc"},
    4: {"plant.mass_scale": [1.1, 0.9, 1.0], "controller.theta": 400.0},
    5: {"sensors.noise_std": 1e-4},  # serial loop (sensor model)
    6: {"simulation.input_delay": 0.002},  # serial loop (input delay)
    7: {"plant.friction_coulomb": 0.05},  # serial loop (Coulomb friction)
    8: {"simulation.duration": 0.1},  # another time grid
    9: {"controller.type": "smc", "disturbance.amplitude": 5.0},
}


@pytest.fixture(scope="module")
def base(tmp_path_factory) -> tuple[dict, str]:
    data = yaml.safe_load((ROOT / "configs" / "scara.yaml").read_text())
    data["robot"]["urdf"] = str(ROOT / "urdf" / "scara.urdf")
    data["simulation"]["duration"] = 0.2
    data["disturbance"].update(start=0.05, width=0.05)
    data["metrics"]["steady_after"] = 0.05
    path = tmp_path_factory.mktemp("batches") / "base.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return data, str(path)


def tasks(base, **kw) -> list[Task]:
    data, source = base
    return [Task(i, data, source, v, **kw) for i, v in VALUES.items()]


@pytest.fixture(scope="module")
def batched(base):
    return list(run_tasks(tasks(base), jobs=1))


@pytest.fixture(scope="module")
def serial(base):
    return list(run_tasks(tasks(base), jobs=1, batch_size=1))


def test_records_do_not_depend_on_batch_size_or_workers(base, batched):
    for size in (2, 3, 10):
        assert comparable(run_tasks(tasks(base), jobs=1, batch_size=size)) == comparable(batched)
    assert comparable(run_tasks(tasks(base), jobs=2, batch_size=4)) == comparable(batched)


def test_batched_records_equal_the_serial_ones_to_round_off(batched, serial):
    assert [r.run_id for r in batched] == list(VALUES)  # in task order on one worker
    assert [(r.status, r.error) for r in batched] == [(r.status, r.error) for r in serial]
    for b, s in zip(batched, serial, strict=True):
        assert list(b.metrics) == list(s.metrics)
        for key, value in s.metrics.items():
            assert b.metrics[key] == pytest.approx(value, rel=1e-12, abs=1e-15, nan_ok=True), (
                b.run_id,
                key,
            )
    assert "diverged" in batched[2].error and batched[2].exception.time > 0


@pytest.mark.parametrize("run_id", [5, 6, 7])
def test_runs_the_batch_loop_does_not_take_run_alone_as_run_one(base, batched, run_id):
    data, source = base
    alone = run_one(Task(run_id, data, source, VALUES[run_id]))
    assert alone.ok and nan_safe(batched[run_id].metrics) == nan_safe(alone.metrics)


def test_a_batch_returns_results_and_saves_folders(base, tmp_path):
    data, source = base
    values = [{"controller.lambda": 5.0}, {"controller.lambda": 12.0}]
    batch = [
        Task(i, data, source, v, keep_dir=str(tmp_path / str(i)), returns="result")
        for i, v in enumerate(values)
    ]
    records = run_batch_tasks(batch)
    for record, v in zip(records, values, strict=True):
        alone = va.simulate(va.load_config(source, [f"{k}={x}" for k, x in v.items()]))
        assert record.ok and list(record.result.signals) == list(alone.signals)
        assert np.abs(record.result["q"] - alone["q"]).max() <= 1e-12
        assert record.result.units == alone.units
        saved = va.load_result(tmp_path / str(record.run_id))
        np.testing.assert_array_equal(saved["q"], record.result["q"])
        assert saved.metrics["steps"] == alone.metrics["steps"]


def test_batches_are_cut_to_the_log_budget(base, batched, monkeypatch):
    calls = []
    real = batch_runs.sim_batch.run_batch

    def spy(setups, **kw):
        calls.append(len(setups))
        return real(setups, **kw)

    monkeypatch.setattr(batch_runs.sim_batch, "run_batch", spy)
    monkeypatch.setattr(batch_runs, "LOG_BUDGET", 2 * 8 * 201 * 9)  # two runs' metric logs
    records = run_batch_tasks(tasks(base))
    assert comparable(records) == comparable(batched)
    assert max(calls) == 2 and sum(calls) == 6  # ids 0, 3, 4, 9 and 2 (0.2 s), 8 (0.1 s)


def test_automatic_batch_size_and_plan():
    assert batch_size(64, 1) == 64
    assert batch_size(200, 2) == 50  # 2 batches per worker, no leftover
    assert batch_size(10, 4) == 3 and batch_size(1, 8) == 1
    assert batch_size(200, 2, 7) == 7
    chunks = plan(list(range(10)), 1, 4)
    assert [b.tasks for b in chunks] == [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9]]


def test_sweep_command_batch_size(tmp_path, base, capsys):
    _, source = base
    spec = {"base": source, "grid": {"controller.lambda": [5, 10, 15]}}
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(spec))
    rows = {}
    for size in ("1", "3"):
        out = tmp_path / f"out{size}"
        argv = ["sweep", str(tmp_path / "sweep.yaml"), "--jobs", "1", "--batch-size", size]
        assert main([*argv, "--out", str(out)]) == 0
        with open(out / "sweep.csv", newline="") as f:
            rows[size] = list(csv.DictReader(f))
    capsys.readouterr()
    assert len(rows["3"]) == 3 and list(rows["1"][0]) == list(rows["3"][0])
    for serial, batched in zip(rows["1"], rows["3"], strict=True):
        assert batched["status"] == serial["status"] == "ok"
        for key in (k for k in serial if k.endswith(("_joint1", "_joint2", "_joint3"))):
            assert float(batched[key]) == pytest.approx(
                float(serial[key]), rel=1e-12, nan_ok=True
            ), key  # n/a (an empty cell, NaN) in both, or the same number
    assert main(["sweep", str(tmp_path / "sweep.yaml"), "--batch-size", "0"]) == 2
