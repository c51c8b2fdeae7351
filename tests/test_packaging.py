"""Packaging: every package folder is listed in pyproject.toml and typed."""

from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
MAPPED = {"urdf": "uvms_pin.bundled_urdf", "sims": "uvms_sims", "benchmarks": "uvms_benchmarks"}


def test_every_package_is_listed():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    found = set()
    for init in ROOT.glob("**/__init__.py"):
        rel = init.parent.relative_to(ROOT)
        if rel.parts[0] in ("tests", "build", ".venv", "mutants") or any(
            p.startswith(".") for p in rel.parts
        ):
            continue
        top = MAPPED.get(rel.parts[0])
        name = ".".join(rel.parts) if top is None else ".".join((top, *rel.parts[1:]))
        found.add(name)
    assert found == listed


def test_py_typed_markers():
    assert (ROOT / "uvms_pin" / "py.typed").is_file()
    assert (ROOT / "hydrodynamics" / "py.typed").is_file()


def test_hydrodynamics_does_not_import_pinocchio():
    for path in (ROOT / "hydrodynamics").glob("**/*.py"):
        text = path.read_text()
        assert "import pinocchio" not in text and "from pinocchio" not in text, path
