"""Descriptions read as Gazebo (classic, with UUV Simulator) reads them (issue 33).

* a link with mass and no collision geometry keeps its weight and gets no buoyancy,
  added mass or drag;
* a plugin block describes the body Gazebo merges from its link and the links fixed
  to it (sdformat's ``ReduceFixedJoints``): the DAVE Caldus pattern, a massless root
  with the block and the real body on a fixed joint;
* a joint's second ``<origin>`` is ignored as urdfdom ignores it, with a warning;
* every element the model does not use is reported (``URDFDescription.ignored``).

Each rule is checked on both paths (Pinocchio and Kane), which must agree.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from uuv_plugin_files import fin_link, fin_plugin, rotor, thruster_plugin

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.cli import main
from uvms_pin.errors import HydroModelError, HydroModelWarning, URDFStructureError, UVMSWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_description, parse_urdf_text
from uvms_pin.readers.ignored import summarize_ignored

from helpers import box, joint, link, random_state, robot

G = 9.8


def both(folder: Path, text: str, name: str = "model.urdf") -> tuple[UVMS, KaneUVMS]:
    """The Pinocchio path and the Kane path of one URDF text (written to ``folder``)."""
    path = folder / name
    path.write_text(text)
    return UVMS.from_urdf(path), KaneUVMS.from_urdf(path)


def assert_paths_agree(uvms: UVMS, kane: KaneUVMS, rng: np.random.Generator) -> None:
    """Mass matrix, bias and each term's generalized force agree at random states."""
    assert tuple(uvms.joint_names) == kane.joint_names
    for _ in range(3):
        q, v, a = random_state(uvms, rng)
        scale = max(1.0, float(np.abs(uvms.mass_matrix(q)).max()))
        np.testing.assert_allclose(kane.mass_matrix(q), uvms.mass_matrix(q), rtol=1e-10,
                                   atol=1e-10 * scale)
        np.testing.assert_allclose(kane.nonlinear_effects(q, v), uvms.nonlinear_effects(q, v),
                                   rtol=1e-9, atol=1e-9 * scale)
        pin_terms = uvms.hydro_generalized_forces(q, v, a)
        for term, value in kane.generalized_forces(q, v, a).items():
            np.testing.assert_allclose(value, pin_terms[term], rtol=1e-9, atol=1e-9 * scale,
                                       err_msg=term)


def _uuv_block(*links: str, extra: str = "") -> str:
    return ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
            + extra + "".join(links) + "</plugin></gazebo>")


def _uuv_link(name: str, body: str) -> str:
    return f'<link name="{name}">{body}</link>'


FOSSEN = ("<hydrodynamic_model><type>fossen</type>"
          "<added_mass>" + " ".join(str(x) for x in np.diag([12, 18, 25, 1.5, 2.5, 2.0]).ravel())
          + "</added_mass><linear_damping>-20 -30 -40 -3 -4 -5</linear_damping>"
          "<quadratic_damping>-60 -70 -80 -6 -7 -8</quadratic_damping></hydrodynamic_model>")


# ------------------------------------------------------------- mass only
SENSORS = robot(
    link("vehicle", box("0.6 0.4 0.3"), mass=60.0),
    link("imu", mass=0.5, com="0.01 0.02 0.03"),
    joint("imu_joint", "vehicle", "imu", kind="fixed", xyz="0.1 0 0.05"),
    link("gps", mass=0.2, com="0 0 0.01"),
    joint("gps_joint", "vehicle", "gps", xyz="-0.2 0 0.15", limits="0 0"),
    link("arm", box("0.1 0.1 0.3", '<origin xyz="0 0 0.15"/>'), mass=2.0, com="0 0 0.15"),
    link("camera", mass=0.1),
    joint("arm_joint", "vehicle", "arm", xyz="0.3 0 -0.1", axis="0 1 0"),
    joint("camera_joint", "arm", "camera", kind="fixed", xyz="0 0 0.3"))
"""Sensor links with mass and no collision: fixed, locked (lower == upper), on an arm."""


@pytest.fixture(scope="module")
def sensors(tmp_path_factory):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nothing to warn about
        return both(tmp_path_factory.mktemp("sensors"), SENSORS)


def test_a_link_with_mass_and_no_collision_keeps_its_weight_only(sensors):
    uvms, _ = sensors
    roles = uvms.description.hydro_roles
    for name, mass, com in (("imu", 0.5, [0.01, 0.02, 0.03]), ("gps", 0.2, [0, 0, 0.01]),
                            ("camera", 0.1, [0, 0, 0])):
        assert roles[name].kind == "mass only"
        row = uvms.bodies[name]
        assert row.mass == mass
        np.testing.assert_array_equal(row.com_L, com)
        assert row.volume == 0.0 and row.shape_summary == "(mass only)"
        assert not np.any(row.added_mass_L) and not row.hydro.has_damping_law
        assert row.hydro.strips.r_L.shape[0] == 0 and row.hydro.segments.c_L.shape[0] == 0
    assert roles["vehicle"].kind == roles["arm"].kind == "own"
    assert uvms.total_mass == pytest.approx(60.0 + 0.5 + 0.2 + 2.0 + 0.1, rel=1e-14)
    assert uvms.bodies.total_volume == pytest.approx(0.6 * 0.4 * 0.3 + 0.1 * 0.1 * 0.3,
                                                     rel=1e-14)


def test_its_weight_acts_at_its_center_of_mass_and_nothing_else(sensors, rng):
    uvms, _ = sensors
    q, v, a = random_state(uvms, rng)
    wrenches = uvms.body_wrenches(q, v, a)
    kin = uvms.body_kinematics(q, v)
    i = uvms.bodies.names.index("imu")
    np.testing.assert_allclose(kin.R_WL[i] @ wrenches["gravity"][i][:3], [0, 0, -0.5 * G],
                               rtol=1e-12, atol=1e-12)
    torque = np.cross([0.01, 0.02, 0.03], wrenches["gravity"][i][:3])
    np.testing.assert_allclose(wrenches["gravity"][i][3:], torque, rtol=1e-12, atol=1e-14)
    for term in ("buoyancy", "added_mass", "drag"):
        assert not np.any(wrenches[term][i]), term


def test_both_paths_agree_on_links_with_mass_only(sensors, rng):
    assert_paths_agree(*sensors, rng)
    kane = sensors[1]
    assert kane.tree.hydro_roles == sensors[0].description.hydro_roles


def test_explicit_values_on_a_link_without_collision_are_kept(tmp_path):
    hydro = '<hydrodynamics><volume value="0.001"/><added_mass>{}</added_mass></hydrodynamics>'
    diag = " ".join(str(x) for x in np.diag([1, 1, 1, 0.1, 0.1, 0.1]).ravel())
    text = robot(link("vehicle", box(), mass=20.0), link("dvl", hydro.format(diag), mass=0.3),
                 joint("dvl_joint", "vehicle", "dvl", kind="fixed", xyz="0.2 0 0"),
                 link("pod", mass=0.4), joint("pod_joint", "vehicle", "pod", limits="0 0"),
                 _uuv_block(_uuv_link("pod", "<volume>0.0005</volume>" + FOSSEN)))
    for system in both(tmp_path, text):
        volumes = {b.name: b.hydro.volume for b in system.bodies}
        assert volumes["dvl"] == 0.001 and volumes["pod"] == 0.0005


def test_a_body_with_collision_and_no_mass_is_still_refused(write_urdf):
    path = write_urdf(robot(link("vehicle", box(), mass=20.0), link("imu", mass=0.5),
                            joint("imu_joint", "vehicle", "imu", kind="fixed"),
                            link("arm", box("0.1 0.1 0.3"), mass=0.0),
                            joint("j", "vehicle", "arm")))
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(URDFStructureError, match=r"link 'arm'.*mass must be > 0, got 0"):
            loader(path)


# ---------------------------------------------------------- merged bodies
def caldus_like(block_body: str, hull_extra: str = "", block_extra: str = "") -> str:
    """DAVE's Caldus pattern: a massless root with the block, the real hull fixed to it."""
    return robot(
        '<link name="base"/>',
        link("hull", box("0.6 0.4 0.3", '<origin xyz="0 0 -0.05"/>') + hull_extra, mass=40.0,
             com="0.05 0 -0.02"),
        joint("hull_joint", "base", "hull", kind="fixed", xyz="0.1 0 0", rpy="0 0 0.3"),
        _uuv_block(_uuv_link("base", block_body), extra=block_extra))


NEUTRAL = caldus_like("<neutrally_buoyant>1</neutrally_buoyant><volume>1.8</volume>"
                      "<center_of_buoyancy>0 0 0.1</center_of_buoyancy>" + FOSSEN)


@pytest.fixture(scope="module")
def caldus(tmp_path_factory):
    return both(tmp_path_factory.mktemp("caldus"), NEUTRAL)


def test_neutrally_buoyant_takes_the_mass_of_the_merged_body(caldus):
    for system in caldus:
        hydro = {b.name: b.hydro for b in system.bodies}
        assert 1028.0 * hydro["base"].volume == pytest.approx(40.0, rel=1e-15)
        assert hydro["hull"].volume == 0.0 and not np.any(hydro["hull"].added_mass_L)
        assert hydro["hull"].strips.r_L.shape[0] == 0 and not hydro["hull"].has_damping_law
    uvms = caldus[0]
    roles = uvms.description.hydro_roles
    assert (roles["base"].kind, roles["base"].body_mass) == ("described", 40.0)
    assert (roles["hull"].kind, roles["hull"].body) == ("merged", "base")
    np.testing.assert_array_equal(uvms.bodies["base"].center_of_buoyancy_L, [0, 0, 0.1])
    assert uvms.fluid.rho * uvms.total_volume == pytest.approx(uvms.total_mass, rel=1e-14)


def test_both_paths_agree_on_a_merged_body(caldus, rng):
    assert_paths_agree(*caldus, rng)


def test_an_explicit_volume_is_the_whole_body_volume(tmp_path):
    text = caldus_like("<volume>0.05</volume>")
    for system in both(tmp_path, text):
        assert sum(b.hydro.volume for b in system.bodies) == 0.05  # not + the hull's box


def test_fossen_matrices_are_those_of_the_merged_body(caldus, rng):
    uvms = caldus[0].with_options(fluid=Fluid(current=(0.2, -0.1, 0.05)))
    for _ in range(3):
        q, v, _ = random_state(uvms, rng, speed=1.5)
        tau = rng.normal(size=6) * 50.0
        nu_dot = uvms.forward_dynamics(q, v, tau)
        f = uvms.fossen_matrices(q, v)
        assert f.body == "base"
        # the rigid body Pinocchio lumps on the free flyer (the hull on its fixed joint)
        np.testing.assert_allclose(f.M_RB, uvms.model.inertias[1].matrix(), rtol=1e-13,
                                   atol=1e-12)
        np.testing.assert_allclose(f.M_RB[:3, :3], 40.0 * np.eye(3), rtol=1e-14, atol=1e-12)
        np.testing.assert_allclose(f.residual(nu_dot, tau), 0.0, atol=1e-10 * np.abs(tau).max())


def test_info_prints_the_merged_body_and_its_equilibrium(caldus, write_urdf, capsys):
    assert main(["info", str(write_urdf(NEUTRAL))]) == 0
    out = capsys.readouterr().out
    assert ("merged into the body the plugin block of 'base' describes (fixed joints, as "
            "Gazebo merges links; mass and inertia only): hull") in out
    (line,) = [x for x in out.splitlines() if x.startswith("equilibrium")]
    assert line.startswith("equilibrium  (joints at zero) roll")  # not "none: ..."
    net_force = float(line.split("net force ")[1].split()[0])
    assert abs(net_force) < 1e-9  # neutrally buoyant: the whole body's mass


@pytest.mark.parametrize("text, second", [
    (caldus_like("<volume>0.05</volume>",
                 hull_extra='<hydrodynamics><volume value="0.01"/></hydrodynamics>'),
     "link 'hull' by <hydrodynamics>"),
    (caldus_like("<volume>0.05</volume>", block_extra=_uuv_link("hull", "<volume>0.01</volume>")),
     "link 'hull' by <gazebo><plugin"),
])
def test_two_descriptions_of_one_merged_body_are_refused_naming_both(write_urdf, text, second):
    path = write_urdf(text)
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(HydroModelError) as err:
            loader(path)
        message = str(err.value)
        assert "link 'base'" in message and second in message
        assert "fixed joints join them into one body ('base')" in message


_GZ_HULL = ('<gazebo><plugin filename="gz-sim-hydrodynamics-system" '
            'name="gz::sim::systems::Hydrodynamics"><link_name>hull</link_name>'
            '<xDotU>-5</xDotU></plugin></gazebo>')


@pytest.mark.parametrize("text, block", [
    (robot('<link name="base"/>', link("hull", box(), mass=40.0),
           joint("hull_joint", "base", "hull", kind="fixed"),
           _uuv_block(_uuv_link("hull", "<neutrally_buoyant>1</neutrally_buoyant>"))),
     "uuv_plugin"),
    (robot('<link name="base"/>', link("hull", box(), mass=40.0),
           joint("hull_joint", "base", "hull", kind="fixed"), _GZ_HULL), "Hydrodynamics"),
])
def test_a_block_on_a_link_gazebo_merges_away_is_refused(write_urdf, text, block):
    """Gazebo has no link 'hull' after merging it into 'base': UUV skips the block."""
    path = write_urdf(text)
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(HydroModelError) as err:
            loader(path)
        message = str(err.value)
        assert "\n" not in message and block in message and "link 'hull'" in message
        assert "merges it into link 'base'" in message and "Specified link not found" in message


def test_hydrodynamics_elements_on_fixed_links_stay_per_link():
    """This project's own element describes its link only (the bundled BlueROV2 + arm)."""
    volume = '<hydrodynamics><volume value="{}"/></hydrodynamics>'
    text = robot(link("vehicle", box() + volume.format(0.03), mass=20.0),
                 link("mount", box("0.1 0.1 0.1") + volume.format(0.002), mass=1.0),
                 joint("mount_joint", "vehicle", "mount", kind="fixed", xyz="0.2 0 0"))
    uvms = UVMS.from_urdf_text(text)
    assert [b.volume for b in uvms.bodies] == [0.03, 0.002]


# ------------------------------------------------------------ two origins
TWO_ORIGINS = robot(
    link("vehicle", box(), mass=20.0), link("arm", box("0.1 0.1 0.3"), mass=2.0),
    '<joint name="j" type="revolute"><origin xyz="0.3 0 0.1" rpy="0 0 0.2"/>'
    '<origin xyz="9 9 9" rpy="1 0 0"/><parent link="vehicle"/><child link="arm"/>'
    '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')


def test_a_joint_second_origin_is_ignored_as_urdfdom_does(write_urdf, rng):
    path = write_urdf(TWO_ORIGINS)
    with pytest.warns(UVMSWarning, match=r"joint 'j': it has 2 <origin> elements; the first, "
                                         r"<origin xyz='0.3 0 0.1' rpy='0 0 0.2'>, is read.*"
                                         r"ignored: <origin xyz='9 9 9' rpy='1 0 0'>"):
        uvms = UVMS.from_urdf(path)
    with pytest.warns(UVMSWarning, match="2 <origin> elements"):
        kane = KaneUVMS.from_urdf(path)
    placement = uvms.model.jointPlacements[uvms.model.getJointId("j")]
    np.testing.assert_array_equal(placement.translation, [0.3, 0, 0.1])
    np.testing.assert_allclose(placement.rotation, pin.rpy.rpyToMatrix(0, 0, 0.2), atol=1e-15)
    (tree_joint,) = kane.tree.joints
    np.testing.assert_array_equal(tree_joint.p_PJ, [0.3, 0, 0.1])
    assert [(i.element, i.name) for i in uvms.description.ignored] == [
        ("joint 'j' <origin xyz='9 9 9' rpy='1 0 0'>", "<origin> of a joint")]
    assert_paths_agree(uvms, kane, rng)


@pytest.mark.parametrize("old, new, match", [
    ('<axis xyz="0 1 0"/>', '<axis xyz="0 1 0"/><axis xyz="1 0 0"/>', "2 <axis> elements"),
    ('<geometry><box size="0.1 0.1 0.3"/></geometry>',
     '<origin xyz="0 0 0"/><origin xyz="1 0 0"/><geometry><box size="0.1 0.1 0.3"/></geometry>',
     "<collision> has 2 <origin> elements"),
])
def test_other_repeated_elements_are_still_refused(old, new, match):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        with pytest.raises(URDFStructureError, match=match):
            UVMS.from_urdf_text(TWO_ORIGINS.replace(old, new, 1))


# -------------------------------------------------------- ignored elements
def _plugin(filename: str, name: str = "p", body: str = "") -> str:
    return f'<gazebo><plugin filename="{filename}" name="{name}">{body}</plugin></gazebo>'


EVERYTHING = robot(
    link("vehicle", box() + "<foo/>", mass=20.0),
    _uuv_block(_uuv_link("vehicle", "<volume>0.03</volume>")),
    rotor("rotor", parent="vehicle"), thruster_plugin("rotor", 0),
    fin_link("fin", parent="vehicle"), fin_plugin("fin", 0),
    _plugin("libgazebo_ros_camera.so", "cam1"), _plugin("libgazebo_ros_camera.so", "cam2"),
    _plugin("libuuv_gazebo_ros_imu_plugin.so", "imu"),
    _plugin("libuuv_joint_state_publisher.so", "jsp"),
    _plugin("libgazebo_ros_control.so", "control"),
    _plugin("liblinear_battery_ros_plugin.so", "battery"),
    _plugin("libmy_force_plugin.so", "force"),
    '<gazebo reference="vehicle"><selfCollide>false</selfCollide>'
    '<sensor type="imu" name="imu_sensor"><plugin filename="libgazebo_ros_imu_sensor.so" '
    'name="inner"/></sensor><turnGravityOff>true</turnGravityOff><bar/></gazebo>',
    '<transmission name="t"><type>transmission_interface/SimpleTransmission</type>'
    "</transmission>", "<qux/>")


def test_every_element_the_model_does_not_use_is_reported():
    with pytest.warns(UVMSWarning) as record:
        desc = parse_description(parse_urdf_text(EVERYTHING))
    found = [(item.element, item.name, item.may_act) for item in desc.ignored]
    assert found == [
        ("link 'vehicle' <foo>", "<foo>", False),
        ("<transmission>", "<transmission>", False),
        ("<qux>", "<qux>", False),
        ("<gazebo><plugin filename='libgazebo_ros_camera.so' name='cam1'>",
         "libgazebo_ros_camera.so", False),
        ("<gazebo><plugin filename='libgazebo_ros_camera.so' name='cam2'>",
         "libgazebo_ros_camera.so", False),
        ("<gazebo><plugin filename='libuuv_gazebo_ros_imu_plugin.so' name='imu'>",
         "libuuv_gazebo_ros_imu_plugin.so", False),
        ("<gazebo><plugin filename='libuuv_joint_state_publisher.so' name='jsp'>",
         "libuuv_joint_state_publisher.so", False),
        ("<gazebo><plugin filename='libgazebo_ros_control.so' name='control'>",
         "libgazebo_ros_control.so", False),
        ("<gazebo><plugin filename='liblinear_battery_ros_plugin.so' name='battery'>",
         "liblinear_battery_ros_plugin.so", False),
        ("<gazebo><plugin filename='libmy_force_plugin.so' name='force'>",
         "libmy_force_plugin.so", True),
        ("<gazebo reference='vehicle'><selfCollide>", "<selfCollide>", False),
        ("<gazebo reference='vehicle'><sensor type='imu' name='imu_sensor'>",
         "<sensor type='imu'>", False),
        ("<gazebo reference='vehicle'><turnGravityOff>", "<turnGravityOff>", True),
        ("<gazebo reference='vehicle'><bar>", "<bar>", True),
    ]
    (warning,) = [w for w in record if "may act on the vehicle" in str(w.message)]
    assert "3 element(s)" in str(warning.message) and "libmy_force_plugin.so" in str(
        warning.message) and "<turnGravityOff>" in str(warning.message)
    reasons = {item.name: item.reason for item in desc.ignored}
    assert reasons["libgazebo_ros_camera.so"].startswith("sensor plugin")
    assert reasons["libuuv_joint_state_publisher.so"].startswith("ROS interface plugin")
    assert reasons["liblinear_battery_ros_plugin.so"].startswith("battery plugin")
    assert reasons["<selfCollide>"].startswith("contact setting")
    assert reasons["<transmission>"].startswith("ros_control transmission")
    groups = {reason: (count, names) for reason, count, names in summarize_ignored(desc.ignored)}
    assert groups[reasons["libgazebo_ros_camera.so"]] == (
        3, "libgazebo_ros_camera.so x2, libuuv_gazebo_ros_imu_plugin.so")


def test_info_prints_the_ignored_elements_grouped_by_reason(write_urdf, capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        assert main(["info", str(write_urdf(EVERYTHING))]) == 0
        groups = summarize_ignored(parse_description(parse_urdf_text(EVERYTHING)).ignored)
    out = capsys.readouterr().out
    section = out[out.index("\nignored (read, no effect on this model; docs/urdf.md)\n"):]
    lines = section.strip().splitlines()[1:]
    assert len(lines) == len(groups) == 10
    assert ("  3 x sensor plugin: it measures, no effect on the dynamics: "
            "libgazebo_ros_camera.so x2, libuuv_gazebo_ros_imu_plugin.so") in lines
    assert "thruster" not in section and "underwater_object" not in section


def test_a_file_without_ignored_elements_prints_no_section(write_urdf, capsys):
    assert main(["info", str(write_urdf(robot(link("vehicle", box(), mass=20.0))))]) == 0
    assert "\nignored" not in capsys.readouterr().out


def test_freefloating_link_elements_are_read_not_reported():
    text = robot(link("vehicle", box() + "<buoyancy><compensation>1.0</compensation>"
                                          "</buoyancy>", mass=20.0))
    desc = parse_description(parse_urdf_text(text))
    assert desc.hydro_parameters.links["vehicle"].neutrally_buoyant and desc.ignored == ()


@pytest.mark.parametrize("name", ["tethys_gz", "rexrov_uuv"])
def test_the_hydrodynamic_blocks_read_are_not_reported_ignored(name):
    from uvms_pin.readers import read_urdf

    from models import model_path

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)  # the RexROV's added mass
        desc = parse_description(read_urdf(model_path(name)))
    assert desc.hydro_parameters.blocks and desc.ignored == ()


def test_joint_damping_and_friction_are_reported_as_acting():
    """Gazebo applies a joint's <dynamics damping friction>; this model has neither."""
    arm = robot(link("vehicle", box(), mass=20.0), link("arm", box(), mass=1.0),
                '<joint name="j" type="revolute"><parent link="vehicle"/><child link="arm"/>'
                '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
                '<dynamics damping="0.5" friction="0"/></joint>',
                '<joint name="k" type="fixed"><parent link="arm"/><child link="tip"/>'
                '<dynamics damping="0" friction="0"/></joint>', link("tip", box(), mass=0.1))
    with pytest.warns(UVMSWarning, match=r"may act on the vehicle in Gazebo .*: joint 'j' "
                                         r"<dynamics damping='0.5'>"):
        desc = parse_description(parse_urdf_text(arm))
    found = [(item.element, item.may_act) for item in desc.ignored]
    assert found == [("joint 'j' <dynamics damping='0.5'>", True)]  # zeros say nothing
