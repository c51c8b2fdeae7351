"""Shared fixtures; the shared test models are in tests/models.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import models

DATA = models.DATA
#: The models of tests/data the cross-checks run on, by name (tests/models.py builds them).
TEST_URDFS = {name: models.TEST_URDFS[name] for name in models.CHECKED_TEST_MODELS}


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def bundled():
    """The default bundled model, built once per session (tests/models.py)."""
    return models.uvms()


@pytest.fixture
def write_urdf(tmp_path):
    """Write URDF text into a temporary file and return its path."""

    def write(text: str, name: str = "model.urdf") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write
