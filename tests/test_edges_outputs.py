"""Where the commands write, through the command line: a file, a foreign folder, the
current folder, an unwritable place or a previous result without --force are refused
with exit 2 before anything runs, and left exactly as they were; two runs into one
folder end cleanly; a result's config.yaml runs again from anywhere. And the command
line's own edges (--set, help texts, tables, a missing Optuna)."""

from __future__ import annotations

import io
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from edge_corpus import QUIET, ROOT, assert_refused, run

SCARA = ROOT / "configs" / "scara.yaml"
EXE = shutil.which("voltage-asmc") or str(Path(sys.executable).with_name("voltage-asmc"))


def _tree(folder: Path) -> dict:
    return {
        str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
        for p in sorted(folder.rglob("*"))
    }


@pytest.fixture
def configs(tmp_path):
    """Short configs of each command (runs of 0.2 s), in their own folder."""
    folder = tmp_path / "configs"
    folder.mkdir()
    short = "simulation: {duration: 0.2}\n"
    (folder / "sim.yaml").write_text(f"base: {SCARA}\n{short}")
    (folder / "tune.yaml").write_text(
        f"base: {ROOT / 'configs' / 'tune-scara.yaml'}\n{short}tune: {{duration: 0.2}}\n"
    )
    (folder / "sweep.yaml").write_text("base: sim.yaml\ngrid:\n  controller.k: [1, 2]\n")
    return folder


def _command(kind: str, configs: Path, out: Path) -> list:
    return {
        "simulate": ["simulate", configs / "sim.yaml", "--out", out, *QUIET],
        "compare": ["compare", configs / "sim.yaml", "--out", out, "--no-plots",
                    "--controllers", "asmc,smc"],
        "tune": ["tune", configs / "tune.yaml", "--out", out, "--trials", "2"],
        "sweep": ["sweep", configs / "sweep.yaml", "--out", out, "--jobs", "1"],
    }[kind]  # fmt: skip


KINDS = ["simulate", "compare", "tune", "sweep"]


@pytest.mark.parametrize(
    "place",
    ["foreign folder", "file", "hidden file", "folder of figures only", "symlink to a folder"],
)
@pytest.mark.parametrize("kind", KINDS)
def test_foreign_targets_are_refused_and_untouched(kind, place, configs, tmp_path, capfd):
    area = tmp_path / "area"
    area.mkdir()
    target = area / "target"
    if place == "foreign folder":
        target.mkdir()
        (target / "thesis.tex").write_text("chapter 1")
        (target / "data").mkdir()
        (target / "data" / "measured.csv").write_text("1,2,3")
    elif place == "file":
        target.write_text("my notes")
    elif place == "hidden file":
        target.mkdir()
        (target / ".keep").write_text("")
    elif place == "folder of figures only":
        (target / "figures").mkdir(parents=True)
        (target / "figures" / "photo.jpg").write_bytes(b"\xff\xd8")
    else:
        (area / "real").mkdir()
        (area / "real" / "x.txt").write_text("x")
        target.symlink_to(area / "real")
    before = _tree(area)
    for force in ([], ["--force"]) if kind != "sweep" else ([], ["--resume"]):
        start = time.perf_counter()
        code, out, err = run([*_command(kind, configs, target), *force], capfd)
        assert_refused(code, out, err, None)
        assert time.perf_counter() - start < 15  # refused before the runs
        assert _tree(area) == before


@pytest.mark.parametrize("kind", KINDS)
def test_the_current_folder_is_refused_when_it_holds_other_files(
    kind, configs, tmp_path, monkeypatch, capfd
):
    here = tmp_path / "work"
    here.mkdir()
    (here / "report.docx").write_text("mine")
    monkeypatch.chdir(here)
    code, out, err = run(_command(kind, configs, Path(".")), capfd)
    assert_refused(code, out, err, None)
    assert _tree(here) == {"report.docx": b"mine"}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("where", ["/proc/voltage-asmc-out", "under a file"])
def test_unwritable_targets_are_refused_before_the_run(kind, where, configs, tmp_path, capfd):
    if where == "under a file":
        (tmp_path / "f.txt").write_text("x")
        target = tmp_path / "f.txt" / "out"
    else:
        target = Path(where)
    code, out, err = run(_command(kind, configs, target), capfd)
    assert_refused(code, out, err, None)
    assert "cannot write" in err or "is a file" in err
    assert (tmp_path / "f.txt").read_text() == "x" if where != "/proc/voltage-asmc-out" else True


@pytest.mark.parametrize("kind", ["simulate", "compare", "tune"])
def test_a_previous_result_is_replaced_only_with_force(kind, configs, tmp_path, capfd):
    target = tmp_path / "result"
    code, _, err = run(_command(kind, configs, target), capfd)
    assert code == 0, err
    manifest = json.loads((target / ".voltage-asmc.json").read_text())
    assert manifest["tool"] == "voltage-asmc" and manifest["kind"] == kind
    before = _tree(tmp_path)
    code, out, err = run(_command(kind, configs, target), capfd)
    assert_refused(code, out, err, None)
    assert "--force" in err and _tree(tmp_path) == before
    code, _, err = run([*_command(kind, configs, target), "--force"], capfd)
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["configs", "result"]


def test_a_sweep_resumes_its_own_folder_and_refuses_another_result(configs, tmp_path, capfd):
    target = tmp_path / "result"
    assert run(_command("simulate", configs, target), capfd)[0] == 0
    code, out, err = run(_command("sweep", configs, target), capfd)
    assert_refused(code, out, err, None)
    assert "not a sweep" in err
    sweep_dir = tmp_path / "sweep"
    assert run(_command("sweep", configs, sweep_dir), capfd)[0] == 0
    code, out, err = run(_command("sweep", configs, sweep_dir), capfd)
    assert_refused(code, out, err, "--out")
    assert run([*_command("sweep", configs, sweep_dir), "--resume"], capfd)[0] == 0


@pytest.mark.slow
def test_two_runs_into_one_folder_end_cleanly(configs, tmp_path):
    """Both write the same --out at once: each completes or says why it did not;
    no traceback, and no temporary left beside the folder."""
    target = tmp_path / "shared"
    args = [EXE, "simulate", configs / "sim.yaml", "--out", target, *QUIET]
    procs = [
        subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    outcomes = [(p.wait(timeout=120), p.stderr.read().decode()) for p in procs]
    for code, err in outcomes:
        assert code in (0, 2) and "Traceback" not in err, err
        if code == 2:
            assert "another run" in err or "--force" in err, err
    assert 0 in [code for code, _ in outcomes]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["configs", "shared"]
    assert (target / "metrics.json").is_file()


def test_the_written_config_runs_again_from_another_folder(configs, tmp_path, capfd):
    first = tmp_path / "first"
    assert run(_command("simulate", configs, first), capfd)[0] == 0
    text = (first / "config.yaml").read_text()
    assert text.startswith("# ") and "absolute" in text.splitlines()[0]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    shutil.copy(first / "config.yaml", elsewhere / "again.yaml")
    shutil.rmtree(configs)  # nothing of the original folder is needed
    second = tmp_path / "second"
    code, _, err = run(["simulate", elsewhere / "again.yaml", "--out", second, *QUIET], capfd)
    assert code == 0, err
    metrics = [json.loads((d / "metrics.json").read_text()) for d in (first, second)]
    for m in metrics:
        m.pop("wall_time_s")
    assert metrics[0] == metrics[1]


def test_validate_checks_the_output_folder(configs, tmp_path, capfd):
    out_dir = tmp_path / "foreign"
    out_dir.mkdir()
    (out_dir / "notes.txt").write_text("x")
    sets = ["--set", f"output.dir={out_dir}"]
    code, out, err = run(["validate", configs / "sim.yaml", *sets], capfd)
    assert_refused(code, out, err, "output.dir")
    assert run(["simulate", configs / "sim.yaml", *sets, *QUIET], capfd)[0] == 2
    result = tmp_path / "result"
    assert run(_command("simulate", configs, result), capfd)[0] == 0
    code, out, _ = run(["validate", configs / "sim.yaml", "--set", f"output.dir={result}"], capfd)
    assert code == 0 and "--force" in out


# --------------------------------------------------------------------------- the CLI


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--set", "controller.lambda", "5"], ["--set controller.lambda=5", "key.path=value"]),
        (["--set", "controller.lambda"], ["--set controller.lambda=VALUE"]),
    ],
)
def test_set_with_a_space_says_to_write_key_equals_value(argv, words, capfd):
    code, out, err = run(["validate", SCARA, *argv], capfd)
    assert_refused(code, out, err, "--set")
    assert all(w in err for w in words)


def test_a_typo_gets_only_the_did_you_mean(capfd):
    code, out, err = run(["validate", SCARA, "--set", "controller.lamda=3"], capfd)
    assert_refused(code, out, err, "controller.lamda")
    assert "did you mean 'lambda'" in err and "Replace the whole block" not in err


def test_sweep_takes_set(configs, tmp_path, capfd):
    out = tmp_path / "sw"
    args = ["sweep", configs / "sweep.yaml", "--out", out, "--jobs", "1", "--keep-timeseries"]
    code, _, err = run([*args, "--set", "simulation.duration=0.05"], capfd)
    assert code == 0, err
    for run_dir in sorted((out / "runs").iterdir()):
        assert json.loads((run_dir / "metrics.json").read_text())
        assert "duration: 0.05" in (run_dir / "config.yaml").read_text()


def test_tune_without_optuna_says_how_to_install(configs, monkeypatch, tmp_path, capfd):
    monkeypatch.setitem(sys.modules, "optuna", None)  # import optuna raises ImportError
    code, out, err = run(_command("tune", configs, tmp_path / "t"), capfd)
    assert_refused(code, out, err, None)
    assert "pip install 'voltage-asmc[tune]'" in err and "field" not in err


@pytest.mark.parametrize("command", ["simulate", "compare", "sweep", "tune", "validate", "animate"])
def test_help_has_no_placeholders_or_hard_line_breaks(command, capfd):
    code, out, _ = run([command, "--help"], capfd)
    assert code == 0
    for odd in ("<bool>", "<list[str]>", "<str>", "{config}", "{CONFIG}"):
        assert odd not in out, odd
    code, out, _ = run(["--help"], capfd)
    assert "<bool>" not in out


def test_the_metrics_unit_column_names_the_joint_units(configs, tmp_path, capfd):
    code, out, _ = run(_command("simulate", configs, tmp_path / "r"), capfd)
    assert code == 0 and "q-unit" not in out
    assert "rad, m " in out and "rad s, m s" in out


def test_tables_fit_80_columns_on_a_terminal(tmp_path, monkeypatch):
    from rich.console import Console

    import voltage_asmc.cli.console as console
    from voltage_asmc.cli.tables import metrics_table

    joints = [f"a_long_joint_name_{i}" for i in range(6)]
    metrics = {"joint_names": joints, "joint_units": ["rad"] * 5 + ["m"]}
    metrics.update({m: [1.2345e-4 * (i + 1) for i in range(6)] for m in ("rms_error", "iae")})
    buf = io.StringIO()
    monkeypatch.setattr(
        console, "out", Console(width=80, force_terminal=True, file=buf, color_system=None)
    )
    console.print_wide(metrics_table(metrics, title="six joints"), keep=2)
    text = buf.getvalue()
    assert max(len(line) for line in text.splitlines()) <= 80
    assert all(j in text for j in joints) and "…" not in text
    assert text.count("rms_error") >= 2  # in parts, each with its labels
