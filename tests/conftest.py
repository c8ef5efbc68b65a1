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
def panda_config() -> Path:
    return ROOT / "configs" / "panda.yaml"


@pytest.fixture(scope="session")
def scara_urdf() -> Path:
    return ROOT / "urdf" / "scara.urdf"
