"""Shared fixtures: paths of the repository's configs and URDF, and the default SCARA run."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def scara_config() -> Path:
    return ROOT / "configs" / "scara.yaml"


@pytest.fixture(scope="session")
def ur5_config() -> Path:
    return ROOT / "configs" / "ur5.yaml"


@pytest.fixture(scope="session")
def panda_config() -> Path:
    return ROOT / "configs" / "panda.yaml"


@pytest.fixture(scope="session")
def scara_urdf() -> Path:
    return ROOT / "urdf" / "scara.urdf"


@pytest.fixture(scope="session")
def scara_result(scara_config):
    """The default run of configs/scara.yaml (28 s of the paper's SCARA, a Result),
    computed once; tests only read it."""
    import voltage_asmc as va

    return va.simulate(va.load_config(scara_config))


@pytest.fixture(scope="session")
def browser():
    """One headless Debian chromium for every browser test (skipped without it)."""
    from browser_pages import CHROMIUM, chromium_context

    if not CHROMIUM.exists():
        pytest.skip("Debian chromium is not installed (.ci/run installs it with apt-get)")
    with chromium_context() as context:
        yield context
