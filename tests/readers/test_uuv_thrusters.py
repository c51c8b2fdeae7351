"""UUV Simulator's thruster plugin: every element read, the mapping to a ThrusterSpec,
the force limits, the rotor joint locked on both paths, and what is refused."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation
from uuv_plugin_files import BASIC, rotor, thruster_plugin, vehicle

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_description, parse_urdf_text
from uvms_pin.readers.uuv_thruster_model import BasicConversion, LinearInterpConversion

ALL_ELEMENTS = ("<gain>2.5</gain><clampMin>-40</clampMin><clampMax>30</clampMax>"
                "<thrustMin>-45</thrustMin><thrustMax>55</thrustMax>"
                "<thrust_efficiency>0.9</thrust_efficiency>"
                "<propeller_efficiency>0.8</propeller_efficiency>")


def describe(text: str):
    return parse_description(parse_urdf_text(text))


def test_every_element_is_read_as_the_file_gives_it():
    text = vehicle(rotor("t0", xyz="-0.5 0 0"),
                   thruster_plugin("t0", 7, ALL_ELEMENTS,
                                   filename="libuuv_thruster_plugin.so"))
    (spec,) = describe(text).thrusters
    model = spec.provenance
    assert model.plugin == ("<gazebo><plugin filename='libuuv_thruster_plugin.so' "
                            "name='t0_model'>")
    assert (model.thruster_id, model.link_name, model.joint_name) == (7, "t0", "t0_joint")
    assert (model.gain, model.clamp_min, model.clamp_max) == (2.5, -40.0, 30.0)
    assert (model.thrust_min, model.thrust_max) == (-45.0, 55.0)
    assert (model.thrust_efficiency, model.propeller_efficiency) == (0.9, 0.8)
    assert model.dynamics.type == "FirstOrder"
    assert model.dynamics.parameters == (("timeConstant", 0.05),)
    assert model.conversion == BasicConversion(0.0002)
    assert any("not simulated" in note for note in model.notes)


def test_point_and_direction_are_the_rotor_com_and_joint_axis_in_the_parent_frame():
    rpy = (0.2, -0.4, 0.9)
    text = vehicle(rotor("t0", xyz="0.5 -0.2 0.1", rpy=" ".join(map(str, rpy)),
                         axis="0 0.6 0.8", com="0.01 0.02 -0.03"),
                   thruster_plugin("t0", 0))
    (spec,) = describe(text).thrusters
    R = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF: Rz(yaw) Ry(pitch) Rx(roll)
    assert spec.link == "base" and spec.name == "t0"
    np.testing.assert_allclose(spec.xyz, [0.5, -0.2, 0.1] + R @ [0.01, 0.02, -0.03],
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(spec.axis, R @ [0.0, 0.6, 0.8], rtol=0, atol=1e-15)
    # the same through Pinocchio: the locked rotor frame seen from the vehicle at rest
    uvms = UVMS.from_urdf_text(text)
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, uvms.neutral())
    oMf = data.oMf[uvms.model.getFrameId("t0", pin.BODY)]
    np.testing.assert_allclose(spec.xyz, oMf.act(np.array([0.01, 0.02, -0.03])), atol=1e-15)
    np.testing.assert_allclose(spec.axis, oMf.rotation @ [0.0, 0.6, 0.8], atol=1e-15)
    T = uvms.thruster_matrix(uvms.neutral())
    np.testing.assert_allclose(T[:, 0], np.concatenate([spec.axis, np.cross(spec.xyz,
                                                                            spec.axis)]))


def test_limits_from_the_thrust_limits_and_from_the_clamp_through_the_conversion():
    thrust = vehicle(rotor("t0"), thruster_plugin("t0", 0, "<thrustMin>-50</thrustMin>"
                                                           "<thrustMax>60</thrustMax>"))
    assert (describe(thrust).thrusters[0].min_force,
            describe(thrust).thrusters[0].max_force) == (-50.0, 60.0)
    # clamp [-1000, 2000], gain 0.5, eff_p 0.8, eff_t 0.9: x = 0.4 u, F = 0.9 k x|x|
    clamp = vehicle(rotor("t0"), thruster_plugin(
        "t0", 0, "<clampMin>-1000</clampMin><clampMax>2000</clampMax><gain>0.5</gain>"
                 "<propeller_efficiency>0.8</propeller_efficiency>"
                 "<thrust_efficiency>0.9</thrust_efficiency>"))
    (spec,) = describe(clamp).thrusters
    assert spec.min_force == pytest.approx(-0.9 * 0.0002 * 400.0**2, rel=1e-15)
    assert spec.max_force == pytest.approx(0.9 * 0.0002 * 800.0**2, rel=1e-15)
    # both: the thrust limits clip the clamp's range
    both = vehicle(rotor("t0"), thruster_plugin(
        "t0", 0, "<clampMin>-1000</clampMin><clampMax>1000</clampMax><thrustMax>100</thrustMax>"))
    (spec,) = describe(both).thrusters
    assert (spec.min_force, spec.max_force) == (-200.0, 100.0)


def test_without_clamp_or_thrust_limits_the_thruster_is_unbounded():
    (spec,) = describe(vehicle(rotor("t0"), thruster_plugin("t0", 0))).thrusters
    assert (spec.min_force, spec.max_force) == (-math.inf, math.inf)
    assert not spec.bounded
    assert any("unbounded" in note for note in spec.provenance.notes)
    np.testing.assert_array_equal(spec.force([-1e9, 3.0, 1e9]), [-1e9, 3.0, 1e9])


def test_an_inverted_clamp_falls_back_to_no_clamp_as_uuv_simulator():
    # LAUV's file: clampMax -3000 < clampMin 3000 (ThrusterPlugin.cc:117-122)
    text = vehicle(rotor("t0"), thruster_plugin(
        "t0", 0, "<clampMax>-3000</clampMax><clampMin>3000</clampMin>"
                 "<thrustMin>-50</thrustMin><thrustMax>50</thrustMax>"
                 "<thrust_efficiency>1.5</thrust_efficiency>"))
    (spec,) = describe(text).thrusters
    model = spec.provenance
    assert (model.clamp_min, model.clamp_max) == (-math.inf, math.inf)
    assert model.thrust_efficiency == 1.0  # outside [0, 1]: UUV uses 1 (TP:142-151)
    assert (spec.min_force, spec.max_force) == (-50.0, 50.0)
    assert any("clampMin 3000 >= clampMax -3000" in n for n in model.notes)
    assert any("thrust_efficiency 1.5" in n for n in model.notes)


def test_linear_interp_limits_are_the_table_range():
    conversion = ("<conversion><type>LinearInterp</type><inputValues>-10 0 10 20</inputValues>"
                  "<outputValues>-30 0 40 35</outputValues></conversion>")
    (spec,) = describe(vehicle(rotor("t0"),
                               thruster_plugin("t0", 0, conversion=conversion))).thrusters
    assert spec.provenance.conversion == LinearInterpConversion((-10.0, 0.0, 10.0, 20.0),
                                                                (-30.0, 0.0, 40.0, 35.0))
    assert (spec.min_force, spec.max_force) == (-30.0, 40.0)  # beyond the table: constant


def test_thrusters_are_in_thruster_id_order_after_thruster_elements():
    text = vehicle(rotor("a", xyz="0 0.3 0"), rotor("b", xyz="0 -0.3 0"),
                   thruster_plugin("a", 1), thruster_plugin("b", 0),
                   '<thruster name="own" link="base" axis="0 0 1" min_thrust_cmd="-1" '
                   'max_thrust_cmd="1"/>')
    assert [s.name for s in describe(text).thrusters] == ["own", "b", "a"]


def test_the_rotor_joint_is_locked_and_its_mass_lumped_on_both_paths():
    text = vehicle(rotor("t0", xyz="-0.5 0 0"), rotor("t1", xyz="0.5 0 0", kind="revolute"),
                   thruster_plugin("t0", 0), thruster_plugin("t1", 1))
    desc = describe(text)
    assert set(desc.implied_locks) == {"t0_joint", "t1_joint"}
    assert desc.implied_locks["t0_joint"][0] == 0.0
    assert "thruster plugin" in desc.implied_locks["t0_joint"][1]
    for locked_joints in (None, ()):  # () keeps every joint but those the plugins drive
        uvms = UVMS.from_urdf_text(text, locked_joints=locked_joints)
        assert uvms.nv == 6 and set(uvms.locked_joints) == {"t0_joint", "t1_joint"}
        assert uvms.total_mass == pytest.approx(50.002, rel=1e-15)


def test_kane_path_locks_the_rotor_joint(tmp_path):
    path = tmp_path / "auv.urdf"
    path.write_text(vehicle(rotor("t0", xyz="-0.5 0 0"), thruster_plugin("t0", 0)))
    kane = KaneUVMS.from_urdf(path)
    assert kane.locked_joints == {"t0_joint": 0.0} and kane.tree.n_joints == 0
    uvms = UVMS.from_urdf(path)
    q, v = uvms.neutral(), np.array([0.3, -0.1, 0.2, 0.05, 0.1, -0.2])
    np.testing.assert_allclose(kane.mass_matrix(q), uvms.mass_matrix(q), rtol=1e-12)
    np.testing.assert_allclose(kane.nonlinear_effects(q, v), uvms.nonlinear_effects(q, v),
                               rtol=1e-9, atol=1e-9)


REFUSED = {
    "unknown child": (thruster_plugin("t0", 0, "<rpm>3</rpm>"),
                      r"unknown element <rpm>; this block reads"),
    "repeated child": (thruster_plugin("t0", 0, "<gain>1</gain><gain>2</gain>"),
                       r"<gain> is given twice"),
    "no jointName": (thruster_plugin("t0", 0, joint=""), r"<jointName> is missing"),
    "unknown joint": (thruster_plugin("t0", 0, joint="nope"), r"'nope' is not a joint"),
    "other link's joint": (thruster_plugin("t0", 0, joint="t9_joint"),
                           r"moves link 't9', not the link 't0' of <linkName>"),
    "no thrusterID": (thruster_plugin("t0", 0).replace("<thrusterID>0</thrusterID>", ""),
                      r"<thrusterID> is missing"),
    "bad thrusterID": (thruster_plugin("t0", 0).replace(">0</thrusterID>", ">1.5</thrusterID>"),
                       r"<thrusterID> must be an integer, got '1.5'"),
    "bad gain": (thruster_plugin("t0", 0, "<gain>fast</gain>"), r"<gain> must be numbers"),
    "unknown conversion": (thruster_plugin("t0", 0, conversion="<conversion><type>Cubic</type>"
                                                               "</conversion>"),
                           r"unknown <type> 'Cubic'; UUV Simulator knows"),
    "conversion parameter": (thruster_plugin("t0", 0, conversion=BASIC.replace(
        "rotorConstant>", "rotorconstant>")), r"unknown element <rotorconstant>"),
    "bessa asserts": (thruster_plugin("t0", 0, conversion=(
        "<conversion><type>Bessa</type><rotorConstantL>1</rotorConstantL><rotorConstantR>1"
        "</rotorConstantR><deltaL>0.5</deltaL><deltaR>1</deltaR></conversion>")),
        r"deltaL 0.5.*deltaL <= 0"),
    "interp sizes": (thruster_plugin("t0", 0, conversion=(
        "<conversion><type>LinearInterp</type><inputValues>0 1</inputValues><outputValues>0"
        "</outputValues></conversion>")), r"2 inputValues and 1 outputValues"),
    "unknown dynamics": (thruster_plugin("t0", 0, dynamics="<dynamics><type>Second</type>"
                                                          "</dynamics>"),
                         r"unknown <type> 'Second'"),
    "negative time constant": (thruster_plugin("t0", 0, dynamics=(
        "<dynamics><type>FirstOrder</type><timeConstant>-1</timeConstant></dynamics>")),
        r"timeConstant -1 s < 0"),
    "same id": (thruster_plugin("t0", 0) + thruster_plugin("t9", 0),
                r"<thrusterID> 0 is also .*'s; UUV Simulator's topics"),
    "two plugins on one rotor": (thruster_plugin("t0", 0) + thruster_plugin("t0", 1),
                                 r"link 't0' is driven by .* too"),
}


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_bad_thruster_plugins_are_refused_in_one_line(name):
    block, message = REFUSED[name]
    text = vehicle(rotor("t0", xyz="-0.5 0 0"), rotor("t9", xyz="0.5 0 0"), block)
    with pytest.raises(URDFStructureError, match=message) as info:
        describe(text)
    assert "\n" not in str(info.value)
    assert "libuuv_thruster_ros_plugin.so" in str(info.value)


def test_a_rotor_link_and_its_joint_may_share_a_name():
    """URDF names links and joints apart: a rotor link 'thr' on a joint 'thr' is one rotor."""
    text = vehicle(rotor("thr", xyz="-0.5 0 0").replace('name="thr_joint"', 'name="thr"'),
                   thruster_plugin("thr", 0, joint="thr"))
    desc = describe(text)
    assert [t.name for t in desc.thrusters] == ["thr"]
    assert set(desc.implied_locks) == {"thr"}
