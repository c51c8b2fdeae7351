"""Frame, ordering and SNAME converters of hydrodynamics.conventions: meaning and round trips."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics import HydrodynamicsError, force_cross, motion_cross
from hydrodynamics import conventions as cv


def rot_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def random_rotation(rng):
    q = rng.normal(size=4)
    return cv.quaternion_to_matrix(q / np.linalg.norm(q))


def test_axes_mean_what_they_say():
    east, north, up = np.eye(3)
    np.testing.assert_array_equal(cv.position_enu_to_ned(east), [0, 1, 0])  # east is NED's y
    np.testing.assert_array_equal(cv.position_enu_to_ned(north), [1, 0, 0])
    np.testing.assert_array_equal(cv.position_enu_to_ned(up), [0, 0, -1])
    port = np.array([0.0, 1.0, 0.0])
    np.testing.assert_array_equal(cv.body_vector_flu_to_frd(port), [0, -1, 0])  # starboard -
    # a vehicle heading north: yaw 90 deg in ENU/FLU, the identity in NED/FRD
    np.testing.assert_allclose(cv.rotation_enu_flu_to_ned_frd(rot_z(np.pi / 2)), np.eye(3),
                               atol=1e-15)
    # heading east (yaw 0 in ENU) is yaw +90 deg in NED (clockwise seen from above)
    np.testing.assert_allclose(cv.rotation_enu_flu_to_ned_frd(np.eye(3)), rot_z(np.pi / 2),
                               atol=1e-15)
    # surge, roll rate and the X, K components keep their sign; v, w, q, r flip
    np.testing.assert_array_equal(cv.twist_flu_to_frd([1, 2, 3, 4, 5, 6]), [1, -2, -3, 4, -5, -6])
    np.testing.assert_array_equal(cv.wrench_flu_to_frd([1, 2, 3, 4, 5, 6]), [1, -2, -3, 4, -5, -6])
    assert np.linalg.det(cv.T_ENU_NED) == pytest.approx(1.0)
    assert np.linalg.det(cv.T_FLU_FRD) == pytest.approx(1.0)


def test_round_trips(rng):
    for _ in range(20):
        p = rng.normal(size=3)
        R = random_rotation(rng)
        nu, F = rng.normal(size=6), rng.normal(size=6)
        A = rng.normal(size=(6, 6))
        np.testing.assert_allclose(cv.position_ned_to_enu(cv.position_enu_to_ned(p)), p,
                                   rtol=0, atol=1e-15)
        np.testing.assert_allclose(cv.rotation_ned_frd_to_enu_flu(
            cv.rotation_enu_flu_to_ned_frd(R)), R, atol=1e-15)
        q = cv.matrix_to_quaternion(R)
        np.testing.assert_allclose(cv.quaternion_to_matrix(q), R, atol=1e-14)
        q2 = cv.quaternion_ned_frd_to_enu_flu(cv.quaternion_enu_flu_to_ned_frd(q))
        np.testing.assert_allclose(q2, q, atol=1e-14)
        np.testing.assert_allclose(cv.quaternion_to_matrix(cv.quaternion_enu_flu_to_ned_frd(q)),
                                   cv.rotation_enu_flu_to_ned_frd(R), atol=1e-14)
        np.testing.assert_array_equal(cv.twist_frd_to_flu(cv.twist_flu_to_frd(nu)), nu)
        np.testing.assert_array_equal(cv.wrench_frd_to_flu(cv.wrench_flu_to_frd(F)), F)
        np.testing.assert_array_equal(cv.matrix_frd_to_flu(cv.matrix_flu_to_frd(A)), A)
        np.testing.assert_array_equal(cv.body_vector_frd_to_flu(cv.body_vector_flu_to_frd(p)), p)
        np.testing.assert_array_equal(
            cv.angular_first_to_linear_first(cv.linear_first_to_angular_first(nu)), nu)
        np.testing.assert_array_equal(
            cv.angular_first_to_linear_first(cv.linear_first_to_angular_first(A)), A)
        # power and kinetic energy do not depend on the frame
        assert cv.twist_flu_to_frd(nu) @ cv.wrench_flu_to_frd(F) == pytest.approx(nu @ F)
        M = A @ A.T
        assert (cv.twist_flu_to_frd(nu) @ cv.matrix_flu_to_frd(M) @ cv.twist_flu_to_frd(nu)
                == pytest.approx(nu @ M @ nu, rel=1e-13))


def test_a_body_twist_follows_the_pose_change(rng):
    """nu_FRD from the converters equals the twist computed from the converted poses."""
    R = random_rotation(rng)
    w_B = rng.normal(size=3)
    dt = 1e-7
    R_next = R @ cv.quaternion_to_matrix(np.concatenate([np.sin(0.5 * dt * np.linalg.norm(w_B))
                                                         * w_B / np.linalg.norm(w_B),
                                                         [np.cos(0.5 * dt * np.linalg.norm(w_B))]]))
    N0, N1 = cv.rotation_enu_flu_to_ned_frd(R), cv.rotation_enu_flu_to_ned_frd(R_next)
    dR = N0.T @ N1
    w_FRD = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]]) / (2 * dt)
    np.testing.assert_allclose(w_FRD, cv.body_vector_flu_to_frd(w_B), rtol=1e-6)


def test_angular_first_spatial_algebra_is_featherstones(rng):
    """P (nu x) P is Featherstone's crm(v) = [[w~, 0], [v~, w~]] of v = [w; v]."""
    def tilde(a):
        return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    nu, m = rng.normal(size=6), rng.normal(size=6)
    crm = np.block([[tilde(nu[3:]), np.zeros((3, 3))], [tilde(nu[:3]), tilde(nu[3:])]])
    np.testing.assert_allclose(cv.linear_first_to_angular_first(motion_cross(nu, m)),
                               crm @ cv.linear_first_to_angular_first(m), atol=1e-14)
    crf = -crm.T
    np.testing.assert_allclose(cv.linear_first_to_angular_first(force_cross(nu, m)),
                               crf @ cv.linear_first_to_angular_first(m), atol=1e-14)


def test_sname_names_signs_and_round_trip():
    coeffs = {"X_udot": -5.5, "Y_vdot": -12.7, "N_vdot": 0.3, "Y_rdot": 0.3, "M_qdot": -0.12}
    M_A = cv.added_mass_from_sname(coeffs)
    assert M_A[0, 0] == 5.5 and M_A[1, 1] == 12.7  # X_udot < 0 adds mass
    assert M_A[5, 1] == -0.3 and M_A[1, 5] == -0.3  # row N, column v
    assert M_A[4, 4] == 0.12 and M_A[2, 2] == 0.0
    assert cv.sname_from_added_mass(M_A) == coeffs
    D = cv.linear_damping_from_sname({"X_u": -4.03, "N_r": -0.07, "Y_r": 0.2})
    assert D[0, 0] == 4.03 and D[5, 5] == 0.07 and D[1, 5] == -0.2
    assert cv.sname_from_linear_damping(D) == {"X_u": -4.03, "Y_r": 0.2, "N_r": -0.07}
    Q = cv.quadratic_damping_from_sname({"X_uabsu": -18.18, "K_pabsp": -1.55})
    assert Q[0, 0] == 18.18 and Q[3, 3] == 1.55
    assert len(cv.sname_from_quadratic_damping(Q, keep_zeros=True)) == 36
    with pytest.raises(HydrodynamicsError, match="unknown SNAME added-mass coefficient 'X_u'"):
        cv.added_mass_from_sname({"X_u": -1.0})
    with pytest.raises(HydrodynamicsError, match="X_udot must be finite"):
        cv.added_mass_from_sname({"X_udot": float("nan")})
    with pytest.raises(HydrodynamicsError, match="shape"):
        cv.matrix_frd_to_flu(np.eye(5))
    with pytest.raises(HydrodynamicsError, match="unit norm"):
        cv.quaternion_to_matrix([0, 0, 0, 2.0])


#: (function, the argument's name in its errors, a valid shape)
CONVERSIONS = [
    (cv.position_enu_to_ned, "p_ENU", (3,)),
    (cv.position_ned_to_enu, "p_NED", (3,)),
    (cv.rotation_enu_flu_to_ned_frd, "R_WB", (3, 3)),
    (cv.rotation_ned_frd_to_enu_flu, "R_NB", (3, 3)),
    (cv.quaternion_to_matrix, "quaternion", (4,)),
    (cv.matrix_to_quaternion, "R", (3, 3)),
    (cv.body_vector_flu_to_frd, "x_FLU", (3,)),
    (cv.body_vector_frd_to_flu, "x_FRD", (3,)),
    (cv.twist_flu_to_frd, "nu_FLU", (6,)),
    (cv.twist_frd_to_flu, "nu_FRD", (6,)),
    (cv.wrench_flu_to_frd, "F_FLU", (6,)),
    (cv.wrench_frd_to_flu, "F_FRD", (6,)),
    (cv.matrix_flu_to_frd, "A_FLU", (6, 6)),
    (cv.matrix_frd_to_flu, "A_FRD", (6, 6)),
    (cv.sname_from_added_mass, "M_A", (6, 6)),
    (cv.sname_from_linear_damping, "D_L", (6, 6)),
    (cv.sname_from_quadratic_damping, "Q", (6, 6)),
    (cv.linear_first_to_angular_first, "x", (6,)),
    (cv.angular_first_to_linear_first, "x", (6,)),
]


def starts_with_name(name: str) -> str:
    """A case-sensitive pattern: the message starts with the argument's name, then a space."""
    return rf"^{name} must "


@pytest.mark.parametrize(("function", "name", "shape"), CONVERSIONS,
                         ids=[f.__name__ for f, _, _ in CONVERSIONS])
def test_a_conversion_names_its_argument(function, name, shape):
    with pytest.raises(HydrodynamicsError, match=starts_with_name(name)):
        function(np.zeros(7))  # no function takes 7 numbers
    if not function.__name__.endswith("_first"):
        with pytest.raises(HydrodynamicsError, match=starts_with_name(name) + "be finite"):
            function(np.full(shape, np.nan))
        with pytest.raises(HydrodynamicsError, match=starts_with_name(name) + "be numbers"):
            function([["a"]])


def test_block_swap_of_a_matrix_moves_rows_and_columns():
    A = np.arange(36.0).reshape(6, 6)
    swapped = cv.linear_first_to_angular_first(A)
    np.testing.assert_array_equal(swapped[:3, :3], A[3:, 3:])
    np.testing.assert_array_equal(swapped[:3, 3:], A[3:, :3])
    np.testing.assert_array_equal(cv.angular_first_to_linear_first(swapped), A)


@pytest.mark.parametrize(("function", "what", "example", "valid"), [
    (cv.added_mass_from_sname, "added-mass", "'X_udot', 'N_vdot'", "X_udot"),
    (cv.linear_damping_from_sname, "linear damping", "'X_u', 'N_v'", "X_u"),
    (cv.quadratic_damping_from_sname, "quadratic damping", "'X_uabsu', 'N_rabsr'", "X_uabsu"),
])
def test_an_unknown_sname_name_says_what_was_expected(function, what, example, valid):
    with pytest.raises(HydrodynamicsError) as info:
        function({"X_nope": 1.0})
    assert str(info.value) == (f"unknown SNAME {what} coefficient 'X_nope'; expected names "
                               f"like {example}")
    with pytest.raises(HydrodynamicsError, match=rf"^SNAME coefficient {valid} must be a "
                                                 r"number, got 'heavy'$"):
        function({valid: "heavy"})
    assert function({valid: 2.0})[0, 0] == -2.0


def test_sname_export_leaves_zeros_out_unless_asked():
    Q = np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    assert len(cv.sname_from_quadratic_damping(Q)) == 6
    assert len(cv.sname_from_quadratic_damping(Q, keep_zeros=True)) == 36
    assert len(cv.sname_from_added_mass(Q, keep_zeros=True)) == 36
    assert len(cv.sname_from_linear_damping(Q, keep_zeros=True)) == 36


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_matrix_to_quaternion_near_a_half_turn_about_each_axis(axis):
    """A half turn (trace -1) takes the branch of the largest diagonal entry: each of the
    three branches round-trips, with w >= 0."""
    for angle in (np.pi, np.pi - 1e-3, np.pi - 0.3):
        q = np.zeros(4)
        q[axis], q[3] = np.sin(angle / 2), np.cos(angle / 2)
        R = cv.quaternion_to_matrix(q)
        back = cv.matrix_to_quaternion(R)
        np.testing.assert_allclose(back, q, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(back), 1.0, atol=1e-14)
    flipped = cv.matrix_to_quaternion(cv.quaternion_to_matrix(-q))
    assert flipped[3] >= 0.0  # q and -q are one rotation: the w >= 0 one is returned


def test_matrix_to_quaternion_general_rotations(rng):
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[3] >= 0 else -q
        np.testing.assert_allclose(cv.matrix_to_quaternion(cv.quaternion_to_matrix(q)), q,
                                   atol=1e-12)


def test_quaternion_to_matrix_normalizes_a_slightly_long_quaternion():
    q = np.array([0.1, -0.2, 0.3, 0.9])
    unit = q / np.linalg.norm(q)
    q_long = unit * (1.0 + 5e-7)
    np.testing.assert_allclose(cv.quaternion_to_matrix(q_long), cv.quaternion_to_matrix(unit),
                               atol=1e-15)
    with pytest.raises(HydrodynamicsError, match="quaternion"):
        cv.quaternion_to_matrix(unit * 1.01)


@pytest.mark.parametrize("axis", range(3))
def test_a_half_turn_gives_the_quaternion_with_its_axis_positive(axis):
    R = -np.eye(3)
    R[axis, axis] = 1.0
    expected = np.zeros(4)
    expected[axis] = 1.0  # (x, y, z, w): w = 0, the axis entry +1
    np.testing.assert_array_equal(cv.matrix_to_quaternion(R), expected)


@pytest.mark.parametrize("q", [
    # a zero component whose off-diagonal partner is the largest entry of the candidates:
    # Shepperd's method must not divide by that component (x, y = 0 here)
    (0.0, np.sqrt(0.28), 0.6, 0.6), (0.0, np.sqrt(0.28), -0.6, 0.6),
    (0.6, 0.0, np.sqrt(0.28), 0.6), (-0.6, 0.0, np.sqrt(0.28), 0.6),
])
def test_matrix_to_quaternion_picks_a_safe_divisor(q):
    q = np.array(q)
    np.testing.assert_allclose(cv.matrix_to_quaternion(cv.quaternion_to_matrix(q)), q,
                               rtol=0, atol=1e-12)
