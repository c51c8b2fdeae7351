"""A free joint that moves (almost) no inertia is refused at load, naming it and the fix."""

from __future__ import annotations

import numpy as np
import pytest
from uuv_plugin_files import rotor, thruster_plugin, vehicle

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.model.undriven_joints import INERTIA_RATIO


def spinner(inertia: str, mass: str = "0.001", kind: str = "continuous") -> str:
    """A wheel on the axis of its joint; a sphere in the water (no added inertia about it)."""
    limit = '<limit lower="0" upper="0.1" effort="1" velocity="1"/>' if kind == "prismatic" else ""
    shape = ('<collision><geometry><sphere radius="0.01"/></geometry></collision>'
             if float(mass) > 0 else "")
    return vehicle(
        f'<link name="wheel"><inertial><mass value="{mass}"/><inertia ixx="{inertia}" ixy="0" '
        f'ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/></inertial>{shape}</link>'
        f'<joint name="spin" type="{kind}"><parent link="base"/><child link="wheel"/>'
        f'<origin xyz="-0.5 0 0"/><axis xyz="1 0 0"/>{limit}</joint>')


def test_a_zero_inertia_joint_nothing_drives_is_refused_with_the_fix():
    with pytest.raises(URDFStructureError) as info:
        UVMS.from_urdf_text(spinner("0"))
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("file '<string>', joint 'spin': it moves link(s) 'wheel' of "
                              "inertia about its axis 0 kg m^2")
    assert "the dynamics is singular" in message
    assert ("lock it (--lock spin on the command line, locked_joints=[..., 'spin'] in the "
            "API) or give its link(s) inertia") in message
    assert UVMS.from_urdf_text(spinner("0"), locked_joints=["spin"]).nv == 6


def test_the_threshold_is_relative_to_the_vehicles_inertia():
    # the vehicle's largest rotational diagonal entry (rigid 3 kg m^2 plus added inertia)
    M = UVMS.from_urdf_text(spinner("1e-3")).mass_matrix(np.r_[np.zeros(6), 1.0, 0.0])
    reference = float(M[3:6, 3:6].diagonal().max())
    below, above = 0.5 * INERTIA_RATIO * reference, 2.0 * INERTIA_RATIO * reference
    with pytest.raises(URDFStructureError, match="the dynamics is singular"):
        UVMS.from_urdf_text(spinner(f"{below!r}"))
    assert UVMS.from_urdf_text(spinner(f"{above!r}")).nv == 7
    assert UVMS.from_urdf_text(spinner("1e-7")).nv == 7  # a light encoder is fine


def test_a_massless_prismatic_joint_is_refused_in_kg():
    with pytest.raises(URDFStructureError, match=r"of mass 0 kg \(the vehicle's: "):
        UVMS.from_urdf_text(spinner("0", mass="0", kind="prismatic"))


def test_a_rotor_a_plugin_drives_is_locked_before_the_check():
    assert UVMS.from_urdf_text(vehicle(rotor("t0"), thruster_plugin("t0", 0))).nv == 6
