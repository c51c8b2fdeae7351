"""The pdoc API reference builds without a warning (``python -m uvms_pin.docs_api``)."""

import sys

import pytest

from uvms_pin.docs_api import MODULES, APIReferenceError, build_api_reference, main

pytestmark = pytest.mark.docs


@pytest.mark.slow
def test_api_reference_builds_without_warnings(tmp_path):
    files = build_api_reference(tmp_path / "api")
    names = {path.relative_to(tmp_path / "api").as_posix() for path in files}
    expected = {"uvms_pin.html", "hydrodynamics.html", "uvms_pin/kane.html", "uvms_pin/sim.html",
                "uvms_pin/viz.html", "uvms_pin/actuation.html"}
    assert expected <= names
    assert set(MODULES) == {"uvms_pin", "hydrodynamics", "uvms_pin.kane", "uvms_pin.sim",
                            "uvms_pin.viz", "uvms_pin.actuation"}
    page = (tmp_path / "api" / "uvms_pin.html").read_text(encoding="utf-8")
    assert "forward_dynamics" in page


@pytest.mark.slow
def test_a_pdoc_warning_fails_the_build(tmp_path, monkeypatch):
    (tmp_path / "p1_bad_module.py").write_text(
        '"""A module whose __all__ names what it lacks."""\n\n__all__ = ["missing"]\n',
        encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(APIReferenceError, match="pdoc warned .* 'missing'"):
        build_api_reference(tmp_path / "api", ["p1_bad_module"])
    sys.modules.pop("p1_bad_module", None)


@pytest.mark.slow
def test_command_line_writes_the_reference(tmp_path, capsys):
    assert main(["-o", str(tmp_path / "api")]) == 0
    assert "HTML files" in capsys.readouterr().out
