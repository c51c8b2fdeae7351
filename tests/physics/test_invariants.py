"""Physics with closed-form answers, each through the public API (UVMS + simulate)."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from uvms_pin import UVMS, Fluid, HydroOptions
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.sim import simulate

from helpers import box, cylinder, joint, link, robot, single_body_urdf, sphere

RHO, G = 1025.0, 9.8


def neutral_bundled_text() -> str:
    """The bundled URDF with every link neutrally buoyant, buoyancy at its center of mass."""
    root = ET.fromstring(bundled_urdf_path().read_text())
    for elem in root.findall("link"):
        inertial = elem.find("inertial")
        if inertial is None:
            continue
        mass = float(inertial.find("mass").get("value"))
        com = inertial.find("origin").get("xyz")
        hydro = elem.find("hydrodynamics")
        ET.SubElement(hydro, "volume", value=repr(mass / RHO))
        ET.SubElement(hydro, "center_of_buoyancy", xyz=com)
    return ET.tostring(root, encoding="unicode")


def test_energy_is_conserved_in_an_ideal_fluid():
    """Drag off, neutral buoyancy at the center of gravity, no current: 1/2 v^T M v is constant."""
    uvms = UVMS.from_urdf_text(neutral_bundled_text(), hydro=HydroOptions(drag=False))
    q0 = uvms.neutral()
    q0[3:7] = [0.1, 0.2, -0.1, 0.97]
    q0[3:7] /= np.linalg.norm(q0[3:7])
    v0 = np.array([0.4, -0.2, 0.3, 0.3, -0.4, 0.2, 1.5, -1.0, 1.2, 3.0])
    tr = simulate(uvms, q0, v0, 20.0, dt=0.004, output_dt=0.5, joint_limits="ignore")
    np.testing.assert_allclose(tr.potential_energy, tr.potential_energy[0], atol=1e-9)
    drift = np.abs(tr.kinetic_energy - tr.kinetic_energy[0]).max() / tr.kinetic_energy[0]
    assert drift <= 1e-6
    assert np.ptp(tr.v[:, 6:]) > 0.5  # the arm really moved


def test_drag_only_removes_energy():
    uvms = UVMS.from_urdf_text(neutral_bundled_text())
    v0 = np.array([0.8, -0.4, 0.5, 0.6, -0.8, 0.4, 2.0, -1.5, 1.2, 3.0])
    tr = simulate(uvms, uvms.neutral(), v0, 5.0, dt=0.002, output_dt=0.05,
                  joint_limits="ignore")
    energy = tr.energy
    assert np.all(np.diff(energy) <= 1e-9 * energy[0])
    assert energy[-1] < 0.5 * energy[0]


def test_neutral_body_drifts_with_the_current(write_urdf):
    """Released at rest in a current U along x, a neutral box obeys
    (m + m_A) du/dt = -c |u - U| (u - U), c = 1/2 rho C_D A_x, so
    u(t) = U - U / (1 + c U t / (m + m_A)): it ends up drifting with the current."""
    U, m = 0.5, 2.0
    hydro = f'<hydrodynamics><volume value="{m / RHO!r}"/></hydrodynamics>'
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(box("0.4 0.3 0.2"), mass=m, hydro=hydro)),
                          fluid=Fluid(current=(U, 0.0, 0.0)))
    m_A = uvms.bodies["body"].added_mass_L[0, 0]
    c = 0.5 * RHO * 1.05 * 0.3 * 0.2
    tr = simulate(uvms, uvms.neutral(), None, 60.0, dt=0.02, output_dt=2.0,
                  joint_limits="ignore")
    expected = U - U / (1.0 + c * U * tr.t / (m + m_A))
    np.testing.assert_allclose(tr.v[:, 0], expected, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(tr.v[:, 1:], 0.0, atol=1e-12)
    assert U - tr.v[-1, 0] < 0.01 * U


def test_terminal_sinking_velocity_of_a_broadside_cylinder(write_urdf):
    r, L, m = 0.05, 0.5, 6.0
    V = math.pi * r * r * L
    horizontal = '<origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>'
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(cylinder(r, L, horizontal), mass=m)))
    expected = math.sqrt(2 * (m - RHO * V) * G / (RHO * 1.1 * 2 * r * L))
    tr = simulate(uvms, uvms.neutral(), None, 15.0, dt=0.005, output_dt=0.5,
                  joint_limits="ignore")
    assert tr.v[-1, 2] == pytest.approx(-expected, rel=1e-4)
    np.testing.assert_allclose(tr.v[-1, [0, 1, 3, 4, 5]], 0.0, atol=1e-9)


def test_pendulum_period_with_added_inertia(write_urdf):
    """A sphere on a massless rod of length l (``arm``) below a hinge on a (very heavy) base.

    T = 2 pi sqrt((m l^2 + I_G + 1/2 rho V l^2) / ((m - rho V) g l)):
    the sphere's translational added mass rho V / 2 adds inertia, buoyancy reduces
    the restoring moment; added mass has no weight.
    """
    r, arm, m = 0.05, 0.4, 2.0
    V = 4 / 3 * math.pi * r**3
    M_base = 1e9
    base_hydro = f'<hydrodynamics><volume value="{M_base / RHO!r}"/></hydrodynamics>'
    text = robot(
        link("base", box("1 1 1") + base_hydro, mass=M_base),
        link("bob", sphere(r, f'<origin xyz="0 0 {-arm}"/>'), mass=m, com=f"0 0 {-arm}"),
        joint("hinge", "base", "bob", axis="0 1 0", limits="-1 1"),
    )
    uvms = UVMS.from_urdf(write_urdf(text), hydro=HydroOptions(drag=False))
    # the helper gives each link a 0.01 kg m^2 inertia about its center of mass
    I_hinge = m * arm * arm + 0.01 + 0.5 * RHO * V * arm * arm
    expected = 2 * math.pi * math.sqrt(I_hinge / ((m - RHO * V) * G * arm))
    q0 = uvms.neutral()
    q0[7] = 0.01
    tr = simulate(uvms, q0, None, 3.2 * expected, dt=expected / 400, output_dt=expected / 400,
                  joint_limits="ignore")
    angle = tr.q[:, 7]
    # upward zero crossings, interpolated
    idx = np.flatnonzero((angle[:-1] < 0) & (angle[1:] >= 0))
    crossings = tr.t[idx] - angle[idx] * (tr.t[idx + 1] - tr.t[idx]) / (angle[idx + 1] - angle[idx])
    period = np.diff(crossings).mean()
    assert period == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("alpha_deg", [10.0, 30.0, 60.0])
def test_munk_moment_on_a_cuboid_at_an_angle_of_attack(write_urdf, alpha_deg):
    """Ideal fluid: yaw moment -(m22 - m11) U^2 sin(a) cos(a), turning the body broadside."""
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(box("1.2 0.3 0.3"))),
                          hydro=HydroOptions(drag=False, buoyancy=False, gravity=False))
    M_A = uvms.bodies["body"].added_mass_L
    m11, m22 = M_A[0, 0], M_A[1, 1]
    U, alpha = 1.5, math.radians(alpha_deg)
    v = [U * math.cos(alpha), U * math.sin(alpha), 0, 0, 0, 0]
    W = uvms.body_wrenches(uvms.neutral(), v)["added_mass"][0]
    expected = -(m22 - m11) * U * U * math.sin(alpha) * math.cos(alpha)
    assert W[5] == pytest.approx(expected, rel=1e-12)
    assert expected < 0  # destabilizing: away from the velocity direction
    np.testing.assert_allclose(W[:5], 0.0, atol=1e-12)
