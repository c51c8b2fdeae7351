"""Packaging: every package folder is listed in pyproject.toml and typed."""

from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]


RENAMED = {"urdf": "uvms_pin/bundled_urdf", "sims": "uvms_sims",
           "benchmarks": "uvms_benchmarks"}


def test_every_package_is_listed():
    """Every top-level package folder goes into the wheel: copied or installed renamed."""
    copied = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["scikit-build"][
        "wheel"]["packages"]
    found = set()
    for init in ROOT.glob("**/__init__.py"):
        rel = init.parent.relative_to(ROOT)
        if rel.parts[0] in ("tests", "build", ".venv", "mutants") or any(
            p.startswith(".") for p in rel.parts
        ):
            continue
        found.add(rel.parts[0])
    assert found == set(copied) | set(RENAMED)
    cmake = (ROOT / "CMakeLists.txt").read_text()
    for source, destination in RENAMED.items():
        assert f'"{source}:{destination}"' in cmake


def test_no_numba():
    """numba left with the compiled core of issue 13: nothing imports it."""
    for folder in ("uvms_pin", "hydrodynamics", "sims", "benchmarks"):
        for path in (ROOT / folder).glob("**/*.py"):
            text = path.read_text()
            assert "import numba" not in text and "from numba" not in text, path


def test_py_typed_markers():
    assert (ROOT / "uvms_pin" / "py.typed").is_file()
    assert (ROOT / "hydrodynamics" / "py.typed").is_file()


def test_hydrodynamics_does_not_import_pinocchio():
    for path in (ROOT / "hydrodynamics").glob("**/*.py"):
        text = path.read_text()
        assert "import pinocchio" not in text and "from pinocchio" not in text, path
