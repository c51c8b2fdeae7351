"""One vehicle, two conventions: BlueROV2 in Fossen's NED/FRD with SNAME coefficients
(integrated here by Fossen's equations, independently of the library) and the same
vehicle loaded from a URDF, once converted through hydrodynamics.conventions and once
written by hand in this project's ENU/FLU frames, move the same way for 2 s."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydrodynamics import conventions as cv
from uvms_pin import UVMS, Fluid

RHO, G = 1025.0, 9.81
MASS, VOLUME = 11.5, 0.0115  # slightly positively buoyant
# BlueROV2 (issue 14; Wu 2018): SNAME derivatives in FRD axes, with cross terms added so
# that the change of frame matters (X_qdot, K_vdot, X_w change sign in FLU, Y_rdot does not)
ADDED_SNAME = {"X_udot": -5.5, "Y_vdot": -12.7, "Z_wdot": -14.57, "K_pdot": -0.12,
               "M_qdot": -0.12, "N_rdot": -0.12, "X_qdot": -0.3, "M_udot": -0.3,
               "Y_rdot": -0.2, "N_vdot": -0.2, "K_vdot": -0.1, "Y_pdot": -0.1}
LINEAR_SNAME = {"X_u": -4.03, "Y_v": -6.22, "Z_w": -5.18, "K_p": -0.07, "M_q": -0.07,
                "N_r": -0.07, "X_w": -0.4, "Z_u": -0.4}
QUADRATIC_SNAME = {"X_uabsu": -18.18, "Y_vabsv": -21.66, "Z_wabsw": -36.99,
                   "K_pabsp": -1.55, "M_qabsq": -1.55, "N_rabsr": -1.55}
R_G_FRD = np.array([0.01, 0.0, 0.005])  # center of gravity, 5 mm below the origin
R_B_FRD = np.array([0.0, 0.0, -0.02])  # center of buoyancy, 2 cm above it
I_G_FRD = np.array([[0.16, 0.0, 0.01], [0.0, 0.16, 0.0], [0.01, 0.0, 0.16]])
TAU_FRD = np.array([20.0, 5.0, -8.0, 0.3, -0.5, 1.0])  # constant thrust [N, N m]


def S(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def quaternion_rate(q_xyzw, w_B):
    """d/dt of a unit quaternion (x, y, z, w) for the body angular velocity w_B."""
    x, y, z, w = q_xyzw
    return 0.5 * np.array([
        w * w_B[0] + y * w_B[2] - z * w_B[1],
        w * w_B[1] + z * w_B[0] - x * w_B[2],
        w * w_B[2] + x * w_B[1] - y * w_B[0],
        -x * w_B[0] - y * w_B[1] - z * w_B[2],
    ])


def fossen_ned_rhs(_t, state):
    """Fossen (2011) eq. 7.190 / 8.1 in NED/FRD: M nu_dot + C(nu) nu + D(nu) nu + g = tau."""
    quat, nu = state[3:7] / np.linalg.norm(state[3:7]), state[7:]
    R = cv.quaternion_to_matrix(quat)
    M_A = -np.array([[ADDED_SNAME.get(f"{F}_{s}dot", 0.0) for s in "uvwpqr"] for F in "XYZKMN"])
    D_L = -np.array([[LINEAR_SNAME.get(f"{F}_{s}", 0.0) for s in "uvwpqr"] for F in "XYZKMN"])
    Q = -np.array([[QUADRATIC_SNAME.get(f"{F}_{s}abs{s}", 0.0) for s in "uvwpqr"]
                   for F in "XYZKMN"])
    I_o = I_G_FRD - MASS * S(R_G_FRD) @ S(R_G_FRD)
    M_RB = np.block([[MASS * np.eye(3), -MASS * S(R_G_FRD)], [MASS * S(R_G_FRD), I_o]])
    v, w = nu[:3], nu[3:]
    C_RB = np.block([[np.zeros((3, 3)), -MASS * S(v) - MASS * S(S(w) @ R_G_FRD)],  # eq. 3.60
                     [-MASS * S(v) - MASS * S(S(w) @ R_G_FRD),
                      MASS * S(S(v) @ R_G_FRD) - S(I_o @ w)]])
    a = M_A @ nu  # eq. 6.43
    C_A = np.block([[np.zeros((3, 3)), -S(a[:3])], [-S(a[:3]), -S(a[3:])]])
    D = D_L + Q * np.abs(nu)[None, :]
    f_g = R.T @ np.array([0.0, 0.0, MASS * G])  # weight, down = +z in NED
    f_b = -R.T @ np.array([0.0, 0.0, RHO * VOLUME * G])
    g = -np.concatenate([f_g + f_b, np.cross(R_G_FRD, f_g) + np.cross(R_B_FRD, f_b)])  # eq. 4.6
    nu_dot = np.linalg.solve(M_RB + M_A, TAU_FRD - C_RB @ nu - C_A @ nu - D @ nu - g)
    return np.concatenate([R @ v, quaternion_rate(quat, w), nu_dot])


def urdf(added_FLU, linear_FLU, quadratic_FLU, r_g, r_b, inertia) -> str:
    def numbers(x):
        return " ".join(repr(float(e)) for e in np.ravel(x))
    return f"""<?xml version="1.0"?>
<robot name="bluerov2"><link name="vehicle">
  <inertial><origin xyz="{numbers(r_g)}"/><mass value="{MASS}"/>
    <inertia ixx="{float(inertia[0, 0])!r}" ixy="{float(inertia[0, 1])!r}"
             ixz="{float(inertia[0, 2])!r}" iyy="{float(inertia[1, 1])!r}"
             iyz="{float(inertia[1, 2])!r}" izz="{float(inertia[2, 2])!r}"/></inertial>
  <hydrodynamics>
    <volume value="{VOLUME}"/><center_of_buoyancy xyz="{numbers(r_b)}"/>
    <added_mass>{numbers(added_FLU)}</added_mass>
    <linear_damping value="{numbers(linear_FLU)}"/>
    <quadratic_damping value="{numbers(quadratic_FLU)}"/>
  </hydrodynamics>
</link></robot>
"""


def converted_urdf() -> str:
    """The SNAME/FRD description through the converters."""
    T = cv.T_FLU_FRD
    return urdf(cv.matrix_frd_to_flu(cv.added_mass_from_sname(ADDED_SNAME)),
                cv.matrix_frd_to_flu(cv.linear_damping_from_sname(LINEAR_SNAME)),
                cv.matrix_frd_to_flu(cv.quadratic_damping_from_sname(QUADRATIC_SNAME)),
                cv.body_vector_frd_to_flu(R_G_FRD), cv.body_vector_frd_to_flu(R_B_FRD),
                T @ I_G_FRD @ T)


def hand_urdf() -> str:
    """The same vehicle written directly in FLU: v, w, q, r entries flip against u, p."""
    added = np.diag([5.5, 12.7, 14.57, 0.12, 0.12, 0.12])
    added[0, 4] = added[4, 0] = -0.3  # X_qdot: u with q flips
    added[1, 5] = added[5, 1] = 0.2  # Y_rdot: v with r keeps its sign
    added[1, 3] = added[3, 1] = -0.1  # K_vdot: p with v flips
    linear = np.diag([4.03, 6.22, 5.18, 0.07, 0.07, 0.07])
    linear[0, 2] = linear[2, 0] = -0.4  # X_w flips
    quadratic = np.diag([18.18, 21.66, 36.99, 1.55, 1.55, 1.55])
    inertia = np.array([[0.16, 0.0, -0.01], [0.0, 0.16, 0.0], [-0.01, 0.0, 0.16]])
    return urdf(added, linear, quadratic, [0.01, 0.0, -0.005], [0.0, 0.0, 0.02], inertia)


def simulate_project(uvms, q0, v0, tau, times):
    def rhs(_t, state):
        q = state[:7].copy()
        q[3:7] /= np.linalg.norm(q[3:7])
        v = state[7:]
        R = cv.quaternion_to_matrix(q[3:7])
        return np.concatenate([R @ v[:3], quaternion_rate(q[3:7], v[3:]),
                               uvms.forward_dynamics(q, v, tau)])
    return solve_ivp(rhs, (0.0, times[-1]), np.concatenate([q0, v0]), t_eval=times,
                     method="DOP853", rtol=1e-11, atol=1e-12).y.T


@pytest.mark.slow
def test_bluerov2_moves_the_same_in_ned_frd_and_in_enu_flu():
    times = np.linspace(0.0, 2.0, 21)
    p0_NED = np.array([1.0, 2.0, 5.0])
    roll, pitch, yaw = 0.1, -0.2, 0.7
    c, s = np.cos, np.sin
    R0_NED = (np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
              @ np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
              @ np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]]))
    nu0_FRD = np.array([0.3, -0.1, 0.2, 0.05, -0.1, 0.2])
    reference = solve_ivp(fossen_ned_rhs, (0.0, 2.0),
                          np.concatenate([p0_NED, cv.matrix_to_quaternion(R0_NED), nu0_FRD]),
                          t_eval=times, method="DOP853", rtol=1e-11, atol=1e-12).y.T

    q0 = np.concatenate([cv.position_ned_to_enu(p0_NED),
                         cv.matrix_to_quaternion(cv.rotation_ned_frd_to_enu_flu(R0_NED))])
    v0 = cv.twist_frd_to_flu(nu0_FRD)
    tau = cv.wrench_frd_to_flu(TAU_FRD)
    fluid = Fluid(rho=RHO, g=G)
    converted = UVMS.from_urdf_text(converted_urdf(), fluid=fluid)
    by_hand = UVMS.from_urdf_text(hand_urdf(), fluid=fluid)
    np.testing.assert_allclose(converted.mass_matrix(q0), by_hand.mass_matrix(q0), rtol=1e-15)

    assert np.linalg.norm(reference[-1, :3] - reference[0, :3]) > 0.5  # it really moved
    assert np.abs(reference[-1, 7:] - reference[0, 7:]).max() > 0.2
    for uvms in (converted, by_hand):
        ours = simulate_project(uvms, q0, v0, tau, times)
        for row, ref in zip(ours, reference):
            p_NED = cv.position_enu_to_ned(row[:3])
            R_NED = cv.rotation_enu_flu_to_ned_frd(cv.quaternion_to_matrix(
                row[3:7] / np.linalg.norm(row[3:7])))
            nu_FRD = cv.twist_flu_to_frd(row[7:])
            np.testing.assert_allclose(p_NED, ref[:3], rtol=0, atol=1e-8)
            np.testing.assert_allclose(R_NED, cv.quaternion_to_matrix(
                ref[3:7] / np.linalg.norm(ref[3:7])), rtol=0, atol=1e-8)
            np.testing.assert_allclose(nu_FRD, ref[7:], rtol=0, atol=1e-8)
