"""A body in the water without mass is refused (uvms_pin.readers.massless), unless allowed."""

import pytest

from uvms_pin.cli import EXIT_ERROR, main
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane import KaneUVMS
from uvms_pin.system import UVMS

from helpers import box, joint, link, robot


def _arm(arm_link: str, extra: str = "", kind: str = "revolute") -> str:
    return robot(link("base", box("0.4 0.4 0.4"), mass=20.0), arm_link,
                 joint("j", "base", "arm", kind=kind, xyz="0 0 0.3", axis="1 0 0"), extra)


NO_INERTIAL = _arm(link("arm", box("0.1 0.1 0.3"), mass=None))
"""The common mistake: a moving link with collision geometry and no <inertial>."""


@pytest.mark.parametrize("loader", [UVMS.from_urdf, KaneUVMS.from_urdf])
def test_a_moving_link_with_geometry_and_no_inertial_is_refused(write_urdf, loader):
    path = write_urdf(NO_INERTIAL)
    with pytest.raises(URDFStructureError) as err:
        loader(path)
    message = str(err.value)
    assert "link 'arm'" in message and "joint 'j'" in message
    assert "mass must be > 0, got 0" in message
    assert "add an <inertial>" in message and "allow_massless=True" in message
    assert str(path) in message


def test_allow_massless_keeps_the_old_reading(write_urdf):
    uvms = UVMS.from_urdf(write_urdf(NO_INERTIAL), allow_massless=True)
    arm = uvms.bodies["arm"]
    assert arm.mass == 0.0 and arm.volume == pytest.approx(0.1 * 0.1 * 0.3)
    kane = KaneUVMS.from_urdf(write_urdf(NO_INERTIAL), allow_massless=True)
    assert kane.nv == uvms.nv


def test_an_explicit_mass_of_zero_is_refused_the_same_way(write_urdf):
    text = _arm(link("arm", box("0.1 0.1 0.3"), mass=0.0))
    with pytest.raises(URDFStructureError, match=r"link 'arm'.*mass must be > 0, got 0"):
        UVMS.from_urdf(write_urdf(text))


def test_a_massless_root_with_geometry_is_refused(write_urdf):
    text = robot(link("base", box("0.4 0.4 0.4"), mass=None))
    with pytest.raises(URDFStructureError, match=r"the root body 'base'"):
        UVMS.from_urdf(write_urdf(text))


def test_volume_only_counts_as_in_the_water(write_urdf):
    hydro = '<hydrodynamics><volume value="0.002"/></hydrodynamics>'
    text = _arm(link("arm", hydro, mass=None))
    with pytest.raises(URDFStructureError, match=r"link 'arm'"):
        UVMS.from_urdf(write_urdf(text))


def test_massless_frames_stay_fine(write_urdf):
    # a frame on a movable joint, without anything in the water
    UVMS.from_urdf(write_urdf(_arm(link("arm", mass=None) + "")), locked_joints=("j",))
    # geometry on a massless link fixed to a body that has mass: lumped into it
    text = _arm(link("arm", box("0.1 0.1 0.3"), mass=1.0),
                link("tool", box("0.05 0.05 0.05"), mass=None)
                + joint("tool_joint", "arm", "tool", kind="fixed", xyz="0 0 0.3"))
    uvms = UVMS.from_urdf(write_urdf(text))
    assert uvms.bodies["tool"].volume == pytest.approx(0.05**3)


def test_a_massless_link_with_geometry_whose_fixed_child_has_mass_is_a_body_with_mass(
        write_urdf):
    text = _arm(link("arm", box("0.1 0.1 0.3"), mass=None),
                link("weight", box("0.05 0.05 0.05"), mass=2.0)
                + joint("weight_joint", "arm", "weight", kind="fixed", xyz="0 0 0.3"))
    uvms = UVMS.from_urdf(write_urdf(text))
    assert uvms.model.inertias[uvms.model.getJointId("j")].mass == pytest.approx(2.0)


def test_a_locked_joint_lumps_its_massless_child_into_the_parent(write_urdf):
    with pytest.raises(URDFStructureError):
        UVMS.from_urdf(write_urdf(NO_INERTIAL), locked_joints=())
    uvms = UVMS.from_urdf(write_urdf(NO_INERTIAL), locked_joints=("j",))
    assert uvms.nv == 6


@pytest.mark.cli
def test_the_cli_refuses_it_in_one_line_and_allow_massless_reads_it(write_urdf, capsys):
    path = write_urdf(NO_INERTIAL)
    assert main(["info", str(path)]) == EXIT_ERROR
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--allow-massless" in err
    assert main(["info", str(path), "--allow-massless"]) == 0
    capsys.readouterr()
    # uvms check takes the option too: past the refusal, the massless link (no inertia
    # on its axis) is what the Kane path's mass matrix then reports
    main(["check", str(path), "--states", "1", "--allow-massless"])
    assert "mass must be > 0" not in capsys.readouterr().err
