"""Reading result folders back (results/reading.py): every damage a person or a crash can
do to a run's, a comparison's or a sweep's folder is refused by ``load_result``,
``report`` and ``animate`` alike with the typed error (exit 2) naming the file and what
is wrong; nothing is written into the damaged folder and no report is made "anyway"."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from edge_corpus import ROOT, assert_refused, run
from voltage_asmc.errors import ResultError
from voltage_asmc.results.folder import write_run_folder
from voltage_asmc.results.reading import read_run
from voltage_asmc.results.result import load_result

SCARA = ROOT / "configs" / "scara.yaml"


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    """One real simulated run (0.2 s of the SCARA), written as simulate writes it."""
    import voltage_asmc as va

    cfg = va.load_config(SCARA, ["simulation.duration=0.2"])
    result = va.simulate(cfg)
    return write_run_folder(result, tmp_path_factory.mktemp("run") / "scara", fmt=None, fps=None)


@pytest.fixture(scope="module")
def compare_folder(tmp_path_factory) -> Path:
    import voltage_asmc as va

    cfg = va.load_config(SCARA, ["simulation.duration=0.2"])
    results = va.run_comparison(cfg, ["asmc", "smc"])
    return va.write_comparison(results, tmp_path_factory.mktemp("cmp") / "cmp", fmt=None)


def _tree(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def _npz(path: Path, change) -> None:
    """Rewrite timeseries.npz with ``change(arrays)`` applied (a dict name -> array)."""
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    change(arrays)
    path.unlink()
    np.savez(path, **arrays)


def _meta(change):
    def apply(arrays):
        meta = json.loads(str(arrays["_meta"]))
        change(meta)
        arrays["_meta"] = np.array(json.dumps(meta))

    return apply


def _json(change):
    def apply(path: Path):
        data = json.loads(path.read_text())
        path.write_text(json.dumps(change(data)))

    return apply


def _put(data):
    return lambda path: path.write_bytes(data if isinstance(data, bytes) else data.encode())


def _drop(*keys):
    return lambda a: [a.pop(k) for k in keys]


def _replace_line(old: str, new: str):
    def apply(path: Path):
        text = path.read_text()
        assert old in text, old
        path.write_text(text.replace(old, new, 1))

    return apply


# (file, damage, words the message must hold)
NPZ = "timeseries.npz"
DAMAGES = {
    "npz-text": (NPZ, _put("hello, not an archive"), "is not a zip archive"),
    "npz-empty-file": (NPZ, _put(b""), "is not a zip archive"),
    "npz-truncated": (NPZ, lambda p: p.write_bytes(p.read_bytes()[:4000]), "npz"),
    "npz-no-arrays": (NPZ, lambda p: _npz(p, lambda a: a.clear()), "holds no arrays"),
    "npz-lacks-q": (NPZ, lambda p: _npz(p, _drop("q")), "lacks the array 'q'"),
    "npz-lacks-t": (NPZ, lambda p: _npz(p, _drop("t")), "lacks the array 't'"),
    "npz-lacks-meta": (NPZ, lambda p: _npz(p, _drop("_meta")), "lacks the array '_meta'"),
    "npz-short-signal": (
        NPZ, lambda p: _npz(p, lambda a: a.update(q=a["q"][:-5])), "array 'q' has shape"),
    "npz-joint-count": (
        NPZ, lambda p: _npz(p, lambda a: a.update(U=a["U"][:, :2])), "one column per joint"),
    "npz-text-data": (
        NPZ, lambda p: _npz(p, lambda a: a.update(q=a["q"].astype(str))), "not numbers"),
    "npz-bool-time": (
        NPZ, lambda p: _npz(p, lambda a: a.update(t=a["t"] > 0)), "not numbers"),
    "npz-object": (
        NPZ, lambda p: _npz(p, lambda a: a.update(d=np.array([{}] * 3, dtype=object))),
        "not a readable npz archive"),
    "npz-time-backwards": (
        NPZ, lambda p: _npz(p, lambda a: a.update(t=a["t"][::-1].copy())), "increasing"),
    "npz-empty-time": (
        NPZ, lambda p: _npz(p, lambda a: a.update(t=a["t"][:0])), "non-empty"),
    "npz-meta-garbage": (
        NPZ, lambda p: _npz(p, lambda a: a.update(_meta=np.array("{oops"))), "_meta"),
    "npz-meta-joints": (
        NPZ, lambda p: _npz(p, _meta(lambda m: m.update(joint_names="joint1"))), "joint_names"),
    "npz-meta-units": (
        NPZ, lambda p: _npz(p, _meta(lambda m: m.update(units={"q": ["rad"]}))), "units"),
    "npz-meta-controller": (
        NPZ, lambda p: _npz(p, _meta(lambda m: m.update(controller=3))), "controller"),
    "metrics-not-json": ("metrics.json", _put("{ nope"), "is not JSON"),
    "metrics-empty": ("metrics.json", _put(""), "is not JSON"),
    "metrics-a-list": ("metrics.json", _put("[1, 2, 3]"), "JSON object, got list"),
    "metrics-a-string": (
        "metrics.json", _json(lambda d: d | {"rms_error": "small"}), "metric 'rms_error'"),
    "metrics-string-item": (
        "metrics.json", _json(lambda d: d | {"iae": [1, "x", 2]}), "metric 'iae'"),
    "metrics-length": (
        "metrics.json", _json(lambda d: d | {"iae": [1.0, 2.0]}), "list of 3 numbers"),
    "metrics-missing": (
        "metrics.json", _json(lambda d: {k: v for k, v in d.items() if k != "chattering"}),
        "metric 'chattering' is missing"),
    "metrics-joints": (
        "metrics.json", _json(lambda d: d | {"joint_names": ["a", "b", "c"]}), "joint_names"),
    "metrics-binary": ("metrics.json", _put(b"\xff\xfe\x00garbage"), "not UTF-8"),
    "config-malformed": ("config.yaml", _put("robot: [unclosed\n"), "YAML"),
    "config-a-list": ("config.yaml", _put("- 1\n- 2\n"), "mapping of sections, got list"),
    "config-string-number": (
        "config.yaml", _replace_line("duration: 0.2", "duration: soon"), "simulation.duration"),
    "config-section-value": (
        "config.yaml", _replace_line("simulation:\n", "simulation: 5\nold_simulation:\n"),
        "simulation"),
    "config-duplicate-key": (
        "config.yaml", _replace_line("duration: 0.2", "duration: 0.2\n  duration: 0.3"),
        "duplicate key 'duration'"),
    "config-other-joints": (
        "config.yaml", _replace_line("  - joint3\n", ""), "different runs"),
    "config-binary": ("config.yaml", _put(b"\x00\x01\x02\xff"), "UTF-8"),
    "config-empty": ("config.yaml", _put(""), "is empty"),
}  # fmt: skip
MISSING = ["timeseries.npz", "metrics.json", "config.yaml"]


def _damaged(run_folder: Path, tmp_path: Path, name: str) -> tuple[Path, Path]:
    folder = tmp_path / "scara"
    shutil.copytree(run_folder, folder)
    file, damage, _ = DAMAGES[name]
    damage(folder / file)
    return folder, folder / file


def test_the_undamaged_folder_reads(run_folder):
    files = read_run(run_folder)
    assert files.meta["joint_names"] == ["joint1", "joint2", "joint3"]
    assert load_result(run_folder).n == 3


@pytest.mark.parametrize("name", list(DAMAGES))
def test_load_result_names_the_file_and_the_defect(name, run_folder, tmp_path):
    folder, file = _damaged(run_folder, tmp_path, name)
    with pytest.raises(ResultError) as info:
        load_result(folder)
    words = DAMAGES[name][2]
    assert str(file) in str(info.value) and words in str(info.value), str(info.value)
    assert "\n" not in str(info.value)
    assert "pickle" not in str(info.value)  # numpy's hint misleads: nothing here pickles


@pytest.mark.parametrize("command", ["report", "animate"])
@pytest.mark.parametrize("name", list(DAMAGES))
def test_report_and_animate_refuse_a_damaged_folder(command, name, run_folder, tmp_path, capfd):
    folder, file = _damaged(run_folder, tmp_path, name)
    before = _tree(folder)
    code, out, err = run([command, folder], capfd)
    assert_refused(code, out, err, None)
    assert file.name in err and DAMAGES[name][2].split("'")[0] in err, err
    assert _tree(folder) == before  # no report "anyway", nothing half-written


@pytest.mark.parametrize("missing", MISSING)
@pytest.mark.parametrize("command", ["report", "animate", "load_result"])
def test_a_missing_file_is_named(missing, command, run_folder, tmp_path, capfd):
    folder = tmp_path / "scara"
    shutil.copytree(run_folder, folder)
    (folder / missing).unlink()
    if command == "load_result":
        with pytest.raises(ResultError, match=missing):
            load_result(folder)
        return
    code, out, err = run([command, folder], capfd)
    assert_refused(code, out, err, None)
    assert missing in err


@pytest.mark.parametrize("command", ["report", "animate"])
def test_a_folder_that_does_not_exist_says_so(command, tmp_path, capfd):
    code, out, err = run([command, tmp_path / "nowhere"], capfd)
    assert_refused(code, out, err, None)
    assert "no such folder" in err
    assert not (tmp_path / "nowhere").exists()


def test_animate_on_a_comparison_says_what_to_give(compare_folder, capfd):
    code, out, err = run(["animate", compare_folder], capfd)
    assert_refused(code, out, err, None)
    assert "comparison folder" in err and "asmc, smc" in err


def _csv(change):
    def apply(path: Path):
        lines = path.read_text().splitlines()
        path.write_text("\n".join(change(lines)) + "\n")

    return apply


COMPARISON_DAMAGES = {
    "garbage-row": (_csv(lambda ls: [*ls, "this,is,garbage"]), "line"),
    "text-metric": (_csv(lambda ls: [ls[0], ls[1].replace(",", ",x", 3).replace(",x", ",", 2),
                                     *ls[2:]]), "line 2"),
    "no-rows": (_csv(lambda ls: ls[:1]), "has no rows"),
    "bad-header": (_csv(lambda ls: ["a,b,c", *ls[1:]]), "header"),
    "empty": (lambda p: p.write_text(""), "empty"),
    "binary": (lambda p: p.write_bytes(b"\xff\xfe\x00"), "not UTF-8"),
    "nan-word": (_csv(lambda ls: [ls[0], ",".join(ls[1].split(",")[:3] + ["lots"]
                                                   + ls[1].split(",")[4:]), *ls[2:]]), "lots"),
}  # fmt: skip


@pytest.mark.parametrize("name", list(COMPARISON_DAMAGES))
def test_a_damaged_comparison_table_is_refused(name, compare_folder, tmp_path, capfd):
    folder = tmp_path / "cmp"
    shutil.copytree(compare_folder, folder)
    damage, words = COMPARISON_DAMAGES[name]
    damage(folder / "comparison.csv")
    before = _tree(folder)
    code, out, err = run(["report", folder], capfd)
    assert_refused(code, out, err, None)
    assert "comparison.csv" in err and words in err, err
    assert _tree(folder) == before


@pytest.mark.parametrize("how", ["gone", "damaged", "emptied"])
def test_a_comparison_whose_controller_folder_is_gone(how, compare_folder, tmp_path, capfd):
    folder = tmp_path / "cmp"
    shutil.copytree(compare_folder, folder)
    if how == "gone":
        shutil.rmtree(folder / "smc")
    elif how == "damaged":
        (folder / "smc" / "timeseries.npz").write_text("x")
    else:
        for f in (folder / "smc").iterdir():
            f.unlink()
    code, out, err = run(["report", folder], capfd)
    assert_refused(code, out, err, None)
    assert "smc" in err and ("is missing" in err or "npz" in err), err


def test_the_comparison_reports_when_whole(compare_folder, tmp_path, capfd):
    folder = tmp_path / "cmp"
    shutil.copytree(compare_folder, folder)
    code, out, err = run(["report", folder], capfd)
    assert code == 0, err
    assert (folder / "report.html").is_file() and (folder / "smc" / "report.html").is_file()


def test_an_npz_with_an_extra_member_that_is_not_an_array(run_folder, tmp_path):
    folder = tmp_path / "scara"
    shutil.copytree(run_folder, folder)
    with zipfile.ZipFile(folder / NPZ, "a") as z:
        z.writestr("notes.npy", b"not an npy file")
    with pytest.raises(ResultError, match="not a readable npz archive"):
        load_result(folder)


@pytest.fixture(scope="module")
def sweep_folder(tmp_path_factory) -> Path:
    import voltage_asmc as va

    base = tmp_path_factory.mktemp("sweep")
    (base / "base.yaml").write_text(f"base: {SCARA}\nsimulation: {{duration: 0.05}}\n")
    (base / "sweep.yaml").write_text("base: base.yaml\ngrid:\n  controller.k: [1, 2]\n")
    return va.run_sweep(base / "sweep.yaml", base / "out", jobs=1).out_dir


SWEEP_DAMAGES = {
    "garbage row": ("sweep.csv", _csv(lambda ls: [*ls, "garbage,row"]), "line 4"),
    "text metric": ("sweep.csv", _csv(lambda ls: [ls[0], ls[1].replace(",ok,", ",ok,")
                                                  .replace(ls[1].split(",")[2], "lots", 1),
                                                  *ls[2:]]), "not a number"),
    "bad status": ("sweep.csv", _csv(lambda ls: [ls[0], ls[1].replace(",ok,", ",great,"),
                                                 *ls[2:]]), "not a run's row"),
    "no header": ("sweep.csv", lambda p: p.write_text(""), "empty"),
    "other header": ("sweep.csv", _csv(lambda ls: ["a,b", *ls[1:]]), "header"),
    "sweep.yaml list": ("sweep.yaml", lambda p: p.write_text("- 1\n"), "mapping"),
    "sweep.yaml malformed": ("sweep.yaml", lambda p: p.write_text("a: [\n"), "YAML"),
    "sweep.csv gone": ("sweep.csv", lambda p: p.unlink(), "is missing"),
}  # fmt: skip


@pytest.mark.parametrize("name", list(SWEEP_DAMAGES))
def test_a_damaged_sweep_folder_gets_no_report(name, sweep_folder, tmp_path, capfd):
    folder = tmp_path / "sw"
    shutil.copytree(sweep_folder, folder)
    file, damage, words = SWEEP_DAMAGES[name]
    damage(folder / file)
    before = _tree(folder)
    code, out, err = run(["report", folder], capfd)
    assert_refused(code, out, err, None)
    assert file in err and words in err, err
    assert _tree(folder) == before


def test_the_sweep_reports_when_whole(sweep_folder, tmp_path, capfd):
    folder = tmp_path / "sw"
    shutil.copytree(sweep_folder, folder)
    code, _, err = run(["report", folder], capfd)
    assert code == 0, err


@pytest.mark.slow  # a fresh interpreter, a 150 s run
def test_a_report_reads_a_run_in_memory_that_does_not_grow_with_its_length(tmp_path):
    """``voltage-asmc simulate`` writes report.html from the folder it wrote, checking
    every member of timeseries.npz (read through, so the zip's CRC sees every byte) but
    keeping only t: a 150 s SCARA run (its log spooled to disk, more than 100,000
    samples) peaks within 25 MiB of a 28 s run (keeping its 54 logged numbers per sample
    would add 150,000 x 54 x 8 B = 65 MB).
    Neither scipy.linalg nor scipy.interpolate is imported for the default run
    (together about 50 MiB; the stability check of a sampled law and the spline
    references import them when used)."""
    code = (
        "import resource, sys, voltage_asmc as va\n"
        "from voltage_asmc.cli import main\n"
        "sys.argv = ['voltage-asmc', 'simulate', sys.argv[1], '--no-plots', '--no-html',\n"
        "            '--set', 'simulation.duration=' + sys.argv[2], '--out', sys.argv[3]]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,\n"
        "      sorted(m for m in ('scipy.linalg', 'scipy.interpolate') if m in sys.modules))\n"
    )
    config = str(Path(__file__).parents[1] / "configs" / "scara.yaml")
    peaks = {}
    for duration in ("28", "150"):
        out = subprocess.run(
            [sys.executable, "-c", code, config, duration, str(tmp_path / duration)],
            capture_output=True, text=True, check=True,
        )  # fmt: skip
        rss, imported = out.stdout.strip().splitlines()[-1].split(" ", 1)
        assert imported == "[]", imported
        assert (tmp_path / duration / "report.html").is_file()
        peaks[duration] = float(rss)
    assert peaks["150"] - peaks["28"] < 25, peaks


def test_a_corrupted_byte_of_a_signal_is_refused_without_keeping_the_signals(run_folder, tmp_path):
    """read_run(signals=False), the report's reader, still reads every member through:
    one byte of U's data changed (the zip's CRC-32 no longer matches) is refused."""
    folder = tmp_path / "run"
    shutil.copytree(run_folder, folder)
    path = folder / "timeseries.npz"
    raw = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as z:
        u = z.getinfo("U.npy")
    # the member's data: after its local header (30 bytes, name, extra), past the npy header
    start = u.header_offset + 30 + len(u.filename) + len(u.extra) + 200
    raw[start] ^= 0xFF
    path.write_bytes(bytes(raw))
    assert read_run(run_folder, signals=False).signals == {}
    with pytest.raises(ResultError, match="timeseries.npz"):
        read_run(folder, signals=False)
