"""xacro inputs: arguments, macros, includes, $(find), the file rule and the errors."""

import pytest

from uvms_pin.cli import EXIT_ERROR, main
from uvms_pin.errors import UnsafeXMLError, URDFError
from uvms_pin.system import UVMS

pytest.importorskip("xacro")

MACROS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="body" params="name mass size">
    <link name="${name}">
      <inertial><mass value="${mass}"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
      <collision><geometry><box size="${size}"/></geometry></collision>
    </link>
  </xacro:macro>
</robot>
"""

ROBOT = """<?xml version="1.0"?>
<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="mass" default="80"/>
  <xacro:include filename="{include}"/>
  <xacro:body name="vehicle" mass="$(arg mass)" size="0.7 0.5 0.5"/>
  {extra}
</robot>
"""


def _files(tmp_path, include="macros.xacro", extra=""):
    (tmp_path / "macros.xacro").write_text(MACROS)
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(ROBOT.format(include=include, extra=extra))
    return path


def test_xacro_expands_with_arguments(tmp_path):
    path = _files(tmp_path)
    assert UVMS.from_urdf(path).total_mass == pytest.approx(80.0)
    assert UVMS.from_urdf(path, xacro_args={"mass": "120"}).total_mass == pytest.approx(120.0)


def test_find_uses_the_package_roots(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "macros.xacro").write_text(MACROS)
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(ROBOT.format(include="$(find mypkg)/macros.xacro", extra=""))
    with pytest.raises(URDFError, match=r"robot.urdf.xacro.*find mypkg.*unknown package.*"
                                        r"--package-path mypkg=DIR"):
        UVMS.from_urdf(path)
    with pytest.raises(URDFError) as refused:
        UVMS.from_urdf(path)
    assert "<class" not in str(refused.value)  # xacro's exception names its class: not shown
    uvms = UVMS.from_urdf(path, package_paths={"mypkg": pkg})
    assert uvms.total_mass == pytest.approx(80.0)


def test_include_outside_the_folder_is_not_read(tmp_path):
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "macros.xacro").write_text(MACROS)
    path = inner / "robot.urdf.xacro"
    path.write_text(ROBOT.format(include="../macros.xacro", extra=""))
    with pytest.raises(URDFError, match="outside the allowed folders"):
        UVMS.from_urdf(path)


def test_errors_name_the_file_and_the_macro(tmp_path):
    bad = '<xacro:body name="arm" mass="${undefined_symbol}" size="1 1 1"/>'
    path = _files(tmp_path, extra=bad)
    with pytest.raises(URDFError, match=r"robot.urdf.xacro.*in macro 'body'.*undefined_symbol"):
        UVMS.from_urdf(path)


def test_dtd_in_an_include_is_refused(tmp_path):
    path = _files(tmp_path)
    (tmp_path / "macros.xacro").write_text(
        '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa">]>' + MACROS.split("?>", 1)[1])
    with pytest.raises(UnsafeXMLError, match="macros.xacro"):
        UVMS.from_urdf(path)


@pytest.mark.cli
def test_cli_arg(tmp_path, capsys):
    path = _files(tmp_path)
    assert main(["info", str(path), "--arg", "mass:=95"]) == 0
    assert "mass 95 kg" in capsys.readouterr().out
    assert main(["info", str(path), "--arg", "nomass:=1"]) == EXIT_ERROR  # the expansion
    assert main(["info", str(path), "--arg", "mass=1"]) == 2  # argparse: one line
    assert "expected name:=value" in capsys.readouterr().err


def test_xacro_warnings_are_one_line_project_warnings(tmp_path, capsys):
    """xacro prints a warning and then its macro and file stack on stderr; it is one
    UVMSWarning naming the innermost macro and file, and stderr stays quiet."""
    from uvms_pin.errors import UVMSWarning
    from uvms_pin.readers.xacro_source import expand_xacro

    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<xacro:macro name="m"><xacro:property name="range" value="1" scope="global"/>'
                    '<link name="a"/></xacro:macro><xacro:m/><xacro:m/></robot>')
    with pytest.warns(UVMSWarning) as record:
        text = expand_xacro(path)
    assert '<link name="a"/>' in text
    notes = [str(w.message) for w in record if "xacro:" in str(w.message)]
    assert len(notes) == 1  # the same warning twice is said once
    assert "xacro: redefining global symbol: range (in macro m, file " in notes[0]
    assert "\n" not in notes[0]
    assert capsys.readouterr().err == ""
