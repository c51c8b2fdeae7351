"""The damping law and lumped loads through the whole system: URDF, reference, kernel, Kane."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, Fluid, HydroOptions
from uvms_pin.errors import HydroModelError
from uvms_pin.kane import KaneUVMS

import models
from conftest import TEST_URDFS
from helpers import box, cylinder, joint, link, random_state, robot, single_body_urdf

CURRENT = Fluid(current=(0.4, -0.3, 0.2))
D_L = [4.03, 6.22, 5.18, 0.07, 0.07, 0.07]
D_Q = [18.18, 21.66, 36.99, 1.55, 1.55, 1.55]


def damping_block(**children: str) -> str:
    inner = "".join(f'<{tag} value="{value}"/>' for tag, value in children.items())
    return f"<hydrodynamics>{inner}</hydrodynamics>"


FULL_D_L = np.diag(D_L) + np.array([[0, 0.3, 0, 0, 0, 0.1], [0.3, 0, 0, 0, 0, 0],
                                     [0, 0, 0, 0, 0.2, 0], [0, 0, 0, 0, 0, 0],
                                     [0, 0, 0.2, 0, 0, 0], [0.1, 0, 0, 0, 0, 0]]) / 10
FULL_D_Q = np.diag(D_Q) + np.array([[0, 1.0, 0, 0, 0, 0], [-1.0, 0, 0, 0, 0, 0],
                                     [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0],
                                     [0, 0, 0, 0, 0, 0.1], [0, 0, 0, 0, 0, 0]])


@pytest.mark.parametrize(("linear", "quadratic"), [(np.diag(D_L), np.diag(D_Q)),
                                                   (FULL_D_L, FULL_D_Q)],
                         ids=["diagonal", "full"])
def test_single_body_drag_is_minus_d_nu_r_by_hand(linear, quadratic):
    """One box, no strips (the law replaces them): Q_drag = -(D_L nu_r + Q |nu_r| nu_r)."""
    def numbers(m):
        diag = np.diag(np.diag(m))
        return " ".join(map(repr, (np.diag(m) if np.array_equal(m, diag) else m.ravel()).tolist()))
    text = single_body_urdf(box(), hydro=damping_block(linear_damping=numbers(linear),
                                                       quadratic_damping=numbers(quadratic)))
    uvms = UVMS.from_urdf_text(text, fluid=CURRENT)
    q = uvms.neutral()
    q[3:7] = [0.0, 0.0, np.sin(0.25), np.cos(0.25)]  # yaw 0.5 rad
    v = np.array([0.5, -0.2, 0.1, 0.3, -1.0, 2.0])
    yaw = 0.5
    R = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    nu_r = v - np.concatenate([R.T @ np.array(CURRENT.current), np.zeros(3)])
    expected = -(linear @ nu_r + quadratic @ (np.abs(nu_r) * nu_r))
    forces = uvms.hydro_generalized_forces(q, v, np.zeros(6))
    np.testing.assert_allclose(forces["drag"], expected, rtol=1e-13)
    np.testing.assert_allclose(uvms.damping_forces(q, v), -expected, rtol=1e-13)
    # HydroOptions(drag=False) switches the law off with the strips
    off = UVMS.from_urdf_text(text, fluid=CURRENT, hydro=HydroOptions(drag=False))
    np.testing.assert_array_equal(off.hydro_generalized_forces(q, v, np.zeros(6))["drag"], 0.0)


FORWARD_SPEED_URDF = robot(
    link("hull", box("0.6 0.4 0.3") + damping_block(
        linear_damping=" ".join(map(str, D_L)),
        linear_damping_forward_speed="0 1.2 0.4 0 0.05 -0.03",
        quadratic_damping=" ".join(map(str, D_Q))), mass=20.0, com="0 0 -0.02"),
    link("arm", cylinder(0.04, 0.3, '<origin xyz="0.15 0 0" rpy="0 1.5707963 0"/>')
         + '<hydrodynamics><drag coefficient="1.0"/><linear_damping_forward_speed value="'
         + " ".join(f"{0.1 * ((i * 7) % 5 - 2):g}" for i in range(36)) + '"/></hydrodynamics>',
         mass=1.0, com="0.15 0 0"),
    joint("j", "hull", "arm", xyz="0.3 0 0", axis="0 1 0"),
)


def test_forward_speed_term_kernel_reference_and_kane_agree(rng, write_urdf):
    path = write_urdf(FORWARD_SPEED_URDF)
    uvms = UVMS.from_urdf(path, fluid=CURRENT)
    kane = KaneUVMS.from_urdf(path, fluid=CURRENT)
    arm = uvms.bodies["arm"].hydro
    assert arm.has_damping_law and len(arm.strips) > 0  # explicit C_D keeps the strips
    for _ in range(5):
        q, v, a = random_state(uvms, rng, speed=2.0)
        _, h_ref, forces_ref = uvms.reference_terms(q, v, a)
        forces = uvms.hydro_generalized_forces(q, v, a)
        np.testing.assert_allclose(forces["drag"], forces_ref["drag"], rtol=1e-12,
                                   atol=1e-12 * np.abs(forces_ref["drag"]).max())
        np.testing.assert_allclose(uvms.nonlinear_effects(q, v), h_ref, rtol=1e-12,
                                   atol=1e-11 * np.abs(h_ref).max())
        kane_drag = kane.generalized_forces(q, v, a)["drag"]
        np.testing.assert_allclose(kane_drag, forces["drag"], rtol=1e-9,
                                   atol=1e-9 * np.abs(kane_drag).max())


def test_forward_speed_term_hand_value_and_sign():
    """UUV Simulator's D = -DLin - u DLinForwardSpeed: the term scales with the signed u_r."""
    text = single_body_urdf(box(), hydro=damping_block(
        linear_damping_forward_speed="0 2.0 0 0 0 0"))
    uvms = UVMS.from_urdf_text(text)
    q = uvms.neutral()
    for u in (0.8, -0.8):
        v = np.array([u, 0.3, 0.0, 0.0, 0.0, 0.0])
        drag = uvms.hydro_generalized_forces(q, v, np.zeros(6))["drag"]
        np.testing.assert_allclose(drag, [0, -u * 2.0 * 0.3, 0, 0, 0, 0], rtol=1e-14, atol=0)


@pytest.mark.parametrize(
    ("hydro", "message"),
    [
        ('<linear_damping value="1 2 3"/>', r"needs 6 \(diagonal\) or 36"),
        ('<linear_damping value="1 2 3 4 5 x"/>', "must be numeric"),
        ('<linear_damping value="-1 2 3 4 5 6"/>', "dissipative"),
        ('<linear_damping>1 2 3 4 5 6</linear_damping>', "value="),
        ('<linear_damping value="1 2 3 4 5 6" frame="ned"/>', "unknown attribute"),
        ('<quadratic_damping value="1 1 1 1 1 -1"/>', "diagonal must be >= 0"),
        ('<quadratic_damping value="1 1 1 1 1 1"/><quadratic_damping value="1 1 1 1 1 1"/>',
         "given 2 times"),
        ('<lumped mass="1"/>', "non-empty name"),
        ('<lumped name="a" mass="-1"/>', "mass must be finite and >= 0"),
        ('<lumped name="a" mass="1" xyz="0 0"/>', "needs 3 numbers"),
        ('<lumped name="a" mass="1" density="3"/>', "unknown attribute"),
        ('<lumped name="a"/>', "both 0"),
        ('<lumped name="a" mass="1">2.0</lumped>', "attributes only"),
        ('<quadratic_damping value="1 1 1 1 1 1"><x/></quadratic_damping>', "child elements"),
        ('<lumped name="a" mass="1"/><lumped name="a" volume="0.1"/>', "used twice"),
    ],
)
def test_bad_damping_and_lumped_elements_name_file_link_and_value(hydro, message):
    text = single_body_urdf(box(), hydro=f"<hydrodynamics>{hydro}</hydrodynamics>")
    with pytest.raises(HydroModelError, match=message) as info:
        UVMS.from_urdf_text(text)
    assert "link 'body'" in str(info.value)


# ------------------------------------------------------------------ lumped loads
def _lumped_pair() -> tuple[str, str]:
    """The same two-link model with lumped loads, and with them merged by hand."""
    loads = ('<hydrodynamics><lumped name="lead" mass="2.0" xyz="0.1 0 -0.1"/>'
             '<lumped name="foam" mass="0.5" volume="0.003" xyz="-0.1 0.05 0.12"/>'
             "</hydrodynamics>")
    base_inertia = np.diag([0.3, 0.5, 0.6])
    parts = [(5.0, np.array([0.0, 0.0, -0.02]), base_inertia),
             (2.0, np.array([0.1, 0.0, -0.1]), np.zeros((3, 3))),
             (0.5, np.array([-0.1, 0.05, 0.12]), np.zeros((3, 3)))]
    m = float(sum(p[0] for p in parts))
    c = sum(p[0] * p[1] for p in parts) / m
    inertia = sum(i_c + mi * ((ri - c) @ (ri - c) * np.eye(3) - np.outer(ri - c, ri - c))
                  for mi, ri, i_c in parts)
    V_box = 0.4 * 0.3 * 0.2
    V = V_box + 0.003
    cob = 0.003 * np.array([-0.1, 0.05, 0.12]) / V  # the box's centroid is the origin
    common = (cylinder(0.03, 0.2, '<origin xyz="0.1 0 0" rpy="0 1.5707963 0"/>'),
              joint("j", "hull", "arm", xyz="0.25 0 0", axis="0 0 1"))

    def hull(inertial: str, hydro: str) -> str:
        return f'<link name="hull">{inertial}{box()}{hydro}</link>'

    lumped = robot(
        hull('<inertial><origin xyz="0 0 -0.02"/><mass value="5.0"/><inertia ixx="0.3" ixy="0" '
             'ixz="0" iyy="0.5" iyz="0" izz="0.6"/></inertial>', loads),
        link("arm", common[0], mass=0.7, com="0.1 0 0"), common[1])
    fmt = " ".join(repr(float(x)) for x in c)
    merged = robot(
        hull(f'<inertial><origin xyz="{fmt}"/><mass value="{m!r}"/><inertia '
             + " ".join(f'{k}="{float(inertia[i, j])!r}"' for k, (i, j) in (
                 ("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)), ("iyy", (1, 1)),
                 ("iyz", (1, 2)), ("izz", (2, 2))))
             + "/></inertial>",
             f'<hydrodynamics><volume value="{float(V)!r}"/><center_of_buoyancy xyz="'
             + " ".join(repr(float(x)) for x in cob) + '"/></hydrodynamics>'),
        link("arm", common[0], mass=0.7, com="0.1 0 0"), common[1])
    return lumped, merged


def test_lumped_loads_equal_the_link_merged_by_hand(rng, write_urdf):
    lumped_text, merged_text = _lumped_pair()
    paths = write_urdf(lumped_text, "lumped.urdf"), write_urdf(merged_text, "merged.urdf")
    for cls in (UVMS, KaneUVMS):
        lumped, merged = (cls.from_urdf(p, fluid=CURRENT) for p in paths)
        for _ in range(3):
            q, v, a = random_state(lumped, rng, speed=1.5)
            np.testing.assert_allclose(lumped.mass_matrix(q), merged.mass_matrix(q),
                                       rtol=1e-12, atol=1e-12)
            h = merged.nonlinear_effects(q, v)
            np.testing.assert_allclose(lumped.nonlinear_effects(q, v), h, rtol=1e-11,
                                       atol=1e-11 * np.abs(h).max())


def test_lumped_loads_have_no_drag_and_no_added_mass_and_show_in_the_table():
    lumped_text, merged_text = _lumped_pair()
    lumped = UVMS.from_urdf_text(lumped_text)
    merged = UVMS.from_urdf_text(merged_text)
    a, b = lumped.bodies["hull"], merged.bodies["hull"]
    assert a.mass == pytest.approx(7.5) and a.volume == pytest.approx(b.volume, rel=1e-15)
    np.testing.assert_array_equal(a.added_mass_L, b.added_mass_L)
    assert len(a.hydro.segments) == len(b.hydro.segments)
    assert lumped.total_mass == pytest.approx(8.2, rel=1e-15)
    assert [load.name for load in a.hydro.lumped] == ["lead", "foam"]


def test_damped_test_model_sees_its_fixed_lumped_link():
    """damped.urdf's 'dvl' link (fixed, lumped load only) adds 0.3 kg and 0.4 l."""
    uvms = models.uvms("damped")
    assert uvms.bodies["dvl"].mass == 0.3 and uvms.bodies["dvl"].volume == 0.0004
    assert uvms.total_mass == pytest.approx(11.5 + 0.85 + 0.9 + 0.6 + 0.4 + 0.3, rel=1e-14)
    data = uvms.model.createData()
    assert pin.computeTotalMass(uvms.model, data) == pytest.approx(uvms.total_mass, rel=1e-14)


def test_generalized_damping_jacobian_against_finite_differences(rng):
    """d(damping_forces)/dv = sum_i J_i^T (-dW_i/dnu_r) J_i for a law-only model (no strips)."""
    from hydrodynamics import damping_wrench_jacobian

    text = robot(
        link("hull", box() + damping_block(linear_damping=" ".join(map(str, D_L)),
                                           quadratic_damping=" ".join(map(str, D_Q)),
                                           linear_damping_forward_speed="0 1.2 0.4 0 0.05 0"),
             mass=20.0),
        link("arm", cylinder(0.04, 0.3) + damping_block(quadratic_damping="2 3 3 0.1 0.2 0.2"),
             mass=1.0),
        joint("j", "hull", "arm", xyz="0.3 0 0", axis="0 1 0"),
    )
    uvms = UVMS.from_urdf_text(text, fluid=CURRENT)
    for _ in range(3):
        q, v, _ = random_state(uvms, rng, speed=1.5)
        kin = uvms.body_kinematics(q, v)
        analytic = np.zeros((uvms.nv, uvms.nv))
        for i, row in enumerate(uvms.bodies):
            R = kin.R_WL[i]
            nu_r = kin.nu_L[i] - np.concatenate([R.T @ np.array(CURRENT.current), np.zeros(3)])
            jac = damping_wrench_jacobian(row.hydro.linear_damping_L, row.hydro.quadratic_damping_L,
                                          row.hydro.forward_speed_damping_L, nu_r)
            analytic -= kin.J_L[i].T @ jac @ kin.J_L[i]
        eps = 1e-6
        fd = np.empty_like(analytic)
        for k in range(uvms.nv):
            dv = np.zeros(uvms.nv)
            dv[k] = eps
            fd[:, k] = (uvms.damping_forces(q, v + dv) - uvms.damping_forces(q, v - dv)) / (2 * eps)
        # the law is quadratic in v: central differences are exact up to round-off / eps
        np.testing.assert_allclose(fd, analytic, rtol=0, atol=1e-7 * (1 + np.abs(analytic).max()))


@pytest.mark.cli
def test_uvms_info_shows_the_lumped_masses(capsys):
    from uvms_pin.cli import main

    assert main(["info", str(TEST_URDFS["damped"])]) == 0
    out = capsys.readouterr().out
    vehicle = next(line for line in out.splitlines() if line.strip().startswith("vehicle"))
    assert "12.35" in vehicle  # 11.5 kg + 0.8 kg ballast + 0.05 kg foam
    assert "dvl" in out
