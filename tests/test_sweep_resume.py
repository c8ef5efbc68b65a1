"""Sweep resume (studies/sweep.py): the runs already recorded are not run again.

A resumed sweep whose runs are all in sweep.csv reports no finished run (progress counts
one per run that finished), and rewrites neither sweep.csv nor any kept run folder
(runs/<id>/, modification times unchanged).
"""

from __future__ import annotations

import time
from pathlib import Path

from test_sweep import write_base, write_sweep
from voltage_asmc.studies.sweep import run_sweep


def _mtimes(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in folder.rglob("*")}


def test_resume_of_a_finished_sweep_runs_nothing_and_rewrites_no_run(tmp_path):
    """Resume contract: the runs recorded in sweep.csv are not run again. Counted by the
    records the sweep reports (progress counts one per finished run) and by the files of
    each kept run (runs/<id>/), which a run that ran again would rewrite."""
    write_base(tmp_path, duration=0.02)
    sweep = write_sweep(tmp_path, {"grid": {"controller.lambda": [5, 10]}})
    out = tmp_path / "out"
    first: list[tuple[int, int]] = []
    run_sweep(sweep, out, jobs=1, keep_timeseries=True, progress=lambda *a: first.append(a))
    assert first == [(0, 2), (1, 2), (2, 2)]  # one report per run
    runs = _mtimes(out / "runs")
    assert len([k for k in runs if "/" not in k]) == 2 and len(runs) > 2
    table = (out / "sweep.csv").read_bytes()
    time.sleep(0.05)  # a rewrite would get a later modification time
    again: list[tuple[int, int]] = []
    outcome = run_sweep(
        sweep, out, jobs=1, keep_timeseries=True, resume=True, progress=lambda *a: again.append(a)
    )
    assert again == [(2, 2)]  # no run finished: none ran
    assert (outcome.skipped, outcome.ok, outcome.total) == (2, 2, 2)
    assert _mtimes(out / "runs") == runs  # no kept run was written again
    assert (out / "sweep.csv").read_bytes() == table
