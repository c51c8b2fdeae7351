"""Shared fixtures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
TEST_URDFS = {name: DATA / f"{name}.urdf" for name in ("arm6", "branched", "shapes", "damped")}


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def bundled():
    from uvms_pin import UVMS

    return UVMS.from_urdf()


@pytest.fixture
def write_urdf(tmp_path):
    """Write URDF text into a temporary file and return its path."""

    def write(text: str, name: str = "model.urdf") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write
