"""Gain tuning (tune.py): a seeded study beats the paper's gains on its cost, is
reproducible, writes a best.yaml that reproduces the best cost, penalises
diverging trials, resumes from an Optuna storage; bad tune: sections exit 2.

Every tuning run is a 1 s SCARA run (configs/scara.yaml shortened).
"""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from voltage_asmc import load_config
from voltage_asmc.cli import main
from voltage_asmc.controllers.gains import controller_params
from voltage_asmc.sim import simulate
from voltage_asmc.studies.tune import evaluate, run_tuning

ROOT = Path(__file__).parents[1]

#: the paper's gains of the ASMC (Section V, configs/scara.yaml)
PAPER = {"controller.lambda": 10.0, "controller.k": 1.0}

TUNE = {
    "params": {
        "controller.lambda": {"low": 1, "high": 50, "log": True},
        "controller.k": {"low": 0.1, "high": 20, "log": True},
    },
    "weights": {"iae": 1.0, "effort": 0.2, "chattering": 0.2},
    "trials": 12,
    "duration": 1.0,
}


def write_config(folder: Path, tune: dict | None = None, **sim) -> Path:
    data = yaml.safe_load((ROOT / "configs" / "scara.yaml").read_text())
    data["robot"]["urdf"] = str(ROOT / "urdf" / "scara.urdf")
    data["output"]["dir"] = str(folder / "results")
    data["simulation"].update(sim)
    if tune is not None:
        data["tune"] = tune
    path = folder / "tune.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def read_rows(folder: Path) -> list[dict[str, str]]:
    with open(folder / "trials.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tune")
    config = write_config(folder, TUNE)
    outcome = run_tuning(config, jobs=1, seed=0, out_dir=folder / "out")
    return config, outcome, folder / "out"


def test_seeded_tuning_beats_the_papers_gains(study):
    _, outcome, out = study
    rows = read_rows(out)
    assert len(rows) == 12 and [int(r["number"]) for r in rows] == list(range(12))
    first = rows[0]
    assert first["baseline"] == "true"
    assert {k: float(first[k]) for k in PAPER} == PAPER  # trial 0 is the paper's gains
    # normalised by itself, every term of the reference is 1: J = sum of the weights
    np.testing.assert_allclose([float(first[k]) for k in ("iae", "effort", "chattering")], 1.0)
    np.testing.assert_allclose(outcome.baseline.cost, 1.0 + 0.2 + 0.2, rtol=1e-12)
    assert outcome.best.cost < outcome.baseline.cost  # strictly better than the paper
    assert outcome.best_number != 0
    assert min(float(r["cost"]) for r in rows) == outcome.best.cost


def test_same_seed_gives_the_same_trials(study, tmp_path):
    config, _, out = study
    run_tuning(config, jobs=1, seed=0, out_dir=tmp_path / "again")
    assert (tmp_path / "again" / "trials.csv").read_text() == (out / "trials.csv").read_text()
    run_tuning(config, 3, jobs=1, seed=1, out_dir=tmp_path / "other")
    other = read_rows(tmp_path / "other")
    assert other[1]["controller.lambda"] != read_rows(out)[1]["controller.lambda"]


def test_best_yaml_loads_and_reproduces_the_best_cost(study):
    _, outcome, out = study
    best = load_config(out / "best.yaml")  # a ready config
    gains = controller_params(best).model_dump(by_alias=True)
    for key, value in outcome.best_params.items():
        assert gains[key.split(".")[1]] == value
    assert best.simulation.duration == 28.0  # the full run, not the tuning run
    again = evaluate(out / "best.yaml")
    assert again.status == "ok"
    np.testing.assert_allclose(again.cost, outcome.best.cost, rtol=1e-12)


def test_cost_is_the_documented_formula_from_the_time_series(study):
    """J = (1/n) sum_j sum_x w_x x_j / x_j_ref, recomputed from the logged U, q_d, q."""
    _, outcome, out = study
    cfg = load_config(out / "best.yaml", {"simulation.duration": 1.0})
    r = simulate(cfg)
    t, e, U = r.t, r["q_d"] - r["q"], r["U"]
    iae = np.array([np.trapezoid(np.abs(e[:, j]), t) for j in range(3)])
    effort = np.sqrt(np.mean(U**2, axis=0)) / 40.0
    chattering = np.abs(np.diff(U, axis=0)).sum(axis=0) / (t[-1] - t[0])
    ref = outcome.reference
    cost = np.mean(
        1.0 * iae / ref["iae"] + 0.2 * effort / ref["effort"] + 0.2 * chattering / ref["chattering"]
    )
    np.testing.assert_allclose(cost, outcome.best.cost, rtol=1e-9)


@pytest.fixture(scope="module")
def parallel(study, tmp_path_factory):
    """4 trials asked 2 at a time, run on 2 local worker processes."""
    config, _, _ = study
    out = tmp_path_factory.mktemp("par")
    done = run_tuning(config, 4, jobs=2, seed=0, out_dir=out)
    return done, read_rows(out)


def test_parallel_batches_give_the_serial_baseline(study, parallel):
    done, rows = parallel
    assert len(rows) == 4 and all(r["state"] == "ok" for r in rows)
    assert rows[0] == read_rows(study[2])[0]  # the same numbers from worker processes
    assert done.trials == 4


@pytest.mark.dask
def test_dask_cluster_gives_the_trials_of_local_jobs(study, parallel, tmp_path):
    """The same batches (jobs=2) on a Dask LocalCluster: the same trials, as the study
    is told in trial order whoever finishes first."""
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        run_tuning(
            study[0], 4, jobs=2, seed=0, out_dir=tmp_path / "dask",
            scheduler=cluster.scheduler_address,
        )  # fmt: skip
    assert read_rows(tmp_path / "dask") == parallel[1]


def test_integer_gains_are_tuned_as_integers(tmp_path):
    tune = {**TUNE, "params": {"controller.terms": {"low": 1, "high": 8, "type": "int"}}}
    config = write_config(tmp_path, tune)
    done = run_tuning(config, 4, out_dir=tmp_path / "out")
    terms = [r["controller.terms"] for r in read_rows(tmp_path / "out")]
    assert terms[0] == "4" and all(t.isdigit() and 1 <= int(t) <= 8 for t in terms)
    best = controller_params(load_config(tmp_path / "out" / "best.yaml"))
    assert best.terms == done.best_params["controller.terms"]


def test_diverging_trial_is_recorded_with_the_penalty(tmp_path):
    """lambda >= 60 makes |q_dot| exceed max_speed = 0.6 rad/s (the paper's gains
    peak at 0.43 rad/s in the first second): those trials diverge."""
    tune = {**TUNE, "params": {"controller.lambda": {"low": 60, "high": 100}}, "penalty": 500.0}
    config = write_config(tmp_path, tune, max_speed=0.6)
    done = run_tuning(config, 3, out_dir=tmp_path / "out")
    rows = read_rows(tmp_path / "out")
    assert rows[0]["state"] == "ok"
    for row in rows[1:]:
        assert row["state"] == "failed" and float(row["cost"]) == 500.0
        assert "diverged" in row["error"] and row["iae"] == "nan"
    assert done.failed == 2 and done.best_number == 0


@pytest.mark.slow
def test_storage_resumes_the_study(tmp_path):
    config = write_config(tmp_path, {**TUNE, "params": {"controller.lambda": TUNE["params"]
                                                       ["controller.lambda"]}})  # fmt: skip
    url = f"sqlite:///{tmp_path / 'tune.db'}"
    run_tuning(config, 2, storage=url, out_dir=tmp_path / "a")
    run_tuning(config, 4, storage=url, out_dir=tmp_path / "b")
    first, resumed = read_rows(tmp_path / "a"), read_rows(tmp_path / "b")
    assert len(resumed) == 4 and resumed[:2] == first  # kept, not re-run
    assert [r["baseline"] for r in resumed] == ["true", "false", "false", "false"]
    # another tune: section cannot continue that study
    other = write_config(tmp_path, {**TUNE, "duration": 0.5})
    assert main(["tune", str(other), "--storage", url, "--out", str(tmp_path / "c")]) == 2
    assert not (tmp_path / "c").exists()


def test_resume_of_a_finished_tuning_evaluates_no_trial(tmp_path):
    """Resume contract: a study that already holds its trials runs none of them again.
    Counted by the trials the tuning reports finishing (progress) and by trials.csv,
    which comes out byte for byte the same."""
    tune = {**TUNE, "params": {"controller.lambda": TUNE["params"]["controller.lambda"]},
            "duration": 0.1}  # fmt: skip
    config = write_config(tmp_path, tune)
    url = f"sqlite:///{tmp_path / 'tune.db'}"
    first: list[tuple[int, int]] = []
    run_tuning(config, 2, storage=url, out_dir=tmp_path / "a", progress=lambda *a: first.append(a))
    assert first == [(0, 2), (2, 2)]  # one round: the baseline with the random startup trials
    again: list[tuple[int, int]] = []
    done = run_tuning(
        config, 2, storage=url, out_dir=tmp_path / "b", progress=lambda *a: again.append(a)
    )
    assert again == [(2, 2)]  # finished before it started: no trial evaluated
    assert done.trials == 2
    trials = (tmp_path / "a" / "trials.csv").read_bytes()
    assert (tmp_path / "b" / "trials.csv").read_bytes() == trials


BAD = [
    ({"controller.lamda": {"low": 1, "high": 5}}, {}, ["tune.params.controller.lamda",
                                                         "did you mean 'lambda'"]),
    ({"controler.lambda": {"low": 1, "high": 5}}, {}, ["did you mean 'controller'"]),
    ({"controller.lambda": {"low": 5, "high": 1}}, {}, ["low < high"]),
    ({"controller.lambda": {"low": 0, "high": 1, "log": True}}, {}, ["log: true needs low > 0"]),
    ({"controller.lambda": {"low": 1, "hihg": 5}}, {}, ["did you mean 'high'"]),
    ({"controller.terms": {"low": 2, "high": 8}}, {}, ["integer gain", "type: int"]),
    ({"controller.terms": {"low": 2, "high": 80, "type": "int"}}, {},
     ["tune.params.controller.terms.high", "50"]),
    ({"controller.eta": {"low": -1, "high": 1}}, {}, ["tune.params.controller.eta.low"]),
    ({"controller.lambda": {"low": 1, "high": 5}}, {"weights": {"iea": 1}},
     ["tune.weights.iea", "did you mean 'iae'"]),
    ({"controller.lambda": {"low": 1, "high": 5}}, {"trails": 3}, ["did you mean 'trials'"]),
    ({"controller.lambda": {"low": 1, "high": 5}}, {"duration": -1}, ["tune.duration"]),
]  # fmt: skip


@pytest.mark.parametrize("params, extra, words", BAD)
def test_bad_tune_sections_exit_2_with_a_clear_message(tmp_path, capsys, params, extra, words):
    config = write_config(tmp_path, {"params": params, **extra})
    code = main(["tune", str(config), "--out", str(tmp_path / "out")])
    err = " ".join(capsys.readouterr().err.split())
    assert code == 2
    assert str(config) in err and "Traceback" not in err
    for word in words:
        assert word in err
    assert not (tmp_path / "out").exists()


def test_missing_tune_section_and_bad_storage(tmp_path, capsys):
    config = write_config(tmp_path)
    assert main(["tune", str(config)]) == 2
    assert "no 'tune:' section" in capsys.readouterr().err
    config = write_config(tmp_path, TUNE)
    assert main(["tune", str(config), "--storage", "nosuch://x", "--out", str(tmp_path / "o")]) == 2
    assert "--storage" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_reference_gains_that_diverge_exit_2(tmp_path, capsys):
    """The config's own gains normalise the cost: if they diverge there is no cost."""
    config = write_config(tmp_path, TUNE, max_speed=0.1)  # the paper's gains peak at 0.43 rad/s
    assert main(["tune", str(config), "--out", str(tmp_path / "out")]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "the config's own gains" in err and "diverged" in err and "tune.reference" in err
    assert not (tmp_path / "out").exists()


def test_simulate_ignores_the_tune_section(tmp_path):
    config = write_config(tmp_path, TUNE, duration=0.2)
    with_tune = simulate(load_config(config)).metrics["iae"]
    plain = simulate(load_config(ROOT / "configs" / "scara.yaml", {"simulation.duration": 0.2}))
    assert with_tune == plain.metrics["iae"]


@pytest.mark.slow
def test_ctrl_c_keeps_the_trials_in_the_storage_and_a_resume_finishes(tmp_path):
    """Ctrl-C: exit 130, one paragraph, no output folder; the finished trials stay in
    the storage, the interrupted one is marked fail, a resume adds new trials."""
    import optuna

    tune = {**TUNE, "params": {"controller.lambda": TUNE["params"]["controller.lambda"]}}
    config = write_config(tmp_path, {**tune, "trials": 500, "duration": 2.0})
    url = f"sqlite:///{tmp_path / 'tune.db'}"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    cmd = [sys.executable, "-m", "voltage_asmc.cli", "tune", str(config), "--storage", url,
           "--out", str(tmp_path / "out")]  # fmt: skip
    proc = subprocess.Popen(
        cmd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # background test runners start children with SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 60
    finished = 0
    while finished < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.3)
        try:
            study = optuna.load_study(study_name="voltage-asmc:tune", storage=url)
            finished = len(study.get_trials(states=(optuna.trial.TrialState.COMPLETE,)))
        except KeyError:  # not created yet
            pass
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "interrupted" in err and url in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()
    study = optuna.load_study(study_name="voltage-asmc:tune", storage=url)
    finished = len(study.get_trials(states=(optuna.trial.TrialState.COMPLETE,)))
    done = run_tuning(config, finished + 2, storage=url, out_dir=tmp_path / "out")
    rows = read_rows(tmp_path / "out")
    ok = [r for r in rows if r["state"] == "ok"]
    assert done.trials == len(ok) == finished + 2 >= 5
    assert {r["state"] for r in rows} <= {"ok", "fail"}
    lambdas = [r["controller.lambda"] for r in ok]
    assert len(set(lambdas)) == len(lambdas)  # the resumed sampler does not redo trials
