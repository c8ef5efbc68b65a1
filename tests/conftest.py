"""Shared fixtures: paths of the repository's configs and URDF."""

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
def browser():
    """One headless Debian chromium for every browser test (skipped without it)."""
    from browser_pages import CHROMIUM, chromium_context

    if not CHROMIUM.exists():
        pytest.skip("Debian chromium is not installed (.ci/run installs it with apt-get)")
    with chromium_context() as context:
        yield context
