"""The SDF reader reads what it can exactly and refuses the rest by name (issue 32).

Each case starts from the BlueROV2 Heavy + Alpha 5's exported gz-sdf file, edited: an SDF
construct this reader does not read (a frame other than the owning one, joint dynamics,
link settings away from SDFormat's defaults, elements it has no counterpart of) is a one-line
``URDFError`` naming the element; one it converts (a pose in degrees or as a quaternion,
SDFormat's defaults for an absent axis, inertia or limit, a setting at its default) gives
the model the file describes, checked against the unedited file's or against SDFormat 1.9's
defaults (joint.sdf, inertial.sdf).
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import URDFError
from uvms_pin.export.targets import export_model

import models

JOINT_E = '<joint name="alpha_axis_e" type="revolute">'
VEHICLE = '<link name="vehicle">'
VISUAL = '<visual name="vehicle_visual_0">'
COLLISION = '<collision name="vehicle_buoyancy">'


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """The exported SDF's text and the model read back from it, unedited."""
    path = export_model(models.uvms("bluerov2_heavy_alpha5"), "gz-sdf",
                        tmp_path_factory.mktemp("strict") / "m.sdf").path
    return path.read_text(), _read(path)


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return UVMS.from_urdf(path)


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def _write(tmp_path, text):
    path = tmp_path / "v.sdf"
    path.write_text(text)
    return path


def _insert_after(anchor: str, child: str):
    return lambda text: _edit(text, anchor, anchor + child)


def _attribute(tag_start: str, attribute: str):
    return lambda text: _edit(text, tag_start, tag_start[:-1] + f" {attribute}>")


def _joint_pose(text: str) -> tuple[str, str, list[float]]:
    """The first joint pose with a rotation: its tag, its text and its numbers."""
    for match in re.finditer(r'(<joint name="[^"]+" type="[a-z]+">\s*<pose relative_to="[^"]+")>'
                             r'([^<]+)</pose>', text):
        values = [float(x) for x in match.group(2).split()]
        if any(values[3:]):
            return match.group(1), match.group(2), values
    raise AssertionError("no rotated joint pose")


def _pose_attribute(attribute: str):
    def edit(text):
        head, _, _ = _joint_pose(text)
        return _edit(text, head + ">", head + f" {attribute}>")
    return edit


REFUSED = {
    # <pose>'s attributes and frames
    "degrees not a bool": (_pose_attribute('degrees="yes"'), r"<pose> degrees: 'yes' is not an "
                                                             "SDF bool"),
    "rotation_format": (_pose_attribute('rotation_format="euler_ypr"'),
                        "<pose>: rotation_format 'euler_ypr' is not one of"),
    "degrees with a quaternion": (_pose_attribute('rotation_format="quat_xyzw" degrees="1"'),
                                  "<pose>: degrees with rotation_format quat_xyzw"),
    "quaternion of 6 numbers": (_pose_attribute('rotation_format="quat_xyzw"'),
                                r"<pose>: needs 7 numbers \(x y z qx qy qz qw\), got 6"),
    "pose attribute": (_pose_attribute('frame="x"'), r"<pose>: attributes \['frame'\] are not"),
    "inertial relative_to": (lambda t: _edit(t, "<inertial>\n        <pose>",
                                             '<inertial><pose relative_to="arm_mount">'),
                             "<link name='vehicle'> <inertial> <pose>: relative_to 'arm_mount' "
                             "is not read"),
    "collision relative_to": (lambda t: _edit(t, COLLISION + "\n        <pose>",
                                              COLLISION + '<pose relative_to="__model__">'),
                              "<collision name='vehicle_buoyancy'> <pose>: relative_to "
                              "'__model__' is not read"),
    "visual relative_to": (lambda t: _edit(t, VISUAL + "\n        <pose>",
                                           VISUAL + '<pose relative_to="arm_mount">'),
                           "<visual name='vehicle_visual_0'> <pose>: relative_to 'arm_mount'"),
    "axis expressed_in": (lambda t: _edit(t, "<xyz>0 0 1</xyz>",
                                          '<xyz expressed_in="__model__">0 0 1</xyz>'),
                          "<joint name='alpha_axis_e'> <axis> <xyz>: expressed_in '__model__' "
                          "is not read"),
    # joints
    "damping": (_insert_after("<axis>", "<dynamics><damping>50</damping></dynamics>"),
                "<joint name='alpha_axis_e'> <axis> <dynamics>: <damping> other than its "
                "default 0 is not read"),
    "friction": (_insert_after("<axis>", "<dynamics><friction>3</friction></dynamics>"),
                 "<dynamics>: <friction> other than its default 0"),
    "spring": (_insert_after("<axis>", "<dynamics><spring_stiffness>2</spring_stiffness>"
                                       "</dynamics>"), "<dynamics>: <spring_stiffness> other"),
    "limit stiffness": (_insert_after("<limit>", "<stiffness>1e5</stiffness>"),
                        "<axis> <limit>: <stiffness> other than its default 1e8"),
    "limit child": (_insert_after("<limit>", "<soft>1</soft>"), "<limit>: <soft> is not read"),
    "axis child": (_insert_after("<axis>", "<initial_position>1</initial_position>"),
                   "<axis>: <initial_position> is not read"),
    "joint type": (lambda t: _edit(t, JOINT_E, JOINT_E.replace("revolute", "ball")),
                   "<joint name='alpha_axis_e'>: type 'ball' is not one of"),
    "axis2": (_insert_after(JOINT_E, "<axis2><xyz>1 0 0</xyz></axis2>"),
              "<joint name='alpha_axis_e'>: <axis2> is not read"),
    "joint physics": (_insert_after(JOINT_E, "<physics><ode><cfm>1</cfm></ode></physics>"),
                      "<joint name='alpha_axis_e'>: <physics> is not read"),
    "joint sensor": (_insert_after(JOINT_E, "<sensor name='f' type='force_torque'/>"),
                     "<joint name='alpha_axis_e'>: <sensor> is not read"),
    "joint attribute": (_attribute(JOINT_E, 'frame="x"'),
                        r"<joint name='alpha_axis_e'>: attributes \['frame'\]"),
    # links
    "gravity false": (_insert_after(VEHICLE, "<gravity>false</gravity>"),
                      "<link name='vehicle'>: <gravity> other than its default true"),
    "kinematic": (_insert_after(VEHICLE, "<kinematic>true</kinematic>"),
                  "<link name='vehicle'>: <kinematic> other than its default false"),
    "link self_collide": (_insert_after(VEHICLE, "<self_collide>1</self_collide>"),
                          "<link name='vehicle'>: <self_collide> other than"),
    "enable_wind": (_insert_after(VEHICLE, "<enable_wind>true</enable_wind>"),
                    "<link name='vehicle'>: <enable_wind> other than"),
    "velocity_decay": (_insert_after(VEHICLE, "<velocity_decay><linear>0.1</linear>"
                                              "</velocity_decay>"),
                       "<link name='vehicle'>: <velocity_decay> is not read"),
    "sensor": (_insert_after(VEHICLE, "<sensor name='s' type='imu'/>"),
               "<link name='vehicle'>: <sensor> is not read"),
    "light": (_insert_after(VEHICLE, "<light name='l' type='point'/>"),
              "<link name='vehicle'>: <light> is not read"),
    "two link poses": (_insert_after(VEHICLE, '<pose relative_to="__model__">0 0 0 0 0 0</pose>'),
                       "<link name='vehicle'>: <pose> appears 2 times"),
    "inertial child": (_insert_after("<inertial>", "<fluid_added_mass/>"),
                       "<link name='vehicle'> <inertial>: <fluid_added_mass> is not read"),
    "inertia child": (_insert_after("<inertia>", "<ixyz>1</ixyz>"),
                      "<inertial> <inertia>: <ixyz> is not read"),
    "mass attribute": (lambda t: re.sub("<mass>", '<mass unit="g">', t, count=1),
                       "<inertial>: <mass>'s attributes and children are not read"),
    # collisions, visuals, geometry
    "laser_retro": (_insert_after(COLLISION, "<laser_retro>2</laser_retro>"),
                    "<collision name='vehicle_buoyancy'>: <laser_retro> other than"),
    "max_contacts": (_insert_after(COLLISION, "<max_contacts>5</max_contacts>"),
                     "<collision name='vehicle_buoyancy'>: <max_contacts> other than its "
                     "default 10"),
    "surface friction": (_insert_after("<surface>", "<friction><ode><mu>1</mu></ode>"
                                                    "</friction>"),
                         "<collision name='vehicle_buoyancy'> <surface>: <friction> is not"),
    "contact child": (_insert_after("<contact>", "<poissons_ratio>0.3</poissons_ratio>"),
                      "<collision name='vehicle_buoyancy'> <contact>: <poissons_ratio> is "
                      "not read"),
    "material": (_insert_after(VISUAL, "<material><ambient>1 0 0 1</ambient></material>"),
                 "<visual name='vehicle_visual_0'>: <material> is not read"),
    "transparency": (_insert_after(VISUAL, "<transparency>0.5</transparency>"),
                     "<visual name='vehicle_visual_0'>: <transparency> other than"),
    "two shapes": (_insert_after("<geometry>", "<box><size>1 1 1</size></box>"),
                   "<collision name='vehicle_buoyancy'>: needs a <geometry> of one of"),
    "plane": (lambda t: _edit(t, "<box>\n            <size>0.4571 0.3381 0.254</size>\n"
                                 "          </box>", "<plane/>"),
              "<visual name='vehicle_visual_0'>: needs a <geometry> of one of"),
    "submesh": (lambda t: _edit(t, "<box>\n            <size>0.4571 0.3381 0.254</size>",
                                "<mesh><uri>x.stl</uri><submesh><name>a</name></submesh>"
                                "</mesh><box><size>1 1 1</size>"),
                "<visual name='vehicle_visual_0'>: needs a <geometry> of one of"),
    "sphere child": (_insert_after("<sphere>", "<center>0 0 0</center>"),
                     "<collision name='vehicle_buoyancy'> <sphere>: <center> is not read"),
    # the model and the file
    "model pose": (_insert_after('<model name="bluerov2_heavy_alpha5">',
                                 "<pose>0 0 1 0 0 0</pose>"),
                   "<model name='bluerov2_heavy_alpha5'> <pose>: a model pose other than the "
                   "identity is not read"),
    "model pose frame": (_insert_after('<model name="bluerov2_heavy_alpha5">',
                                       '<pose relative_to="world">0 0 0 0 0 0</pose>'),
                         "<model name='bluerov2_heavy_alpha5'> <pose>: relative_to 'world'"),
    "static": (_insert_after('<model name="bluerov2_heavy_alpha5">',
                             "<static>true</static>"),
               "<model name='bluerov2_heavy_alpha5'>: <static> other than its default false"),
    "model frame": (_insert_after('<model name="bluerov2_heavy_alpha5">',
                                  "<frame name='f'/>"),
                    "<model name='bluerov2_heavy_alpha5'>: <frame> is not read"),
    "canonical_link": (_attribute('<model name="bluerov2_heavy_alpha5">',
                                  'canonical_link="alpha_base_link"'),
                       "canonical_link 'alpha_base_link' other than its first link"),
    "placement_frame": (_attribute('<model name="bluerov2_heavy_alpha5">',
                                   'placement_frame="vehicle"'),
                        r"attributes \['placement_frame'\] are not read"),
    "thruster child": (_insert_after("<velocity_control>true</velocity_control>",
                                     "<wake_fraction>0.2</wake_fraction>"),
                       r"<plugin name='gz::sim::systems::Thruster'>: <wake_fraction> is not"),
    "plugin attribute": (_attribute('<plugin filename="gz-sim-thruster-system" '
                                    'name="gz::sim::systems::Thruster">', 'always_on="1"'),
                         r"<plugin name='gz::sim::systems::Thruster'>: attributes "
                         r"\['always_on'\]"),
    "sdf attribute": (_attribute('<sdf version="1.9">', 'units="mm"'),
                      r"<sdf>: attributes \['units'\] are not read"),
    "a world light": (lambda t: _edit(t, "</sdf>", "<light name='sun' type='directional'/>"
                                                   "</sdf>"),
                      "needs the root <sdf> with one <model>"),
    "two joints of one name": (lambda t: _edit(t, "</model>", "<joint name='alpha_axis_e' "
                                                              "type='fixed'/></model>"),
                               "two joints have one name"),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_what_the_reader_does_not_read_is_refused_by_name(case, exported, tmp_path):
    edit, message = REFUSED[case]
    path = _write(tmp_path, edit(exported[0]))
    with pytest.raises(URDFError, match=message) as info:
        _read(path)
    assert "\n" not in str(info.value) and "v.sdf" in str(info.value)


def _same_model(back, base):
    assert back.nv == base.nv
    q = base.neutral()
    np.testing.assert_allclose(back.mass_matrix(q), base.mass_matrix(q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.restoring_forces(q), base.restoring_forces(q), rtol=0,
                               atol=1e-12)


ACCEPTED_AT_DEFAULT = {
    "gravity true": _insert_after(VEHICLE, "<gravity>true</gravity><kinematic>0</kinematic>"),
    "model static false": _insert_after('<model name="bluerov2_heavy_alpha5">',
                                        "<static>false</static><pose>0 0 0 0 0 0</pose>"),
    "damping 0": _insert_after("<axis>", "<dynamics><damping>0</damping><friction>0.0"
                                         "</friction></dynamics>"),
    "limit stiffness 1e8": _insert_after("<limit>", "<stiffness>100000000</stiffness>"
                                                    "<dissipation>1</dissipation>"),
    "max_contacts 10": _insert_after(COLLISION, "<max_contacts>10</max_contacts>"),
    "inertial pose in its link": lambda t: _edit(t, "<inertial>\n        <pose>",
                                                 '<inertial><pose relative_to="vehicle">'),
    "axis in its joint": lambda t: _edit(t, "<xyz>0 0 1</xyz>",
                                         '<xyz expressed_in="alpha_axis_e">0 0 1</xyz>'),
    "axis xyz absent (0 0 1)": lambda t: _edit(t, "<xyz>0 0 1</xyz>", ""),
    "canonical link the first": _attribute('<model name="bluerov2_heavy_alpha5">',
                                           'canonical_link="vehicle"'),
}


@pytest.mark.parametrize("case", sorted(ACCEPTED_AT_DEFAULT))
def test_a_setting_at_its_sdformat_default_reads_as_the_unedited_file(case, exported,
                                                                      tmp_path):
    _same_model(_read(_write(tmp_path, ACCEPTED_AT_DEFAULT[case](exported[0]))), exported[1])


def test_the_default_axis_is_sdformats_z_not_urdfs_x(exported, tmp_path):
    """The contrast of the "axis xyz absent" case: an x axis gives another M."""
    back = _read(_write(tmp_path, _edit(exported[0], "<xyz>0 0 1</xyz>", "<xyz>1 0 0</xyz>")))
    q = exported[1].neutral()
    assert not np.allclose(back.mass_matrix(q), exported[1].mass_matrix(q), rtol=0, atol=1e-9)


@pytest.mark.parametrize("form", ["degrees", "quat_xyzw"])
def test_a_pose_in_degrees_or_as_a_quaternion_is_the_same_rotation(form, exported, tmp_path):
    text, base = exported
    head, numbers, values = _joint_pose(text)
    rpy = values[3:]
    if form == "degrees":
        attribute, rotation = 'degrees="true"', [repr(math.degrees(a)) for a in rpy]
    else:  # Pinocchio's quaternion of the URDF rpy rotation (an independent conversion)
        quat = pin.Quaternion(pin.rpy.rpyToMatrix(np.array(rpy))).coeffs()  # x y z w
        attribute, rotation = 'rotation_format="quat_xyzw"', [repr(float(x)) for x in quat]
    new = f"{head} {attribute}>{' '.join(numbers.split()[:3] + rotation)}</pose>"
    back = _read(_write(tmp_path, _edit(text, f"{head}>{numbers}</pose>", new)))
    _same_model(back, base)
    if form == "degrees":  # the same numbers read as radians: another model
        wrong = _edit(text, f"{head}>{numbers}</pose>",
                      f"{head}>{' '.join(numbers.split()[:3] + rotation)}</pose>")
        q = base.neutral()
        assert not np.allclose(_read(_write(tmp_path, wrong)).mass_matrix(q),
                               base.mass_matrix(q), rtol=0, atol=1e-9)


def test_a_quaternion_not_of_norm_1_is_refused(exported, tmp_path):
    head, numbers, _ = _joint_pose(exported[0])
    text = _edit(exported[0], f"{head}>{numbers}</pose>",
                 f'{head} rotation_format="quat_xyzw">0 0 0 0 0 0.5 0.9</pose>')
    with pytest.raises(URDFError, match=r"<pose>: quaternion \['0', '0', '0.5', '0.9'\] is "
                                        "not of norm 1"):
        _read(_write(tmp_path, text))


def test_absent_inertia_and_mass_are_sdformats_defaults(exported, tmp_path):
    """inertial.sdf: mass 1, ixx = iyy = izz = 1 (not 0), products 0."""
    text = exported[0]
    start = text.index('<link name="alpha_shoulder_link">')
    link = text[start:text.index("</link>", start)]
    bare = re.sub(r"<(mass|ixx|iyz)>[^<]*</\1>", "", link)
    back = _read(_write(tmp_path, text.replace(link, bare)))
    spec = back.description.links["alpha_shoulder_link"]
    source = exported[1].description.links["alpha_shoulder_link"]
    assert spec.mass == 1.0
    assert spec.inertia_L[0, 0] == 1.0 and spec.inertia_L[1, 2] == 0.0
    assert spec.inertia_L[1, 1] == source.inertia_L[1, 1] and spec.inertia_L[0, 1] == (
        source.inertia_L[0, 1])


def test_absent_axis_and_limit_are_sdformats_defaults(exported, tmp_path):
    """joint.sdf: axis 0 0 1, bounds -+1e16, effort and velocity -1 (not enforced: this
    project's 0, no limit)."""
    text = exported[0]
    start = text.index(JOINT_E)
    axis = text[text.index("<axis>", start):text.index("</axis>", start) + len("</axis>")]
    back = _read(_write(tmp_path, text.replace(axis, "")))
    _same_model(back, exported[1])  # the exported axis is 0 0 1
    index = back.model.getJointId("alpha_axis_e")
    row = back.model.joints[index].idx_q
    assert back.model.lowerPositionLimit[row] == -1e16
    assert back.model.upperPositionLimit[row] == 1e16
    assert back.model.effortLimit[back.model.joints[index].idx_v] == 0.0
    partial = _read(_write(tmp_path, _edit(text, "<effort>9.0</effort>", "<effort>-1</effort>")))
    assert partial.model.effortLimit[partial.model.joints[index].idx_v] == 0.0
