"""Every script under examples/ runs in its quick mode and writes what it says."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

EXAMPLES = {
    "paper_figures.py": [
        "asmc/figures/errors.png",
        "asmc/figures/legendre.png",
        "figures/compare_errors.png",
    ],
    "ur5_and_panda.py": [
        "ur5/figures/voltages.png",
        "panda/figures/errors.png",
        "panda/metrics.json",
    ],
    "custom_controller.py": ["pd/metrics.json", "figures/compare_disturbance.png"],
}


def test_every_example_is_tested(root):
    assert sorted(p.name for p in (root / "examples").glob("*.py")) == sorted(EXAMPLES)


@pytest.mark.slow
@pytest.mark.parametrize("script", list(EXAMPLES))
def test_example_runs_quick(script, tmp_path, root):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(root / "src"), env.get("PYTHONPATH", "")])
    done = subprocess.run(
        [sys.executable, str(root / "examples" / script), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    for rel in EXAMPLES[script]:
        assert (tmp_path / rel).stat().st_size > 0, rel
    assert "Traceback" not in done.stderr
