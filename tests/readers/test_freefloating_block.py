"""freefloating_gazebo's link ``<buoyancy>`` and ``<fluid>``: by hand, both paths, errors.

Hand values follow freefloating-gazebo/freefloating_gazebo at commit 277a50f4:
src/hydro_model_parser.cpp (buoyancy ``9.81 m compensation density``, line 317; damping
``type="linear"`` or quadratic, lines 342-378; everything times ``<density>``, 381-387),
src/hydro_link.cpp (force ``-l v - q |v| v`` per axis, lines 37-41) and
src/freefloating_gazebo_fluid.cpp (the linear part applied at the center of buoyancy,
line 185, the moment part as a torque, 189).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_urdf_text, read_hydro_parameters

from helpers import box, joint, link, robot

G500_BUOYANCY = ("<buoyancy><compensation>1.01</compensation><origin xyz=\"-0.55 0 0.15\"/>"
                 '<limit radius=".5"/><damping xyz="60 100 100" rpy="20 50 50"/></buoyancy>')
"""The Girona 500 of freefloating_gazebo_demo (urdf/g500.xacro), its CoB height rounded."""


def entry_of(text: str, name: str = "body"):
    return read_hydro_parameters(parse_urdf_text(text)).links[name]


def test_g500_buoyancy_and_damping_by_hand():
    entry = entry_of(robot(link("body", box() + G500_BUOYANCY, mass=100.0)))
    r = np.array([-0.55, 0.0, 0.15])
    np.testing.assert_array_equal(entry.override.center_of_buoyancy, r)
    Q = entry.override.quadratic_damping
    np.testing.assert_array_equal(np.diag(Q), [60, 100, 100, 20, 50, 50])
    # moment of the force at r: tau += r x f, with f_j = -q_j |v_j| v_j
    assert Q[3, 1] == pytest.approx(-0.15 * 100) and Q[3, 2] == 0.0     # (r x f)_x = -r_z f_y
    assert Q[4, 0] == pytest.approx(0.15 * 60) and Q[4, 2] == pytest.approx(0.55 * 100)
    assert Q[5, 1] == pytest.approx(-0.55 * 100) and Q[5, 0] == 0.0
    np.testing.assert_array_equal(Q[:3, 3:], 0.0)
    assert entry.override.linear_damping is None and entry.override.added_mass is None
    assert entry.weight_buoyancy.ratio == 1.01 and entry.weight_buoyancy.gravity == 9.81
    assert "no effect on a submerged body" in entry.hints["limit"]
    assert entry.parameter_sources(has_shapes=True)["volume"] == "freefloating block <compensation>"


@pytest.mark.parametrize("fluid", [None, Fluid(rho=1000.0, g=9.81), Fluid(rho=1028.0, g=9.8)])
def test_compensation_is_a_force_from_the_weight_at_9_81(fluid):
    uvms = UVMS.from_urdf_text(robot(link("body", box() + G500_BUOYANCY, mass=100.0)),
                               fluid=fluid)
    buoyancy = uvms.fluid.rho * uvms.bodies["body"].volume * uvms.fluid.g
    assert buoyancy == pytest.approx(9.81 * 100.0 * 1.01, rel=1e-14)  # P:317, in newtons


def test_damping_force_equals_freefloating_formula(rng):
    uvms = UVMS.from_urdf_text(robot(link("body", box() + G500_BUOYANCY, mass=100.0)))
    q_lin, q_ang = np.array([60.0, 100, 100]), np.array([20.0, 50, 50])
    r = np.array([-0.55, 0.0, 0.15])
    for _ in range(3):
        nu = rng.normal(size=6)
        f = -q_lin * np.abs(nu[:3]) * nu[:3]             # hydro_link.cpp:40-41
        tau = -q_ang * np.abs(nu[3:]) * nu[3:] + np.cross(r, f)  # applied at r (F:185, 189)
        np.testing.assert_allclose(uvms.damping_forces(uvms.neutral(), nu),
                                   -np.concatenate([f, tau]), rtol=1e-13, atol=1e-12)


def test_fluid_form_with_density_added_mass_and_linear_damping():
    added = " ".join("2" if i in (0, 7, 14) else ("0.5" if i in (21, 28, 35) else "0")
                     for i in range(36))
    fluid = ("<fluid><density>3</density><buoyancy><compensation>0.5</compensation></buoyancy>"
             f"<hydrodynamics><added_mass>{added}</added_mass>"
             '<damping type="linear" xyz="1 2 3"/><drag rpy="4 5 6"/></hydrodynamics></fluid>')
    entry = entry_of(robot(link("body", box() + fluid, mass=2.0)))
    np.testing.assert_array_equal(np.diag(entry.override.added_mass), [6, 6, 6, 1.5, 1.5, 1.5])
    np.testing.assert_array_equal(np.diag(entry.override.linear_damping), [3, 6, 9, 0, 0, 0])
    np.testing.assert_array_equal(np.diag(entry.override.quadratic_damping),
                                  [0, 0, 0, 12, 15, 18])
    assert entry.weight_buoyancy.ratio == 1.5  # compensation x density (P:317)
    np.testing.assert_array_equal(entry.override.center_of_buoyancy, [0, 0, 0])
    assert "not the fluid's density" in entry.hints["density"]


def test_both_paths_agree_on_a_vehicle_with_an_arm(write_urdf, rng):
    arm = ('<buoyancy><compensation>0.9</compensation><origin xyz="0.1 0 0.02"/>'
           '<damping type="linear" xyz="5 6 7" rpy="0.5 0.6 0.7"/></buoyancy>')
    path = write_urdf(robot(
        link("vehicle", box("0.6 0.4 0.3") + G500_BUOYANCY, mass=40.0),
        link("arm", box("0.2 0.05 0.05") + arm, mass=1.5, com="0.1 0 0"),
        joint("j1", "vehicle", "arm", xyz="0.3 0 0.1", rpy="0.2 0 0.4", axis="0 1 0")))
    pin_uvms = UVMS.from_urdf(path)
    kane = KaneUVMS.from_urdf(path)
    assert pin_uvms.bodies["arm"].volume == pytest.approx(
        0.9 * 9.81 * 1.5 / (pin_uvms.fluid.rho * pin_uvms.fluid.g), rel=1e-15)
    for _ in range(3):
        q = pin_uvms.neutral()
        q[3:7] = rng.normal(size=4)
        q[3:7] /= np.linalg.norm(q[3:7])
        q[7] = rng.uniform(-1, 1)
        v, a = rng.normal(size=7), rng.normal(size=7)
        np.testing.assert_allclose(kane.mass_matrix(q), pin_uvms.mass_matrix(q), rtol=1e-11,
                                   atol=1e-11)
        pin_q = pin_uvms.hydro_generalized_forces(q, v, a)
        kane_q = kane.generalized_forces(q, v, a)
        for term in ("drag", "buoyancy", "gravity", "added_mass"):
            np.testing.assert_allclose(kane_q[term], pin_q[term], rtol=1e-10, atol=1e-10)


def test_an_element_on_a_fixed_joint_is_dropped_as_freefloating_drops_it():
    text = robot(link("vehicle", box(), mass=10.0),
                 link("foam", box("0.1 0.1 0.1") + G500_BUOYANCY, mass=0.5),
                 joint("fix", "vehicle", "foam", kind="fixed"))
    with pytest.warns(HydroModelWarning, match=r"link 'foam': its <buoyancy> is ignored.*fixed "
                                               r"joint"):
        params = read_hydro_parameters(parse_urdf_text(text))
    assert params.links["foam"].override is None


def test_compensation_takes_the_link_own_mass_not_the_merged_body(write_urdf):
    """hydro_model_parser.cpp:317 ``inertial->mass``: a battery fixed to it adds no buoyancy."""
    path = write_urdf(robot(
        link("base", box() + "<buoyancy><compensation>1</compensation></buoyancy>", mass=10.0),
        link("battery", mass=5.0), joint("fix", "base", "battery", kind="fixed")))
    for system in (UVMS.from_urdf(path), KaneUVMS.from_urdf(path)):
        (base,) = [b.hydro for b in system.bodies if b.name == "base"]
        buoyancy = system.fluid.rho * base.volume * system.fluid.g
        assert buoyancy == pytest.approx(9.81 * 10.0, rel=1e-14)  # not 9.81 * 15


@pytest.mark.parametrize("element", ["<buoyancy><compensation>0</compensation></buoyancy>",
                                     "<fluid><buoyancy><compensation>0</compensation>"
                                     "</buoyancy></fluid>"])
def test_an_explicit_compensation_of_zero_gives_no_buoyancy(write_urdf, element):
    """Given, 0 is 9.81 m 0 density = 0 N (P:317), not the collision shapes' buoyancy."""
    path = write_urdf(robot(link("body", box() + element, mass=10.0)))
    for system in (UVMS.from_urdf(path), KaneUVMS.from_urdf(path)):
        (body,) = [b.hydro for b in system.bodies]
        assert body.volume == 0.0
        assert np.any(body.added_mass_L)  # the shapes' added mass and drag stay


# ---------------------------------------------------------------- refused
BAD = {
    "added mass off the origin": (
        "<buoyancy><origin xyz=\"0.1 0 0\"/><added_mass>" + " ".join(["0"] * 36)
        + "</added_mass></buoyancy>", r"<added_mass> with <origin xyz> \[0.1, 0.0, 0.0\].*"
                                      r"non-symmetric added mass"),
    "unknown child": ("<buoyancy><compensation>1</compensation><volume>1</volume></buoyancy>",
                      r"link 'body' <buoyancy> \(freefloating_gazebo\): unknown element "
                      r"<volume>"),
    "unknown fluid child": ("<fluid><buoyancy><mass>1</mass></buoyancy></fluid>",
                            r"<fluid> \(freefloating_gazebo\) <buoyancy>: unknown element "
                            r"<mass>"),
    "damping type": ('<buoyancy><damping type="lin" xyz="1 1 1"/></buoyancy>',
                     r"type 'lin' must be 'linear' or 'quadratic'"),
    "damping count": ('<buoyancy><damping xyz="1 1"/></buoyancy>',
                      r"<damping xyz> must be 3 numbers: '1 1' has 2 numbers, 3 expected"),
    "underscore in a number": ("<buoyancy><compensation>1_0</compensation></buoyancy>",
                               r"<compensation> must be 1 number\(s\): '1_0' is not a number "
                               r"in urdfdom's grammar"),
    "underscore in xyz": ('<buoyancy><origin xyz="0 0 1_0"/></buoyancy>',
                          r"<origin xyz> must be 3 numbers: '1_0' is not a number"),
    "underscore in density": ("<fluid><density>1_0</density></fluid>",
                              r"<density> must be 1 number\(s\): '1_0'"),
    "underscore in added mass": ("<buoyancy><added_mass>1_0" + " 0" * 35
                                 + "</added_mass></buoyancy>",
                                 r"<added_mass> must be 36 number\(s\): '1_0'"),
    "damping attribute": ('<buoyancy><damping xyz="1 1 1" frame="x"/></buoyancy>',
                          r"<damping> has unknown attribute\(s\) \['frame'\]"),
    "damping twice": ('<buoyancy><damping xyz="1 1 1"/><drag xyz="2 2 2"/></buoyancy>',
                      r"the quadratic xyz damping is given twice"),
    "negative damping": ('<buoyancy><damping xyz="-1 1 1"/></buoyancy>', r"must be >= 0"),
    "both forms": ("<buoyancy><compensation>1</compensation></buoyancy>"
                   "<fluid><buoyancy><compensation>1</compensation></buoyancy></fluid>",
                   r"2 freefloating_gazebo elements \['<buoyancy>', '<fluid>'\]; give one"),
    "negative compensation": ("<buoyancy><compensation>-1</compensation></buoyancy>",
                              r"<compensation> must be >= 0"),
    "bad density": ("<fluid><density>0</density></fluid>", r"<density> must be > 0"),
    "and hydrodynamics": ("<buoyancy><compensation>1</compensation></buoyancy>"
                          '<hydrodynamics><volume value="0.1"/></hydrodynamics>',
                          r"given in 2 places"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_refused(case):
    body, message = BAD[case]
    with pytest.raises(HydroModelError, match=message) as info:
        UVMS.from_urdf_text(robot(link("body", box() + body)))
    assert "\n" not in str(info.value) and "file '<string>'" in str(info.value)


def test_compensation_without_mass_is_refused():
    with pytest.raises(HydroModelError, match=r"<compensation> needs a link with mass"):
        UVMS.from_urdf_text(robot(link("body", box() + G500_BUOYANCY, mass=None)))


def test_the_fluid_world_plugin_in_a_urdf_is_refused_by_name():
    plugin = ('<gazebo><plugin name="freefloating_gazebo_fluid" '
              'filename="libfreefloating_gazebo_fluid.so"><surface>0 0 0</surface></plugin>'
              "</gazebo>")
    with pytest.raises(HydroModelError, match=r"libfreefloating_gazebo_fluid.so.*a world "
                                              r"plugin.*remove it from the URDF"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HydroModelWarning)
            UVMS.from_urdf_text(robot(link("body", box() + G500_BUOYANCY, mass=100.0), plugin))
