"""UUV Simulator's fin plugin: every element read, the fin joint locked on both paths,
the fin's own density apart from the fluid's, and what is refused."""

from __future__ import annotations

import numpy as np
import pytest
from uuv_plugin_files import QUADRATIC, TWO_LINES, fin_link, fin_plugin, vehicle

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_description, parse_urdf_text
from uvms_pin.readers.uuv_fins import QuadraticLiftDrag, TwoLinesLiftDrag

UUV_BLOCK = ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
             '<fluid_density>1028.0</fluid_density><link name="base"><volume>0.05</volume>'
             '</link></plugin></gazebo>')
TOPICS = ("<input_topic>in</input_topic><output_topic>out</output_topic>"
          "<wrench_topic>w</wrench_topic>")


def describe(text: str):
    return parse_description(parse_urdf_text(text))


def test_every_element_of_a_quadratic_fin_is_read():
    text = vehicle(fin_link("fin0", xyz="-0.4 0 0.04", rpy="1.5707963267948966 0 0",
                            limits="-0.5 0.7"),
                   fin_plugin("fin0", 3, body=TOPICS, filename="libuuv_fin_plugin.so"))
    (fin,) = describe(text).fins
    assert (fin.name, fin.fin_id, fin.link, fin.joint, fin.parent) == (
        "fin0", 3, "fin0", "fin0_joint", "base")
    assert fin.lift_drag == QuadraticLiftDrag(9.8688, 6.513408)
    assert fin.dynamics.type == "FirstOrder" and fin.dynamics.value("timeConstant") == 0.2
    assert fin.axis_L == (0.0, 0.0, 1.0) and fin.com_L == (0.0, 0.0, 0.0)
    assert (fin.lower, fin.upper) == (-0.5, 0.7)
    assert fin.topics == (("current_velocity_topic", "current_velocity"),
                          ("input_topic", "in"), ("output_topic", "out"), ("wrench_topic", "w"))
    assert fin.plugin == "<gazebo><plugin filename='libuuv_fin_plugin.so' name='fin0_model'>"
    assert any("not simulated" in n for n in fin.notes)
    np.testing.assert_array_equal(fin.angle([-2.0, 0.3, 2.0]), [-0.5, 0.3, 0.7])


def test_two_lines_fin_reads_every_coefficient_and_an_empty_one_as_zero():
    text = vehicle(fin_link("fin0"), fin_plugin("fin0", 0, TWO_LINES))
    (fin,) = describe(text).fins
    assert fin.lift_drag == TwoLinesLiftDrag(0.04155, 1027.0, 0.0, 0.174533, 13.98, 0.0, 0.0,
                                             0.0)
    assert any("<cda_stall> is empty: read as 0" in n for n in fin.notes)


def test_the_fins_density_does_not_change_or_conflict_with_the_fluid():
    # ECA A9's layout: the vehicle's block says 1028, the TwoLines fin 1027
    text = vehicle(fin_link("fin0"), fin_plugin("fin0", 0, TWO_LINES), UUV_BLOCK)
    uvms = UVMS.from_urdf_text(text)
    assert uvms.fluid.rho == 1028.0
    assert uvms.fins[0].lift_drag.fluid_density == 1027.0


def test_fins_are_in_fin_id_order_and_their_joints_locked_on_both_paths(tmp_path):
    text = vehicle(fin_link("a", xyz="-0.4 0.1 0"), fin_link("b", xyz="-0.4 -0.1 0"),
                   fin_plugin("a", 1), fin_plugin("b", 0))
    path = tmp_path / "auv.urdf"
    path.write_text(text)
    uvms = UVMS.from_urdf(path, locked_joints=())
    assert [f.name for f in uvms.fins] == ["b", "a"]
    assert uvms.nv == 6 and uvms.locked_joints == {"a_joint": 0.0, "b_joint": 0.0}
    kane = KaneUVMS.from_urdf(path, locked_joints=())
    assert kane.locked_joints == {"a_joint": 0.0, "b_joint": 0.0} and kane.nv == 6
    q = uvms.neutral()
    np.testing.assert_allclose(kane.mass_matrix(q), uvms.mass_matrix(q), rtol=1e-12)


def test_a_lock_position_given_for_a_fin_moves_its_frame_not_its_angle():
    text = vehicle(fin_link("fin0", xyz="-0.4 0 0"), fin_plugin("fin0", 0))
    v = np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    at_zero = UVMS.from_urdf_text(text)
    moved = UVMS.from_urdf_text(text, lock_positions={"fin0_joint": 0.3})
    assert moved.locked_joints == {"fin0_joint": 0.3}
    np.testing.assert_allclose(moved.fin_generalized_force(moved.neutral(), v, [0.2]),
                               at_zero.fin_generalized_force(at_zero.neutral(), v, [0.2]),
                               rtol=1e-12, atol=1e-12)


REFUSED = {
    "unknown child": (fin_plugin("fin0", 0, body="<area>1</area>"), r"unknown element <area>"),
    "no current topic": (fin_plugin("fin0", 0).replace(
        "<current_velocity_topic>current_velocity</current_velocity_topic>", ""),
        r"<current_velocity_topic> is missing"),
    "empty current topic": (fin_plugin("fin0", 0).replace(">current_velocity<", "><"),
                            r"<current_velocity_topic> is empty"),
    "negative id": (fin_plugin("fin0", -1), r"<fin_id> must be >= 0, got -1"),
    "unknown model": (fin_plugin("fin0", 0, "<liftdrag><type>Flat</type></liftdrag>"),
                      r"unknown <type> 'Flat'"),
    "missing coefficient": (fin_plugin("fin0", 0, QUADRATIC.replace(
        "<drag_constant>6.513408</drag_constant>", "")), r"<drag_constant> is missing"),
    "model child": (fin_plugin("fin0", 0, QUADRATIC.replace("</liftdrag>", "<cl>1</cl>"
                                                                          "</liftdrag>")),
                    r"<liftdrag>: unknown element <cl>"),
    "zero area": (fin_plugin("fin0", 0, TWO_LINES.replace(">0.04155<", ">0<")),
                  r"TwoLines area must be > 0"),
    "bad coefficient": (fin_plugin("fin0", 0, TWO_LINES.replace(">13.98<", ">steep<")),
                        r"<cla> must be numbers"),
    "unknown link": (fin_plugin("fin0", 0).replace("<link_name>fin0<", "<link_name>nope<"),
                     r"<link_name> 'nope' is not a link"),
    "other link's joint": (fin_plugin("fin0", 0).replace("fin0_joint<", "fin1_joint<"),
                           r"moves link 'fin1', not the link 'fin0' of <link_name>"),
    "same id": (fin_plugin("fin0", 0) + fin_plugin("fin1", 0), r"<fin_id> 0 is also"),
}


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_bad_fin_plugins_are_refused_in_one_line(name):
    block, message = REFUSED[name]
    text = vehicle(fin_link("fin0"), fin_link("fin1", xyz="0 0.2 0"), block)
    with pytest.raises(URDFStructureError, match=message) as info:
        describe(text)
    assert "\n" not in str(info.value) and "libuuv_fin_ros_plugin.so" in str(info.value)


def test_a_fin_on_a_prismatic_joint_is_refused():
    text = vehicle('<link name="fin0"/><joint name="fin0_joint" type="prismatic">'
                   '<parent link="base"/><child link="fin0"/><axis xyz="0 0 1"/>'
                   '<limit lower="0" upper="1" effort="0" velocity="0"/></joint>',
                   fin_plugin("fin0", 0))
    with pytest.raises(URDFStructureError, match=r"fin joint 'fin0_joint' is prismatic"):
        describe(text)
