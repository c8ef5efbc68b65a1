"""sweep.csv: whole lines only, resume after a partial line, wrong files refused."""

from __future__ import annotations

import csv

import pytest

from voltage_asmc import ConfigError
from voltage_asmc.studies.sweep_table import SweepTable, csv_line

HEADER = ["run_id", "controller.lambda", "rms_error_joint1", "status", "error", "wall_time_s"]


def row(i: int, error: str = "") -> list[str]:
    return [str(i), str(5 + i), repr(1e-4 * (i + 1)), "failed" if error else "ok", error, "0.1"]


def test_rows_survive_reopen_and_a_partial_last_line_is_dropped(tmp_path):
    path = tmp_path / "sweep.csv"
    table = SweepTable.open(path, HEADER, resume=False)
    table.append(row(2))
    table.append(row(0, 'bad value "x", field a,b'))  # quotes and commas stay in one cell
    table.close()
    whole = path.read_bytes()
    path.write_bytes(whole + b"1,6,0.0002,o")  # killed in the middle of a write
    again = SweepTable.open(path, HEADER, resume=True)
    assert path.read_bytes() == whole
    assert again.recorded_ids() == {0, 2}
    again.append(row(1))
    rows = again.finish()
    assert [r["run_id"] for r in rows] == ["0", "1", "2"]  # sorted at the end
    assert rows[0]["error"] == 'bad value "x", field a,b'
    with open(path, newline="") as f:
        assert list(csv.reader(f)) == [HEADER, row(0, 'bad value "x", field a,b'), row(1), row(2)]


def test_a_killed_header_write_starts_over(tmp_path):
    path = tmp_path / "sweep.csv"
    path.write_text("run_id,contr")
    table = SweepTable.open(path, HEADER, resume=True)
    table.close()
    assert path.read_text() == csv_line(HEADER)


def test_existing_file_needs_resume(tmp_path):
    path = tmp_path / "sweep.csv"
    SweepTable.open(path, HEADER, resume=False).close()
    with pytest.raises(ConfigError, match="--resume"):
        SweepTable.open(path, HEADER, resume=False)


def test_other_columns_are_refused(tmp_path):
    path = tmp_path / "sweep.csv"
    SweepTable.open(path, HEADER, resume=False).close()
    with pytest.raises(ConfigError, match="other columns"):
        SweepTable.open(path, [*HEADER[:2], "iae_joint1", *HEADER[3:]], resume=True)


def test_a_damaged_row_names_its_line(tmp_path):
    path = tmp_path / "sweep.csv"
    path.write_text(csv_line(HEADER) + csv_line(row(0)) + "1,6\n" + csv_line(row(2)))
    with pytest.raises(ConfigError, match="line 3 is damaged"):
        SweepTable.open(path, HEADER, resume=True)


def test_a_row_must_fill_the_header(tmp_path):
    table = SweepTable.open(tmp_path / "sweep.csv", HEADER, resume=False)
    with pytest.raises(ValueError, match="5 values for 6 columns"):
        table.append(row(0)[:5])
    table.close()
