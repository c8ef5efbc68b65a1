"""The generated fragments of the docs (``docs/generated/*.md``) match their generators.

A run generator (``docs/gen/<name>.py`` with ``measure`` and ``render``) stores what its
study measured as ``docs/generated/data/<name>.json``. Without the minutes of the
studies, CI checks here that:

* rendering every committed data file again gives the committed fragments, byte for
  byte (a fragment edited by hand, or a generator whose wording or tables changed
  without a regeneration, fails);
* every fragment comes from exactly one generator;
* the committed data comes from full runs, not ``--quick`` ones;
* a real ``--quick`` run of the cheap generators gives data shaped like the committed
  data (the same files written, metric keys, table columns): a fragment that lists a
  file ``simulate`` no longer writes, or a metric the tool no longer computes, fails.

What it cannot see: numbers that drift because the numerics changed (a quick run is
shorter), and timings. ``python docs/gen/<name>.py`` regenerates both.
"""

from __future__ import annotations

import json
import sys

import pytest

from test_docs import GEN, assert_committed_shape, generator

GENERATED = GEN.parent / "generated"
DATA = GENERATED / "data"


def _run_generators() -> list[str]:
    return sorted(
        p.stem
        for p in GEN.glob("*.py")
        if not p.stem.startswith("_") and "def measure(" in p.read_text()
    )


RUN_GENERATORS = _run_generators()


def committed(name: str) -> dict:
    return json.loads((DATA / f"{name}.json").read_text())


def rendered(name: str) -> dict[str, str]:
    module = generator(name)
    if name in RUN_GENERATORS:
        return module.render(committed(name))
    return module.fragments()


def test_the_run_generators_are_found():
    """The discovery above sees the generators the docs rely on (not an empty list that
    would make the checks below pass vacuously)."""
    assert {"simulate", "benchmark", "comparison", "tune", "sweeps"} <= set(RUN_GENERATORS)
    assert sorted(p.stem for p in DATA.glob("*.json")) == RUN_GENERATORS


@pytest.mark.parametrize("name", [*RUN_GENERATORS, "controllers"])
def test_committed_fragments_are_what_the_generator_renders(name):
    """``render(data/<name>.json)`` equals each committed fragment of the generator."""
    for fragment, text in rendered(name).items():
        path = GENERATED / fragment
        assert path.is_file(), f"docs/generated/{fragment} is missing: run docs/gen/{name}.py"
        source = f"data/{name}.json" if name in RUN_GENERATORS else "the code"
        assert path.read_text() == text, (
            f"docs/generated/{fragment} is not what docs/gen/{name}.py renders from "
            f"{source}: run python docs/gen/{name}.py (--render: from the stored data, "
            "after a change of wording only)"
        )


@pytest.mark.parametrize("name", RUN_GENERATORS)
def test_committed_data_comes_from_a_full_run(name):
    data = committed(name)
    assert data["generator"] == name
    assert data["quick"] is False, f"data/{name}.json is from a --quick run"


def test_every_fragment_has_one_generator():
    owners: dict[str, list[str]] = {}
    for name in [*RUN_GENERATORS, "controllers"]:
        for fragment in rendered(name):
            owners.setdefault(fragment, []).append(name)
    files = sorted(p.name for p in GENERATED.glob("*.md"))
    assert sorted(owners) == files
    assert all(len(v) == 1 for v in owners.values()), owners


def test_shape_differences_sees_a_missing_file_and_a_new_kind():
    """The comparison the quick-run checks use (docs/gen/_common.py)."""
    if str(GEN) not in sys.path:
        sys.path.insert(0, str(GEN))
    from _common import shape_differences

    full = {"files": {"a.png": 10, "timeseries.csv": 5}, "rows": [["asmc", 1.0], ["smc", 2.0]]}
    same = {"files": {"a.png": 12, "timeseries.csv": 1}, "rows": [["asmc", None]]}
    assert shape_differences(full, same) == []
    gone = {"files": {"a.png": 12}, "rows": [["asmc", 1.0]]}
    assert shape_differences(full, gone) == [
        "data.files: keys only committed ['timeseries.csv'], only in the quick run []"
    ]
    text = {"files": {"a.png": 1, "timeseries.csv": 1}, "rows": [["asmc", "1.0"]]}
    assert shape_differences(full, text) == [
        "data.rows[0][1]: number in the committed data, str in the quick run"
    ]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["simulate", "tune", "sweeps", "accuracy"])
def test_quick_run_has_the_committed_shape(name, tmp_path):
    """A real ``--quick`` run writes data shaped like the committed full run's (the
    other generators' quick runs are checked so in tests/test_docs.py)."""
    assert generator(name).main(["--quick", "--out", str(tmp_path)]) == 0
    assert_committed_shape(name, tmp_path)
