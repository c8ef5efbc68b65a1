"""The documentation: generated reference pages are current, the generators produce
real tables, and the site builds with ``mkdocs build --strict`` (no warning)."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GEN = ROOT / "docs" / "gen"


def generator(name: str):
    """Import docs/gen/<name>.py (the generators import their helpers from docs/gen)."""
    if str(GEN) not in sys.path:
        sys.path.insert(0, str(GEN))
    spec = importlib.util.spec_from_file_location(f"docs_gen_{name}", GEN / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # a dataclass of the generator looks its module up
    spec.loader.exec_module(module)
    return module


def assert_committed_shape(name: str, out: Path) -> None:
    """The data a ``--quick`` run of docs/gen/<name>.py wrote into ``out/data`` is shaped
    like the committed full run's (docs/gen/_common.py ``shape_differences``): the same
    keys, files and columns, whatever the numbers."""
    import json

    from _common import shape_differences

    quick = json.loads((out / "data" / f"{name}.json").read_text())
    full = json.loads((ROOT / "docs" / "generated" / "data" / f"{name}.json").read_text())
    assert quick["quick"] is True and full["quick"] is False
    quick.pop("quick"), full.pop("quick")
    assert shape_differences(full, quick) == [], f"run python docs/gen/{name}.py"


@pytest.mark.parametrize(
    ("name", "page"),
    [("config_reference", "reference/config.md"), ("cli_reference", "reference/cli.md")],
)
def test_generated_reference_page_is_current(name, page):
    """The committed page equals what its generator writes from the code today."""
    committed = (ROOT / "docs" / page).read_text()
    assert generator(name).render() == committed, (
        f"docs/{page} is stale: run python docs/gen/{name}.py"
    )


def test_config_reference_lists_every_key_with_its_unit():
    """Every field of the schema and of every controller's gains has a row."""
    from voltage_asmc.config import Config, MotorsConfig, SimulationConfig
    from voltage_asmc.controllers import REGISTRY

    module = generator("config_reference")
    text = module.render()
    own = module.builtin(REGISTRY)
    assert {"asmc", "smc", "dsmc"} <= set(own)
    for model in (MotorsConfig, SimulationConfig, *(c.Params for c in own.values())):
        for name, field in model.model_fields.items():
            assert f"| `{field.alias or name}` |" in text, name
    assert "| `R` | number, per joint | `1.26` | [ohm] | > 0 |" in text
    assert "| `terms` | integer | `4` | [-] | >= 0, <= 50 |" in text
    for section in Config.model_fields:
        if section != "source":
            assert f"{{ #{section} }}" in text, section


def test_config_reference_notes_are_all_used():
    """No entry of the generator's unit table is left over from a removed key."""
    assert generator("config_reference").unused_notes() == []


def test_config_reference_refuses_an_undocumented_key(monkeypatch):
    """A key without a description or a NOTES entry stops the generator."""
    module = generator("config_reference")
    monkeypatch.delitem(module.NOTES, "motors.R")
    with pytest.raises(SystemExit, match="motors.R"):
        module.render()


def test_every_generated_fragment_is_included_once():
    """The pages include exactly the fragments in docs/generated (none missing, none
    left over from a removed table)."""
    pages = [p for p in (ROOT / "docs").rglob("*.md") if "generated" not in p.parts]
    included = []
    for page in pages:
        included += re.findall(r'^--8<-- "([^"]+)"$', page.read_text(), flags=re.M)
    files = sorted(p.name for p in (ROOT / "docs" / "generated").glob("*.md"))
    assert sorted(included) == files


@pytest.mark.slow
def test_comparison_generator_quick_run(tmp_path):
    """A real (shortened) compare run gives the verdict, one table row per metric and
    joint with a number (or n/a: the 3 s run never reaches the pulse) per controller, and
    the claims table with the measured ratios."""
    from voltage_asmc.results.metrics import REPORTED

    generator("comparison").main(["--quick", "--out", str(tmp_path)])
    assert_committed_shape("comparison", tmp_path)
    table = (tmp_path / "comparison_scara.md").read_text()
    assert "| metric, joint | asmc | smc | dsmc |" in table
    rows = [ln for ln in table.splitlines() if re.match(r"\| \w+, joint\d( \[.*\])? \|", ln)]
    assert len(rows) == 3 * len(REPORTED)
    for row in rows:
        cells = [c.strip().strip("*") for c in row.strip("|").split("|")][1:]
        assert len(cells) == 3
        assert all(c == "n/a" or float(c) >= 0 for c in cells)
    assert any(ln.startswith("- Proposed ASMC has the lowest steady") for ln in table.splitlines())
    assert "Quick mode" in table and "voltage-asmc compare configs/scara.yaml" in table
    claims = (tmp_path / "comparison_claims.md").read_text()
    ratio = re.search(r"chattering SMC / proposed \| ([0-9.e+-]+)", claims)
    assert ratio and float(ratio.group(1)) > 100
    assert (tmp_path / "comparison_dsmc.md").is_file()
    assert not (tmp_path / "comparison_ur5.md").exists()


@pytest.mark.slow
def test_mkdocs_build_strict(tmp_path):
    """The whole site builds without a single warning (broken link, missing include,
    docstring the API reference cannot render, page missing from the nav)."""
    pytest.importorskip("mkdocs")
    pytest.importorskip("mkdocstrings")
    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-f", "mkdocs.yml", "-d", site],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT / "src"), "NO_MKDOCS_2_WARNING": "1"},
        check=False,
    )
    assert done.returncode == 0, done.stderr[-4000:]
    for page in ("index.html", "errata/index.html", "reference/config/index.html"):
        assert (site / page).is_file(), page
    errata = (site / "errata" / "index.html").read_text()
    for anchor in ("erratum-eq-11", "erratum-eq-23", "erratum-eq-33", "erratum-saturation"):
        assert f'id="{anchor}"' in errata, anchor
    # equations render offline: no page loads a script from another host
    method = (site / "method" / "index.html").read_text()
    assert "mathjax/tex-svg.js" in method
    assert not re.findall(r'<script[^>]+src="https?://', method)


def test_the_math_renderer_is_bundled():
    """Every script of the site is a file of the docs (MathJax's tex-svg.js bundled
    with its licence), so that the equations render without a network connection."""
    text = (ROOT / "mkdocs.yml").read_text()
    block = re.search(r"^extra_javascript:\n((?:  - .*\n)+)", text, re.M)
    assert block, "mkdocs.yml has no extra_javascript list"
    scripts = re.findall(r"  - (\S+)", block.group(1))
    assert "javascripts/mathjax/tex-svg.js" in scripts
    for script in scripts:
        assert not re.match(r"https?://", script), script
        assert (ROOT / "docs" / script).is_file(), script
    assert "Apache License" in (ROOT / "docs/javascripts/mathjax/LICENSE").read_text()


def test_ablation_generator_keeps_the_mean_loop_gain():
    """theta normalised so that theta mean|Psi|^2 over a period is the full law's
    (750 x 2.3275 for m = 4); the mean of |Psi|^2 is 1 for Psi = [1] and, for Legendre
    polynomials of x = sin(phi), sum_j of the mean of zeta_j(sin phi)^2."""
    import numpy as np
    from numpy.polynomial import legendre

    module = generator("ablation")
    phi = np.linspace(0, 2 * np.pi, 20001)[:-1]
    for m in (0, 1, 4, 8):
        direct = np.mean(np.sum(legendre.legvander(np.sin(phi), m) ** 2, axis=1))
        assert module.mean_gain(m) == pytest.approx(direct, rel=1e-9)
        assert module.normalised_theta(m) * module.mean_gain(m) == pytest.approx(
            750 * module.mean_gain(4)
        )
    assert module.mean_gain(0) == 1.0


def test_sampling_generator_reads_a_sweep_table():
    """per_ts groups sweep.csv rows by Ts and controller; band() is rms a lambda /
    (Gamma Ts)."""
    import numpy as np

    module = generator("sampling")
    rows = []
    for Ts in ("0.001", "0.0001"):
        for name, scale in (("asmc", 1.0), ("smc", 4.0)):
            row = {"run_id": "0", "status": "ok", "error": "", "controller.type": name,
                   "simulation.control_period": Ts}  # fmt: skip
            for key in ("steady_rms_error", "steady_max_error", "chattering"):
                row.update({f"{key}_joint{j}": str(scale * j) for j in (1, 2, 3)})
            rows.append(row)
    data = module.per_ts(rows)
    assert list(data) == [0.0001, 0.001]
    np.testing.assert_allclose(data[0.001]["smc"]["steady_rms_error"], [4, 8, 12])
    assert module.band(np.array([1e-3]), np.array([0.5]), 1e-3)[0] == pytest.approx(0.5)


@pytest.mark.slow
def test_stability_generator_quick_run(tmp_path):
    """The check table: the mass x 20 SCARA's joint 1 fails, every other row passes."""
    generator("stability").main(["--quick", "--out", str(tmp_path)])
    assert_committed_shape("stability", tmp_path)
    rows = [ln for ln in (tmp_path / "stability_check.md").read_text().splitlines()
            if re.match(r"\| [^|]*\| joint\d", ln)]  # fmt: skip
    assert len(rows) == 9
    assert [("**failed**" in r) for r in rows] == [False] * 3 + [True] + [False] * 5


@pytest.mark.slow
def test_benchmark_generator_quick_run(tmp_path):
    """A real (shortened) benchmark gives a ranking per scenario with every controller of
    the shipped file, findings computed from it, and the heatmap."""
    import yaml

    generator("benchmark").main(["--quick", "--out", str(tmp_path / "gen")])
    assert_committed_shape("benchmark", tmp_path / "gen")
    spec = yaml.safe_load((ROOT / "configs" / "benchmark.yaml").read_text())
    table = (tmp_path / "gen" / "benchmark_leaderboard.md").read_text()
    for scenario in spec["scenarios"]:
        assert f"#### {scenario}\n" in table
    for name in spec["controllers"]:
        assert f"| `{name}` |" in table
    findings = (tmp_path / "gen" / "benchmark_findings.md").read_text()
    assert findings.count("tracks best") == len(spec["scenarios"])
    assert (tmp_path / "benchmark_heatmap.png").stat().st_size > 10_000


@pytest.mark.slow
def test_drive_generator_quick_run(tmp_path):
    """The drive effects' table: one row per scenario and controller, the elastic rows
    with the deflection, the hot-motor rows with R(T)/R_20 >= 1.3."""
    generator("drive").main(["--quick", "--out", str(tmp_path)])
    assert_committed_shape("drive", tmp_path)
    table = (tmp_path / "beyond_drive.md").read_text()
    rows = [line.split("|")[1:-1] for line in table.splitlines() if line.startswith("| ")]
    rows = [[c.strip() for c in r] for r in rows[1:] if r[0].strip() != "---"]
    assert [(r[0], r[1]) for r in rows[::3]] == [
        ("rigid", "asmc"),
        ("elastic", "asmc"),
        ("stiction", "asmc"),
        ("hot-motor", "asmc"),
    ]
    assert all(r[5] == "-" for r in rows if r[0] in ("rigid", "stiction"))
    assert all(float(v) > 0 for r in rows if r[0] == "elastic" for v in r[5].split(" / "))
    assert all(float(v) >= 1.3 for r in rows if r[0] == "hot-motor" for v in r[5].split(" / "))
    assert "Quick mode" in table


@pytest.mark.slow
def test_references_generator_quick_run(tmp_path):
    """A real (shortened) run of both shipped reference configs: one row each, the
    feasibility voltage below U_max, and for the circle the tool's distance in mm."""
    generator("references").main(["--quick", "--out", str(tmp_path)])
    assert_committed_shape("references", tmp_path)
    table = (tmp_path / "references.md").read_text()
    rows = {line.split("|")[1].strip(): line.split("|") for line in table.splitlines()
            if line.startswith("| `configs/")}  # fmt: skip
    assert set(rows) == {f"`configs/{c}.yaml`" for c in ("scara", "scara-ptp", "ur5-circle")}
    volts = re.match(r" ([0-9.]+) V of ([0-9.]+) V", rows["`configs/ur5-circle.yaml`"][3])
    assert volts and float(volts.group(1)) < float(volts.group(2))
    tool = re.match(r" tool0: ([0-9.e-]+) / ([0-9.e-]+) ", rows["`configs/ur5-circle.yaml`"][6])
    assert tool and 0 < float(tool.group(1)) <= float(tool.group(2))
    assert "Quick mode" in table
