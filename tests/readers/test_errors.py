"""Each kind of bad URDF gets its own clear error naming the file, element and value."""

import pytest

from uvms_pin import UVMS
from uvms_pin.errors import (
    HydroModelError,
    UnsafeXMLError,
    URDFError,
    URDFFileNotFoundError,
    URDFStructureError,
)

from helpers import box, cylinder, joint, link, robot, single_body_urdf


def load(path):
    return UVMS.from_urdf(path)


def test_missing_file(tmp_path):
    missing = tmp_path / "nope.urdf"
    with pytest.raises(URDFFileNotFoundError, match="nope.urdf") as info:
        load(missing)
    assert isinstance(info.value, FileNotFoundError)


def test_malformed_xml(write_urdf):
    path = write_urdf("<robot name='x'><link name='a'></robot>")
    with pytest.raises(URDFError, match=r"model.urdf.*malformed XML.*line 1"):
        load(path)


def test_not_a_robot(write_urdf):
    with pytest.raises(URDFError, match="root element must be <robot>"):
        load(write_urdf("<sdf/>"))


def test_billion_laughs_is_refused_not_expanded(write_urdf):
    bomb = (
        '<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY lol "lol">'
        '<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">'
        '<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>'
        '<robot name="&lol3;"><link name="a"/></robot>'
    )
    with pytest.raises(UnsafeXMLError, match="refused"):
        load(write_urdf(bomb))


def test_external_entity_is_refused(write_urdf, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("secret")
    xxe = (
        f'<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>'
        '<robot name="&x;"><link name="a"/></robot>'
    )
    with pytest.raises(UnsafeXMLError):
        load(write_urdf(xxe))


def test_link_with_explicit_values_but_no_geometry_or_volume(write_urdf):
    # without explicit values it is a link with mass only (tests/readers/test_gazebo_semantics.py)
    text = single_body_urdf("", mass=2.0,
                            hydro='<hydrodynamics><drag coefficient="1.0"/></hydrodynamics>')
    with pytest.raises(HydroModelError, match=r"link 'body'.*no collision geometry"):
        load(write_urdf(text))


def test_mesh_geometry_without_override(write_urdf):
    mesh = '<collision><geometry><mesh filename="hull.stl"/></geometry></collision>'
    with pytest.raises(HydroModelError, match=r"link 'body'.*mesh"):
        load(write_urdf(single_body_urdf(mesh)))


@pytest.mark.parametrize(
    "collision, message",
    [
        (box("0.4 -0.3 0.2"), r"link 'body'.*box size must be > 0.*-0.3"),
        (box("0.4 0 0.2"), r"link 'body'.*box size must be > 0"),
        (cylinder(radius=-0.05), r"link 'body'.*cylinder radius must be > 0, got -0.05"),
        (cylinder(length=0), r"link 'body'.*cylinder length must be > 0, got 0"),
        ('<collision><geometry><sphere radius="abc"/></geometry></collision>',
         r"link 'body'.*sphere radius must be a number, got 'abc'"),
    ],
)
def test_non_positive_or_bad_dimension(write_urdf, collision, message):
    with pytest.raises(URDFStructureError, match=message):
        load(write_urdf(single_body_urdf(collision)))


@pytest.mark.parametrize("mass", [0.0, -1.0])
def test_non_positive_mass(write_urdf, mass):
    with pytest.raises(URDFStructureError, match=rf"link 'body'.*mass must be > 0, got {mass:g}"):
        load(write_urdf(single_body_urdf(box(), mass=mass)))


@pytest.mark.parametrize("volume", ["0", "-0.01"])
def test_non_positive_volume_override(write_urdf, volume):
    hydro = f'<hydrodynamics><volume value="{volume}"/></hydrodynamics>'
    with pytest.raises(HydroModelError, match=r"link 'body' <hydrodynamics>.*volume must be"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_added_mass_wrong_count(write_urdf):
    hydro = "<hydrodynamics><added_mass>" + " 1" * 35 + "</added_mass></hydrodynamics>"
    with pytest.raises(HydroModelError, match=r"link 'body'.*needs 36 numbers, got 35"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_added_mass_non_numeric(write_urdf):
    hydro = "<hydrodynamics><added_mass>" + " 1" * 35 + " x</added_mass></hydrodynamics>"
    with pytest.raises(HydroModelError, match=r"link 'body'.*must be numeric"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_drag_coefficient_non_numeric(write_urdf):
    hydro = '<hydrodynamics><drag coefficient="big"/></hydrodynamics>'
    with pytest.raises(HydroModelError, match=r"link 'body'.*<drag coefficient> must be numeric"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_unknown_hydrodynamics_child(write_urdf):
    hydro = '<hydrodynamics><lift coefficient="1"/></hydrodynamics>'
    with pytest.raises(HydroModelError, match=r"unknown child <lift>"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_unknown_joint_type(write_urdf):
    text = robot(link("a", box()), link("b", box()),
                 joint("j", "a", "b", kind="floating"))
    with pytest.raises(URDFStructureError, match=r"joint 'j'.*unknown or unsupported joint type "
                                                 r"'floating'"):
        load(write_urdf(text))


def test_joint_to_undefined_link(write_urdf):
    text = robot(link("a", box()), joint("j", "a", "ghost"))
    with pytest.raises(URDFStructureError, match=r"joint 'j'.*child link 'ghost' is not defined"):
        load(write_urdf(text))


def test_two_roots(write_urdf):
    text = robot(link("a", box()), link("b", box()))
    with pytest.raises(URDFStructureError, match="exactly one root link"):
        load(write_urdf(text))


def test_errors_are_value_errors_and_uvms_errors(tmp_path):
    from uvms_pin import UVMSError

    with pytest.raises(ValueError):
        load(tmp_path / "nope.urdf")
    with pytest.raises(UVMSError):
        load(tmp_path / "nope.urdf")


def test_locking_an_unknown_joint(write_urdf):
    text = robot(link("a", box()), link("b", box()), joint("j", "a", "b"))
    with pytest.raises(URDFStructureError, match=r"joint 'nope'.*cannot lock"):
        UVMS.from_urdf(write_urdf(text), locked_joints=("nope",))
    with pytest.raises(URDFStructureError, match=r"joint 'j'.*outside the limits"):
        UVMS.from_urdf(write_urdf(text), locked_joints=("j",), lock_positions={"j": 3.0})


def _matrix_text(M):
    return " ".join(f"{x:.6g}" for x in M.ravel())


def test_non_symmetric_added_mass_override_names_the_link(write_urdf):
    import numpy as np

    M = np.eye(6)
    M[0, 1] = 0.5
    hydro = f"<hydrodynamics><added_mass>{_matrix_text(M)}</added_mass></hydrodynamics>"
    with pytest.raises(HydroModelError, match=r"link 'body' <hydrodynamics>.*symmetric"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))


def test_indefinite_added_mass_override_names_the_link(write_urdf):
    import numpy as np

    M = np.diag([1.0, 1.0, -0.5, 0.1, 0.1, 0.1])
    hydro = f"<hydrodynamics><added_mass>{_matrix_text(M)}</added_mass></hydrodynamics>"
    with pytest.raises(HydroModelError, match=r"link 'body'.*positive semi-definite.*-0.5"):
        load(write_urdf(single_body_urdf(box(), hydro=hydro)))
