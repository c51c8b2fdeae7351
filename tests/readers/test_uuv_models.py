"""UUV Simulator's model types and its 36-number quadratic damping, against its formulas.

Hand values follow uuvsimulator/uuv_simulator at commit bfb40cb1,
uuv_gazebo_plugins/uuv_gazebo_plugins/src/HydrodynamicModel.cc: HMSphere (lines 731-749),
HMCylinder (822-924), HMSpheroid (998-1032), HMBox (1081-1104), all at the density
1028 kg/m^3 that BuoyantObject.cc:31 sets before the plugin's <fluid_density>
(UnderwaterObjectPlugin.cc:139-142); the damping uses the diagonal of DNonLin only
(479-485). A model's matrices are FRD, positive added mass, Fossen-sign damping; this
project's are FLU (``T X T``), damping positive = dissipative.
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_urdf_text, read_hydro_parameters
from uvms_pin.readers.uuv_block import T_FLU_FRD
from uvms_pin.readers.uuv_models import uuv_cylinder_drag_coefficients

from helpers import box, cylinder, joint, link, robot

RHO_UUV = 1028.0


def block(body: str, name: str = "body", density: str = "") -> str:
    return ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
            f'{density}<link name="{name}">{body}</link></plugin></gazebo>')


def model(kind: str, body: str = "") -> str:
    return f"<hydrodynamic_model><type>{kind}</type>{body}</hydrodynamic_model>"


def load(text: str, **kwargs) -> UVMS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        return UVMS.from_urdf_text(text, **kwargs)


def override(text: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        return read_hydro_parameters(parse_urdf_text(text)).links["body"]


# ---------------------------------------------------------------- sphere
def test_sphere_by_hand():
    entry = override(robot(link("body", box()), block(model("sphere", "<radius>0.2</radius>"))))
    added = 2.0 / 3.0 * RHO_UUV * math.pi * 0.2**3          # HM:738-739, 746
    assert added == pytest.approx(17.2243053, rel=1e-8)
    drag = 0.5 * RHO_UUV * 0.5 * math.pi * 0.2**2           # HM:741, 748 (negated)
    assert drag == pytest.approx(32.2955725, rel=1e-8)
    np.testing.assert_allclose(entry.override.added_mass, np.diag([added] * 3 + [0.0] * 3),
                               rtol=1e-15, atol=0)
    np.testing.assert_allclose(entry.override.quadratic_damping, np.diag([drag] * 3 + [0.0] * 3),
                               rtol=1e-15, atol=0)
    np.testing.assert_array_equal(entry.override.linear_damping, np.zeros((6, 6)))
    assert entry.parameter_sources(has_shapes=True)["added_mass"] == "UUV block"


def test_sphere_coefficients_keep_1028_whatever_the_blocks_density():
    text = robot(link("body", box()), block(model("sphere", "<radius>0.2</radius>"),
                                            density="<fluid_density>1000</fluid_density>"))
    with pytest.warns(HydroModelWarning, match=r"use 1028 kg/m\^3, not the block's "
                                               r"<fluid_density> 1000.*139-142"):
        params = read_hydro_parameters(parse_urdf_text(text))
    assert params.links["body"].override.added_mass[0, 0] == pytest.approx(17.2243053, rel=1e-8)
    assert params.fluid.rho == 1000.0  # the buoyancy's density is the block's
    user = load(text, fluid=Fluid(rho=997.0))  # nor does the user's density change them
    assert user.bodies["body"].added_mass_L[1, 1] == pytest.approx(17.2243053, rel=1e-8)


def test_sphere_without_radius_takes_the_smallest_box_side_as_uuv_does():
    box_sizes = "<box><width>0.5</width><length>0.3</length><height>0.4</height></box>"
    text = robot(link("body", box()), block(box_sizes + model("sphere")))
    with pytest.warns(HydroModelWarning, match=r"radius 0.3 m is the smallest side of <box>"):
        params = read_hydro_parameters(parse_urdf_text(text))
    added = 2.0 / 3.0 * RHO_UUV * math.pi * 0.3**3
    assert params.links["body"].override.added_mass[2, 2] == pytest.approx(added, rel=1e-15)
    assert "sizes a sphere/cylinder/spheroid model lacks" in params.links["body"].hints["box"]


def test_scalings_and_offsets_apply_to_the_model_values():
    body = ("<radius>0.2</radius><scaling_added_mass>2</scaling_added_mass>"
            "<offset_added_mass>1</offset_added_mass><scaling_damping>3</scaling_damping>"
            "<offset_nonlin_damping>-1</offset_nonlin_damping>")
    entry = override(robot(link("body", box()), block(model("sphere", body))))
    added = 2.0 / 3.0 * RHO_UUV * math.pi * 0.2**3
    drag = -0.5 * RHO_UUV * 0.5 * math.pi * 0.2**2  # Fossen sign
    # M_A = s (Ma + o I) (HM:490-494); Q = -s (DNonLin + o_q) (HM:482-486)
    np.testing.assert_allclose(np.diag(entry.override.added_mass),
                               2.0 * (np.array([added] * 3 + [0.0] * 3) + 1.0), rtol=1e-15)
    np.testing.assert_allclose(np.diag(entry.override.quadratic_damping),
                               -3.0 * (np.array([drag] * 3 + [0.0] * 3) - 1.0), rtol=1e-15)


def test_a_model_type_keeps_the_fossen_entries_it_does_not_overwrite():
    added = " ".join("0.5" if i in (21, 28, 35) else ("0.1" if i in (4, 24) else "0")
                     for i in range(36))  # rotational terms and an x-pitch coupling
    entry = override(robot(link("body", box()), block(model(
        "sphere", f"<radius>0.2</radius><added_mass>{added}</added_mass>"
                  "<linear_damping>-1 -2 -3 -4 -5 -6</linear_damping>"))))
    M_A = entry.override.added_mass
    np.testing.assert_allclose(np.diag(M_A)[3:], 0.5)
    assert M_A[0, 0] == pytest.approx(2.0 / 3.0 * RHO_UUV * math.pi * 0.008, rel=1e-15)
    assert M_A[0, 4] == -0.1  # x-pitch: T flips it (HM:333, then T X T)
    np.testing.assert_array_equal(np.diag(entry.override.linear_damping), [1, 2, 3, 4, 5, 6])


# ---------------------------------------------------------------- cylinder
@pytest.mark.parametrize("ratio, expected", [
    (0.5, (0.91, 0.63)), (1.0, (0.91, 0.63)), (1.5, (0.85, 0.68)), (2.0, (0.85, 0.68)),
    (3.0, (0.87, 0.74)), (4.0, (0.87, 0.74)), (5.0, (0.99, 0.74)), (6.0, (0.99, 0.82)),
    (7.0, (0.99, 0.82)), (8.0, (None, 0.82)), (20.0, (None, 0.98)), (50.0, (None, 0.98))])
def test_cylinder_drag_coefficient_table(ratio, expected):
    assert uuv_cylinder_drag_coefficients(ratio) == expected  # HM:829-840


@pytest.mark.parametrize("axis, along", [("i", 0), ("j", 1), ("k", 2)])
def test_cylinder_by_hand(axis, along):
    r, L = 0.05, 0.4  # L / (2 r) = 4: cd_circ 0.87, cd_length 0.74
    entry = override(robot(link("body", box()), block(model(
        "cylinder", f"<axis>{axis}</axis><radius>{r}</radius><length>{L}</length>"))))
    area = math.pi * r**2
    expected_added = np.full(6, RHO_UUV * area * L)              # HM:867-868
    expected_added[along] = RHO_UUV * area                       # HM:871 (as UUV writes it)
    expected_added[3:] = RHO_UUV * area * L**3 / 12.0            # HM:876-877
    expected_added[3 + along] = 0.0
    expected_drag = np.zeros(6)
    expected_drag[:3] = 0.5 * 0.74 * r * L * RHO_UUV             # HM:883-884
    expected_drag[along] = 0.5 * 0.87 * area * RHO_UUV           # HM:881-882
    assert expected_added[along] == pytest.approx(8.0738931, rel=1e-7)
    np.testing.assert_allclose(entry.override.added_mass, np.diag(expected_added), rtol=1e-15)
    np.testing.assert_allclose(entry.override.quadratic_damping, np.diag(expected_drag),
                               rtol=1e-15)


def test_cylinder_with_all_its_elements_no_longer_blames_axis():
    """The Oberon7 form: <axis>, <radius>, <length> were refused as unknown elements."""
    text = robot(link("body", cylinder(0.06, 0.3)), block(
        "<volume>0.0034</volume>" + model(
            "cylinder", "<axis>k</axis><radius>0.06</radius><length>0.3</length>")))
    with pytest.warns(HydroModelWarning, match=r"axial added mass rho pi r\^2"):
        uvms = UVMS.from_urdf_text(text)
    assert uvms.bodies["body"].volume == 0.0034
    assert uvms.bodies["body"].added_mass_L[2, 2] == pytest.approx(
        RHO_UUV * math.pi * 0.06**2, rel=1e-15)


def test_cylinder_sizes_and_axis_from_the_box():
    sizes = "<box><width>0.1</width><length>0.6</length><height>0.1</height></box>"
    text = robot(link("body", box()), block(sizes + model("cylinder")))
    with pytest.warns(HydroModelWarning) as caught:
        entry = read_hydro_parameters(parse_urdf_text(text)).links["body"]
    assert any(re.search(r"radius 0.1 m \(the smallest side of <box>\), length 0.6 m .* axis j",
                         str(w.message)) for w in caught)
    # radius 0.1, length 0.6: ratio 3 -> cd_circ 0.87, cd_length 0.74; axis along y
    assert entry.override.added_mass[1, 1] == pytest.approx(RHO_UUV * math.pi * 0.01, rel=1e-15)
    assert entry.override.quadratic_damping[0, 0] == pytest.approx(
        0.5 * 0.74 * 0.1 * 0.6 * RHO_UUV, rel=1e-15)


# ---------------------------------------------------------------- spheroid
def test_spheroid_by_hand():
    b, a, m = 0.3, 0.4, 10.0
    text = robot(link("body", box(), mass=m), block(model(
        "spheroid", f"<radius>{b}</radius><length>{a}</length>")))
    with pytest.warns(HydroModelWarning, match=r"spheroid model 'STILL IN DEVELOPMENT, DON'T "
                                               r"USE IT' \(HydrodynamicModel.cc:947\)"):
        entry = read_hydro_parameters(parse_urdf_text(text)).links["body"]
    e = math.sqrt(1.0 - (b / a) ** 2)                          # HM:999-1000
    ln = math.log((1 + e) / (1 - e))                           # HM:1004
    alpha = 2 * (1 - e * e) / e**3 * (0.5 * ln - e)            # HM:1005-1007
    beta = 1 / e**2 - (1 - e * e / (2 * e**3)) * ln            # HM:1009-1010
    rot = (-0.2 * m * (b * b - a * a) ** 2 * (alpha - beta)
           / (2 * (b * b - a * a) - (b * b + a * a) * (alpha - beta)))  # HM:1027-1030
    expected = [m * alpha / (2 - alpha), m * beta / (2 - beta), m * beta / (2 - beta), 0.0,
                rot, rot]
    np.testing.assert_allclose(expected, [3.5195580, 185.05138, 185.05138, 0, 0.0660756,
                                          0.0660756], rtol=1e-6)
    np.testing.assert_allclose(entry.override.added_mass, np.diag(expected), rtol=1e-14)


def test_spheroid_takes_the_mass_of_the_merged_link():
    """GetInertial()->Mass() is the mass of the link Gazebo makes: a fixed battery adds to it."""
    spheroid = model("spheroid", "<radius>0.3</radius><length>0.4</length>")
    alone = robot(link("body", box(), mass=15.0), block(spheroid))
    merged = robot(link("body", box(), mass=10.0), link("battery", mass=5.0),
                   joint("fix", "body", "battery", kind="fixed"), block(spheroid))
    with pytest.warns(HydroModelWarning, match="STILL IN DEVELOPMENT"):
        expected = read_hydro_parameters(parse_urdf_text(alone)).links["body"]
        entry = read_hydro_parameters(parse_urdf_text(merged)).links["body"]
    np.testing.assert_array_equal(entry.override.added_mass, expected.override.added_mass)


def test_spheroid_without_mass_is_refused():
    text = robot('<link name="body"/>', block(model(
        "spheroid", "<radius>0.3</radius><length>0.4</length>")))
    with pytest.raises(HydroModelError, match=r"<link name='body'>.*the spheroid model needs "
                                              r"the body's mass .*got 0 kg") as info:
        read_hydro_parameters(parse_urdf_text(text))
    assert "\n" not in str(info.value)


def test_spheroid_formulas_giving_a_negative_added_mass_are_refused():
    text = robot(link("body", box(), mass=10.0), block(model(
        "spheroid", "<radius>0.45</radius><length>0.5</length>")))
    with pytest.raises(HydroModelError, match=r"give Ma\(1, 1\) = -15.8814 .* not a positive "
                                              r"added mass; use <type>fossen</type>"):
        load(text)


# ---------------------------------------------------------------- box
def test_box_model_is_its_fossen_matrices_and_its_drag_is_reported():
    body = ("<length>1</length><width>0.5</width><height>0.3</height><cd>0.9</cd>"
            "<linear_damping>-1 -1 -1 -1 -1 -1</linear_damping>")
    text = robot(link("body", box()), block(model("box", body)))
    with pytest.warns(HydroModelWarning, match=r"box model 'STILL IN DEVELOPMENT.*:1055"):
        entry = read_hydro_parameters(parse_urdf_text(text)).links["body"]
    np.testing.assert_array_equal(entry.override.quadratic_damping, np.zeros((6, 6)))
    np.testing.assert_array_equal(entry.override.linear_damping, np.eye(6))
    assert entry.override.added_mass is None  # the shapes' added mass stays
    assert "cd 0.9" in entry.hints["box model"] and "never applies" in entry.hints["box model"]


# ---------------------------------------------------------------- refused
BAD = {
    "cylinder unknown child": (model("cylinder", "<radius>0.05</radius><length>0.3</length>"
                                                 "<axis>i</axis><diameter>1</diameter>"),
                               r"unknown element <diameter>; this block reads \[.*'axis'"),
    "fossen with radius": (model("fossen", "<radius>0.05</radius>"),
                           r"unknown element <radius>"),
    "cylinder no radius": (model("cylinder", "<length>0.3</length><axis>i</axis>"),
                           r"<type>cylinder</type>: <radius> is missing and the link has no "
                           r"<box>.*give <radius>"),
    "cylinder no axis": (model("cylinder", "<radius>0.05</radius><length>0.3</length>"),
                         r"<axis> is missing and the link has no <box>"),
    "cylinder bad axis": (model("cylinder", "<radius>0.05</radius><length>0.3</length>"
                                            "<axis>x</axis>"), r"<axis> must be i, j or k"),
    "cylinder too slender": (model("cylinder", "<radius>0.01</radius><length>0.3</length>"
                                               "<axis>i</axis>"),
                             r"length / \(2 radius\) = 15 is above 7.*uninitialized"),
    "spheroid too round": (model("spheroid", "<radius>0.5</radius><length>0.5</length>"),
                           r"radius 0.5 m must be below its length 0.5 m"),
    "box no height": (model("box", "<length>1</length><width>1</width>"),
                      r"<height> of the box is missing"),
    "negative radius": (model("sphere", "<radius>-1</radius>"), r"<radius> must be >= 0"),
    "huge sphere": (model("sphere", "<radius>1e120</radius>"),
                    r"<radius> 1e\+120 m exceeds the limit of 1e\+06 m"),
    "huge cylinder": (model("cylinder", "<radius>1e200</radius><length>1e200</length>"
                                        "<axis>i</axis>"), r"<radius> 1e\+200 m exceeds"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_refused(case):
    body, message = BAD[case]
    with pytest.raises(HydroModelError, match=message) as info:
        load(robot(link("body", box()), block(body)))
    assert "\n" not in str(info.value) and "<link name='body'>" in str(info.value)


# ---------------------------------------------------------------- 36-number quadratic damping
LAUV_LIKE_QUADRATIC = np.array([
    [-2.4, 0, 0, 0, 0, 0],
    [0, -80, 0, 0, 0, 0.3],
    [0, 0, -80, 0, -0.3, 0],
    [0, 0, 0, -0.0006, 0, 0],
    [0, 0, 1.5, 0, -9.1, 0],
    [0, -1.5, 0, 0, 0, -9.1]])


def quadratic_block(name: str = "body") -> str:
    numbers = " ".join(f"{x:g}" for x in LAUV_LIKE_QUADRATIC.ravel())
    return block(model("fossen", f"<quadratic_damping>{numbers}</quadratic_damping>"),
                 name=name)


def uuv_damping_force(q_frd: np.ndarray, nu_flu: np.ndarray) -> np.ndarray:
    """UUV Simulator's damping force from its formulas (HM:389-391, 406, 479-485), FLU."""
    nu = T_FLU_FRD @ nu_flu
    D = -np.diag(np.diag(q_frd) * np.abs(nu))
    return T_FLU_FRD @ (-D @ nu)


def test_full_quadratic_damping_uses_the_diagonal_and_names_the_off_diagonals():
    text = robot(link("body", box()), quadratic_block())
    with pytest.warns(HydroModelWarning) as caught:
        entry = read_hydro_parameters(parse_urdf_text(text)).links["body"]
    messages = [str(w.message) for w in caught]
    assert len(messages) == 1
    assert re.search(r"link\(s\) \['body'\]: <quadratic_damping> has 4 non-zero off-diagonal "
                     r"entries \(the largest, row 4, column 2: 1.5\).*<hydrodynamics>.*"
                     r"quadratic_damping value=", messages[0])
    np.testing.assert_array_equal(entry.override.quadratic_damping,
                                  np.diag(-np.diag(LAUV_LIKE_QUADRATIC)) + 0.0)
    assert "4 off-diagonal" in entry.hints["quadratic_damping off-diagonal"]


def test_full_quadratic_damping_both_paths_agree_with_uuv(write_urdf, rng):
    path = write_urdf(robot(
        link("vehicle", box("0.6 0.4 0.3"), mass=20.0),
        link("body", cylinder(0.04, 0.3, '<origin rpy="0 1.5708 0"/>'), mass=1.0),
        joint("j1", "vehicle", "body", xyz="0.3 0 0.1", rpy="0.2 0 0.4", axis="0 1 0"),
        quadratic_block()))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        pin_uvms = UVMS.from_urdf(path)
        kane = KaneUVMS.from_urdf(path)
    for _ in range(3):
        q = pin_uvms.neutral()
        q[3:7] = rng.normal(size=4)
        q[3:7] /= np.linalg.norm(q[3:7])
        q[7] = rng.uniform(-1, 1)
        v = rng.normal(size=7)
        drag = -pin_uvms.damping_forces(q, v)
        np.testing.assert_allclose(kane.generalized_forces(q, v, np.zeros(7))["drag"], drag,
                                   rtol=1e-11, atol=1e-11)
    # the arm link alone, at rest: its damping wrench is UUV Simulator's diagonal law
    single = load(robot(link("body", box(), mass=1.0), quadratic_block()))
    for _ in range(3):
        nu = rng.normal(size=6)
        np.testing.assert_allclose(single.damping_forces(single.neutral(), nu),
                                   -uuv_damping_force(LAUV_LIKE_QUADRATIC, nu), rtol=1e-13,
                                   atol=1e-12)


def test_the_full_matrix_applies_when_given_in_hydrodynamics_as_the_warning_says(rng):
    Q_flu = -(T_FLU_FRD @ LAUV_LIKE_QUADRATIC @ T_FLU_FRD)
    numbers = " ".join(f"{x:g}" for x in Q_flu.ravel())
    full = load(robot(link("body", box() + f'<hydrodynamics><quadratic_damping value="{numbers}"'
                                           "/></hydrodynamics>", mass=1.0)))
    diagonal = load(robot(link("body", box(), mass=1.0), quadratic_block()))
    nu = rng.normal(size=6)
    f_full = full.damping_forces(full.neutral(), nu)
    np.testing.assert_allclose(f_full, (Q_flu * np.abs(nu)[None, :]) @ nu, rtol=1e-13)
    assert not np.allclose(f_full, diagonal.damping_forces(diagonal.neutral(), nu))
