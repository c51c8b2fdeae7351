"""Packaging: every package folder is listed in pyproject.toml and typed; data installed."""

from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]

DATA = {"urdf": "uvms_pin/bundled_urdf"}
"""Top-level data folders (not packages) -> their folder in the wheel (CMakeLists.txt)."""


def _top_level_packages() -> set[str]:
    found = set()
    for init in ROOT.glob("**/__init__.py"):
        rel = init.parent.relative_to(ROOT)
        if rel.parts[0] in ("tests", "build", ".venv", "mutants") or any(
            p.startswith(".") for p in rel.parts
        ):
            continue
        found.add(rel.parts[0])
    return found


def test_every_package_is_listed():
    """Every top-level package folder goes into the wheel as it is named (no renaming)."""
    copied = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["scikit-build"][
        "wheel"]["packages"]
    assert _top_level_packages() == set(copied)


def test_every_data_folder_is_installed():
    """The bundled URDFs are data (no __init__.py), each folder installed by CMakeLists.txt
    where bundled_urdf_path() looks in a non-editable install."""
    cmake = (ROOT / "CMakeLists.txt").read_text()
    for source, destination in DATA.items():
        assert not (ROOT / source / "__init__.py").exists()
        assert any((ROOT / source).glob("*.urdf"))
        assert f'"{source}:{destination}"' in cmake
    assert not set(DATA) & _top_level_packages()


def test_bundled_urdf_path_finds_the_installed_copy_first(tmp_path, monkeypatch):
    """Installed, the path is uvms_pin/bundled_urdf/; from a clone, urdf/ beside uvms_pin.

    Both layouts are laid out in tmp_path (the suite itself may run on either: a clone
    in development, the installed package in CI).
    """
    from uvms_pin.readers import safe_xml

    real = safe_xml.bundled_urdf_path()
    assert real.is_file() and real.name == "uvms_five_function.urdf"
    text = real.read_text()
    clone = tmp_path / "clone"
    (clone / "uvms_pin" / "readers").mkdir(parents=True)
    (clone / "urdf").mkdir()
    (clone / "urdf" / real.name).write_text(text)
    monkeypatch.setattr(safe_xml, "__file__", str(clone / "uvms_pin" / "readers" / "safe_xml.py"))
    assert safe_xml.bundled_urdf_path() == clone / "urdf" / real.name
    package = tmp_path / "site-packages" / "uvms_pin"
    (package / "readers").mkdir(parents=True)
    (package / "bundled_urdf").mkdir()
    (package / "bundled_urdf" / real.name).write_text(text)
    monkeypatch.setattr(safe_xml, "__file__", str(package / "readers" / "safe_xml.py"))
    assert safe_xml.bundled_urdf_path() == package / "bundled_urdf" / real.name


def test_sims_are_scripts_over_the_package():
    """sims/ holds runnable scripts (no package): each imports uvms_pin, nothing renamed."""
    assert not (ROOT / "sims" / "__init__.py").exists()
    for path in (ROOT / "sims").glob("*.py"):
        text = path.read_text()
        assert "uvms_sims" not in text and 'if __name__ == "__main__":' in text, path


def test_no_numba():
    """numba left with the compiled core of issue 13: nothing imports it."""
    for folder in ("uvms_pin", "hydrodynamics", "sims"):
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
