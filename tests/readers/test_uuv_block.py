"""UUV Simulator's underwater-object plugin block: conversion by hand, the RexROV, errors.

Hand values follow UUV Simulator's formulas (uuv_gazebo_plugins/.../HydrodynamicModel.cc
at commit bfb40cb1): the twist is turned FLU -> FRD by negating y and z (ToNED, lines
128-134), the damping force is ``-D nu`` with
``D = -(D_lin + u D_fwd + diag(q_i |nu_i|))`` (lines 406, 472-486), and the added-mass
force ``-M_a nu_dot`` (line 409).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_urdf_text, read_hydro_parameters, read_urdf
from uvms_pin.readers.uuv_block import T_FLU_FRD, uuv_added_mass, uuv_damping, uuv_volume

from helpers import box, cylinder, joint, link, robot

REXROV = Path(__file__).resolve().parents[1] / "data" / "rexrov_uuv.urdf"

REXROV_ADDED_MASS_FRD = np.array([
    [779.79, -6.8773, -103.32, 8.5426, -165.54, -7.8033],
    [-6.8773, 1222, 51.29, 409.44, -5.8488, 62.726],
    [-103.32, 51.29, 3659.9, 6.1112, -386.42, 10.774],
    [8.5426, 409.44, 6.1112, 534.9, -10.027, 21.019],
    [-165.54, -5.8488, -386.42, -10.027, 842.69, -1.1162],
    [-7.8033, 62.726, 10.775, 21.019, -1.1162, 224.32],
])
REXROV_LINEAR = np.array([-74.82, -69.48, -728.4, -268.8, -309.77, -105])
REXROV_QUADRATIC = np.array([-748.22, -992.53, -1821.01, -672, -774.44, -523.27])


def uuv_plugin(link_body: str, name: str = "body", extra: str = "") -> str:
    return ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
            f'{extra}<link name="{name}">{link_body}</link></plugin></gazebo>')


def fossen(body: str) -> str:
    return f"<hydrodynamic_model><type>fossen</type>{body}</hydrodynamic_model>"


def uuv_damping_force_flu(D_lin, D_fwd, q, nu_flu):
    """UUV Simulator's damping force, written from its formulas, in FLU."""
    nu = T_FLU_FRD @ nu_flu  # ToNED
    D = -(D_lin + nu[0] * D_fwd) - np.diag(q * np.abs(nu))
    return T_FLU_FRD @ (-D @ nu)  # FromNED


def project_damping_force(D_L, Q, D_LFS, nu):
    """This project's damping law -(D_L nu + u D_LFS nu + D_Q(|nu|) nu)."""
    return -(D_L @ nu + nu[0] * D_LFS @ nu + (Q * np.abs(nu)[None, :]) @ nu)


# ---------------------------------------------------------------- hand conversions
def test_added_mass_flips_the_entries_that_couple_y_or_z_with_x_or_roll():
    Ma = np.zeros((6, 6))
    Ma[0, 1] = Ma[1, 0] = 2.0   # x-y: one flipped axis -> sign changes
    Ma[1, 2] = Ma[2, 1] = 3.0   # y-z: two flipped axes -> sign kept
    Ma[0, 3] = Ma[3, 0] = 4.0   # x-roll: none flipped -> kept
    Ma[2, 4] = Ma[4, 2] = -5.0  # z-pitch: two flipped -> kept
    Ma[3, 5] = Ma[5, 3] = 6.0   # roll-yaw: one flipped -> changes
    M_A = uuv_added_mass(Ma + np.eye(6), scaling=2.0, offset=0.5)
    assert M_A[0, 1] == -4.0 and M_A[1, 2] == 6.0 and M_A[0, 3] == 8.0
    assert M_A[2, 4] == -10.0 and M_A[3, 5] == -12.0
    np.testing.assert_array_equal(np.diag(M_A), 2.0 * 1.5 * np.ones(6))


def test_damping_signs_offsets_and_scaling_by_hand():
    D_lin = np.diag([-1.0, -2, -3, -4, -5, -6])
    D_lin[0, 1] = -7.0
    D_fwd = np.zeros((6, 6))
    D_fwd[1, 5] = -0.5
    q = np.array([-10.0, -20, -30, -40, -50, -60])
    D_L, Q, D_LFS = uuv_damping(D_lin, q, D_fwd, scaling=2.0, offset_linear=-1.0,
                                offset_forward_speed=0.0, offset_quadratic=-1.0)
    # D_L = -s T (D_lin + o I) T
    np.testing.assert_array_equal(np.diag(D_L), 2.0 * np.array([2.0, 3, 4, 5, 6, 7]))
    assert D_L[0, 1] == -14.0           # x-y coupling flips with T
    assert D_LFS[1, 5] == 1.0           # y-yaw: both flipped, sign kept, negated
    np.testing.assert_array_equal(np.diag(Q), 2.0 * np.array([11.0, 21, 31, 41, 51, 61]))
    assert np.count_nonzero(Q - np.diag(np.diag(Q))) == 0


def test_converted_damping_force_equals_uuv_formula(rng):
    D_lin = rng.normal(size=(6, 6)) - 5.0 * np.eye(6)
    D_fwd = rng.normal(size=(6, 6))
    q = -rng.uniform(1.0, 9.0, 6)
    D_L, Q, D_LFS = uuv_damping(D_lin, q, D_fwd)
    for _ in range(5):
        nu = rng.normal(size=6)
        np.testing.assert_allclose(project_damping_force(D_L, Q, D_LFS, nu),
                                   uuv_damping_force_flu(D_lin, D_fwd, q, nu), rtol=1e-13,
                                   atol=1e-12)


def test_converted_added_mass_force_equals_uuv_formula(rng):
    A = rng.normal(size=(6, 6))
    Ma = A @ A.T
    nu_dot = rng.normal(size=6)
    uuv = T_FLU_FRD @ (-Ma @ (T_FLU_FRD @ nu_dot))
    np.testing.assert_allclose(-uuv_added_mass(Ma) @ nu_dot, uuv, rtol=1e-14, atol=1e-13)


def test_volume_scaling_and_offset():
    assert uuv_volume(0.2, scaling=1.5, offset=0.1) == pytest.approx(0.45)
    assert uuv_volume(0.2, offset=-0.3) == 0.0


# ---------------------------------------------------------------- the RexROV
@pytest.fixture(scope="module")
def rexrov():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        uvms = UVMS.from_urdf(REXROV)
    return uvms, caught


def test_rexrov_volume_cob_and_density_come_from_the_block(rexrov):
    uvms, _ = rexrov
    row = uvms.bodies["rexrov/base_link"]
    assert row.volume == 1.83826
    np.testing.assert_array_equal(row.center_of_buoyancy_L, [0.0, 0.0, 0.3])
    assert uvms.fluid.rho == 1028.0


def test_rexrov_added_mass_in_M_at_the_vehicle(rexrov):
    uvms, caught = rexrov
    expected = T_FLU_FRD @ REXROV_ADDED_MASS_FRD @ T_FLU_FRD
    expected = 0.5 * (expected + expected.T)  # its only asymmetry: 10.774 / 10.775
    # by hand, a few entries: x-y flips, y-z keeps, x-pitch flips, y-roll flips,
    assert expected[0, 1] == pytest.approx(6.8773)
    assert expected[1, 2] == pytest.approx(51.29)
    assert expected[0, 4] == pytest.approx(165.54)
    assert expected[1, 3] == pytest.approx(-409.44)
    assert expected[2, 5] == pytest.approx(10.7745)  # z-yaw: both flip, kept; symmetrized
    row = uvms.bodies["rexrov/base_link"]
    np.testing.assert_allclose(row.added_mass_L, expected, rtol=0, atol=1e-12)
    q = uvms.neutral()
    M = uvms.mass_matrix(q)
    m = 1862.87
    inertia = np.array([[525.39, 1.44, 33.41], [1.44, 794.20, 2.6], [33.41, 2.6, 691.23]])
    M_RB = np.block([[m * np.eye(3), np.zeros((3, 3))], [np.zeros((3, 3)), inertia]])
    np.testing.assert_allclose(M[:6, :6], M_RB + expected, rtol=1e-12, atol=1e-9)
    assert any(issubclass(w.category, HydroModelWarning) and "not symmetric" in str(w.message)
               for w in caught)


def test_rexrov_damping_replaces_strip_drag(rexrov):
    uvms, _ = rexrov
    override = uvms.description.links["rexrov/base_link"].override
    np.testing.assert_array_equal(override.linear_damping, np.diag(-REXROV_LINEAR))
    np.testing.assert_array_equal(override.quadratic_damping, np.diag(-REXROV_QUADRATIC))
    np.testing.assert_array_equal(override.linear_damping_forward_speed, np.zeros((6, 6)))


def test_rexrov_kane_path_reads_the_same_block(rexrov):
    uvms, _ = rexrov
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        kane = KaneUVMS.from_urdf(REXROV)
    q = uvms.neutral()
    np.testing.assert_allclose(kane.mass_matrix(q), uvms.mass_matrix(q), rtol=1e-12, atol=1e-9)
    assert kane.fluid.rho == 1028.0


def test_rexrov_sources():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        params = read_hydro_parameters(read_urdf(REXROV))
    entry = params.links["rexrov/base_link"]
    sources = entry.parameter_sources(has_shapes=True)
    assert sources == {"volume": "UUV block", "center_of_buoyancy": "UUV block",
                       "added_mass": "UUV block", "damping": "UUV block",
                       "drag_coefficient": "-"}
    assert "box" in entry.hints
    assert params.fluid.rho == 1028.0 and params.fluid.rho_source == "UUV block <fluid_density>"


# ---------------------------------------------------------------- precedence
def load(text: str) -> UVMS:
    return UVMS.from_urdf_text(text)


def test_block_volume_replaces_shape_volume_and_shape_added_mass_stays():
    from hydrodynamics import Fluid

    shape_only = UVMS.from_urdf_text(robot(link("body", box("0.4 0.3 0.2"), mass=10.0)),
                                     fluid=Fluid(rho=1028.0))
    text = robot(link("body", box("0.4 0.3 0.2"), mass=10.0),
                 uuv_plugin("<volume>0.05</volume>"))
    uvms = load(text)
    assert uvms.bodies["body"].volume == 0.05
    np.testing.assert_array_equal(uvms.bodies["body"].added_mass_L,
                                  shape_only.bodies["body"].added_mass_L)
    assert uvms.fluid.rho == 1028.0  # UUV Simulator's default, UnderwaterObjectPlugin.cc:81


def test_neutrally_buoyant_volume_follows_the_density(write_urdf):
    from hydrodynamics import Fluid

    path = write_urdf(robot(link("body", box(), mass=12.0),
                            uuv_plugin("<neutrally_buoyant>true</neutrally_buoyant>")))
    for rho in (1028.0, 997.0):
        for system in (UVMS.from_urdf(path, fluid=Fluid(rho=rho)),
                       KaneUVMS.from_urdf(path, fluid=Fluid(rho=rho))):
            body = system.bodies[0].hydro
            assert rho * body.volume == pytest.approx(12.0, rel=1e-15)


def test_text_forms_inside_hydrodynamics():
    hydro = ("<hydrodynamics><volume>0.2</volume>"
             "<center_of_buoyancy>0 0 0.1</center_of_buoyancy></hydrodynamics>")
    uvms = load(robot(link("body", box() + hydro)))
    assert uvms.bodies["body"].volume == 0.2
    np.testing.assert_array_equal(uvms.bodies["body"].center_of_buoyancy_L, [0, 0, 0.1])


def test_other_uuv_plugins_are_not_hydrodynamic():
    thruster = ('<gazebo><plugin name="thruster" filename="libuuv_thruster_ros_plugin.so">'
                "<linkName>rotor</linkName><jointName>spin</jointName><thrusterID>0</thrusterID>"
                "<dynamics><type>ZeroOrder</type></dynamics>"
                "<conversion><type>Basic</type><rotorConstant>1</rotorConstant></conversion>"
                "</plugin></gazebo>")
    uvms = load(robot(link("body", box()), link("rotor", cylinder(0.01, 0.01), mass=0.001),
                      joint("spin", "body", "rotor", "continuous"), thruster))
    assert uvms.bodies["body"].volume == pytest.approx(0.4 * 0.3 * 0.2)


# ---------------------------------------------------------------- refused
BAD_BLOCKS = {
    "number outside urdfdom's grammar": (uuv_plugin("<volume>1_0</volume>"),
                                         r"<volume> must be numbers, got '1_0': is not a "
                                         r"number in urdfdom's grammar"),
    "unknown plugin child": (uuv_plugin("<volume>0.1</volume>", extra="<wave>1</wave>"),
                             r"unknown element <wave>"),
    "unknown link child": (uuv_plugin("<volume>0.1</volume><mass>3</mass>"),
                           r"<link name='body'>: unknown element <mass>"),
    "unknown model child": (uuv_plugin(fossen("<drag>1</drag>")),
                            r"<hydrodynamic_model>: unknown element <drag>"),
    "model type": (uuv_plugin("<hydrodynamic_model><type>sphereoid</type>"
                              "</hydrodynamic_model>"),
                   r"<type> 'sphereoid' is not one of UUV Simulator's models \['fossen', "
                   r"'sphere', 'cylinder', 'spheroid', 'box'\]"),
    "no type": (uuv_plugin("<hydrodynamic_model><added_mass>1</added_mass>"
                           "</hydrodynamic_model>"), r"<type> is missing"),
    "surface vessel": (uuv_plugin("<volume>0.1</volume><metacentric_width>0.1"
                                  "</metacentric_width>"), r"surface vessel"),
    "added mass count": (uuv_plugin(fossen("<added_mass>1 2 3</added_mass>")),
                         r"<added_mass> needs 36 numbers, got 3"),
    "damping count": (uuv_plugin(fossen("<linear_damping>1 2 3</linear_damping>")),
                      r"<linear_damping> needs 6 or 36 numbers, got 3"),
    "not a number": (uuv_plugin("<volume>${volume}</volume>"),
                     r"<volume> must be numbers, got '\$\{volume\}'"),
    "bad boolean": (uuv_plugin("<neutrally_buoyant>yes</neutrally_buoyant>"),
                    r"<neutrally_buoyant> must be true, false, 1 or 0, got 'yes'"),
    "zero volume": (uuv_plugin("<volume>0.1</volume>" + fossen(
        "<offset_volume>-0.1</offset_volume>")), r"buoyant volume of 0 m\^3"),
    "negative scaling": (uuv_plugin(fossen("<scaling_damping>-1</scaling_damping>")),
                         r"<scaling_damping> must be >= 0"),
    "unknown link": (uuv_plugin("<volume>0.1</volume>", name="nope"),
                     r"names link 'nope', which the URDF does not have"),
    "non-dissipative": (uuv_plugin(fossen("<linear_damping>1 1 1 1 1 1</linear_damping>")),
                        r"link 'body'.*linear_damping"),
    "other uuv plugin with fluid data": (
        '<gazebo><plugin name="x" filename="libuuv_custom_plugin.so"><link name="body">'
        "<volume>0.1</volume></link></plugin></gazebo>",
        r"plugin filename='libuuv_custom_plugin.so'.*looks hydrodynamic"),
    "unknown hydrodynamic plugin": (
        '<gazebo><plugin name="h" filename="libfreefloating_hydrodynamics.so"/></gazebo>',
        r"plugin filename='libfreefloating_hydrodynamics.so'.*looks hydrodynamic"),
}


@pytest.mark.parametrize("case", sorted(BAD_BLOCKS))
def test_refused(case):
    block, message = BAD_BLOCKS[case]
    with pytest.raises(HydroModelError, match=message) as info:
        load(robot(link("body", box()), block))
    assert "\n" not in str(info.value)
    assert "file '<string>'" in str(info.value)


def test_both_hydrodynamics_and_a_block_is_refused():
    hydro = '<hydrodynamics><volume value="0.1"/></hydrodynamics>'
    with pytest.raises(HydroModelError, match=r"link 'body'.*given in 2 places"):
        load(robot(link("body", box() + hydro), uuv_plugin("<volume>0.1</volume>")))


def test_both_text_and_attribute_is_refused():
    hydro = '<hydrodynamics><volume value="0.1">0.2</volume></hydrodynamics>'
    with pytest.raises(HydroModelError, match=r"both a value= attribute and a text value"):
        load(robot(link("body", box() + hydro)))


def test_neutrally_buoyant_without_mass_is_refused():
    with pytest.raises(HydroModelError, match=r"<neutrally_buoyant> needs a link with mass"):
        load(robot(link("body", box(), mass=None),
                   uuv_plugin("<neutrally_buoyant>1</neutrally_buoyant>")))


def test_mass_and_volume_without_shape_or_added_mass_warns():
    with pytest.warns(HydroModelWarning, match=r"link 'body'.*gets no added mass"):
        parse = parse_urdf_text(robot(link("body", mass=3.0),
                                      uuv_plugin("<volume>0.003</volume>")))
        read_hydro_parameters(parse)


def test_rexrov_damping_forces_equal_uuv_formula(rexrov, rng):
    """The loaded RexROV's D v (all paths' drag term) is UUV Simulator's, by its formula."""
    uvms, _ = rexrov
    q = uvms.neutral()
    for _ in range(3):
        v = rng.normal(size=6)
        uuv_force = uuv_damping_force_flu(np.diag(REXROV_LINEAR), np.zeros((6, 6)),
                                          REXROV_QUADRATIC, v)
        np.testing.assert_allclose(uvms.damping_forces(q, v), -uuv_force, rtol=1e-12,
                                   atol=1e-9)
        fossen = uvms.fossen_matrices(q, v)
        D_hand = np.diag(-REXROV_LINEAR) + np.diag(-REXROV_QUADRATIC * np.abs(v))
        np.testing.assert_allclose(fossen.D, D_hand, rtol=1e-13, atol=1e-9)
        np.testing.assert_allclose(fossen.M_A, uvms.bodies[0].added_mass_L, rtol=0, atol=0)


def test_block_forces_on_a_link_with_an_offset_center_of_mass_warn():
    text = robot(link("body", box(), mass=5.0, com="0.1 0 0"),
                 uuv_plugin(fossen("<linear_damping>-1 -1 -1 -1 -1 -1</linear_damping>")))
    with pytest.warns(HydroModelWarning, match=r"center of mass \[0.1, 0.0, 0.0\].*r_G x f"):
        read_hydro_parameters(parse_urdf_text(text))
    centered = robot(link("body", box(), mass=5.0),
                     uuv_plugin(fossen("<linear_damping>-1 -1 -1 -1 -1 -1</linear_damping>")))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_hydro_parameters(parse_urdf_text(centered))


def test_sources_of_hydrodynamics_element_and_shapes():
    hydro = ('<hydrodynamics><drag coefficient="0.9"/><volume>0.01</volume>'
             '<linear_damping value="1 1 1 1 1 1"/></hydrodynamics>')
    params = read_hydro_parameters(parse_urdf_text(robot(link("a", box() + hydro),
                                                         link("b", box()))))
    assert params.links["a"].parameter_sources(has_shapes=True) == {
        "volume": "<hydrodynamics>", "center_of_buoyancy": "shape", "added_mass": "shape",
        "damping": "<hydrodynamics>", "drag_coefficient": "<hydrodynamics>"}
    assert params.links["b"].parameter_sources(has_shapes=True) == {
        "volume": "shape", "center_of_buoyancy": "shape", "added_mass": "shape",
        "damping": "shape (strip drag)", "drag_coefficient": "default"}
    assert params.blocks == () and params.fluid.rho is None


def test_blocks_on_an_arm_link_agree_between_the_paths(write_urdf, rng):
    """A UUV block on a moving link (full FRD matrices): Pinocchio and Kane agree."""
    A = rng.normal(size=(6, 6))
    Ma = A @ A.T + np.eye(6)
    lin = -(np.eye(6) * 5.0 + 0.1 * rng.normal(size=(6, 6)))
    numbers = " ".join(f"{x:.17g}" for x in Ma.ravel())
    lin_numbers = " ".join(f"{x:.17g}" for x in lin.ravel())
    block = ('<gazebo><plugin name="p" filename="libuuv_underwater_object_ros_plugin.so">'
             '<link name="arm"><volume>0.002</volume><center_of_buoyancy>0.1 0 0'
             "</center_of_buoyancy>" + fossen(
                 f"<added_mass>{numbers}</added_mass><linear_damping>{lin_numbers}"
                 "</linear_damping><quadratic_damping>-3 -3 -3 -0.2 -0.2 -0.2"
                 "</quadratic_damping>") + "</link></plugin></gazebo>")
    path = write_urdf(robot(
        link("vehicle", box("0.6 0.4 0.3"), mass=20.0),
        link("arm", cylinder(0.04, 0.2, '<origin xyz="0.1 0 0" rpy="0 1.5708 0"/>'), mass=1.0,
             com="0.1 0 0"),
        joint("j1", "vehicle", "arm", xyz="0.3 0 0.1", rpy="0.2 0 0.4", axis="0 1 0"),
        block))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)  # CoM off the arm's origin
        pin_uvms = UVMS.from_urdf(path)
        kane = KaneUVMS.from_urdf(path)
    np.testing.assert_allclose(pin_uvms.bodies["arm"].added_mass_L,
                               T_FLU_FRD @ Ma @ T_FLU_FRD, rtol=1e-13, atol=1e-13)
    for _ in range(3):
        q = pin_uvms.neutral()
        q[3:7] = rng.normal(size=4)
        q[3:7] /= np.linalg.norm(q[3:7])
        q[7] = rng.uniform(-1, 1)
        v = rng.normal(size=7)
        np.testing.assert_allclose(kane.mass_matrix(q), pin_uvms.mass_matrix(q), rtol=1e-11,
                                   atol=1e-11)
        np.testing.assert_allclose(kane.generalized_forces(q, v, np.zeros(7))["drag"],
                                   -pin_uvms.damping_forces(q, v), rtol=1e-11, atol=1e-11)
