"""What mutation testing found untested in hydrodynamics/ (issue 19 item 6, docs/testing.md).

Errors name their argument exactly (the project's rule), validated arrays are read-only,
every branch of the rotation-to-quaternion conversion is taken, the PSD check looks at the
smallest eigenvalue, and ``Fluid`` equality compares every field.
"""

from __future__ import annotations

import numpy as np
import pytest

import hydrodynamics.conventions as cv
from hydrodynamics import Fluid
from hydrodynamics._checks import damping_matrix, quadratic_damping_matrix, symmetric_psd
from hydrodynamics.errors import HydrodynamicsError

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


def test_symmetric_psd_checks_the_smallest_eigenvalue_and_returns_read_only():
    with pytest.raises(HydrodynamicsError, match="^M_A must be positive semi-definite"):
        symmetric_psd("M_A", np.diag([-1.0, 1, 1, 1, 1, 1]))
    with pytest.raises(HydrodynamicsError, match=r"^link 'a': M_A must be a 6x6 matrix"):
        symmetric_psd("M_A", np.eye(3), where="link 'a': ")
    with pytest.raises(HydrodynamicsError, match="^M_A must be finite"):
        symmetric_psd("M_A", np.full((6, 6), np.nan))
    with pytest.raises(HydrodynamicsError, match="symmetric"):
        symmetric_psd("M_A", np.eye(6) + np.triu(np.ones((6, 6)), 1) * 1e-8)
    out = symmetric_psd("M_A", np.eye(6))
    assert not out.flags.writeable
    assert not damping_matrix("D_L", np.ones(6), dissipative=True).flags.writeable
    assert not quadratic_damping_matrix("Q", np.ones(6)).flags.writeable


def test_fluid_equality_compares_every_field():
    base = Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base == Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1000.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1025.0, g=9.81, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1025.0, g=9.8, current=(0.2, 0.0, 0.0))
    assert base != Fluid(rho=1000.0, g=9.81, current=(0.1, 0.0, 0.0))
    assert hash(base) == hash(Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0)))


def integer_and_float(*arrays):
    """The same numbers as integer arrays and as float64 arrays."""
    ints = [np.asarray(a).astype(int) for a in arrays]
    floats = [np.asarray(a, dtype=np.float64) for a in arrays]
    return ints, floats


def test_the_laws_accept_integer_input():
    """A law called with integers (a twist of [1, 0, 0, 0, 0, 2], a mass of 3) gives the
    float answer: each converts its inputs to float64 first (an integer array would make
    in-place updates truncate or fail)."""
    from hydrodynamics.added_mass import added_mass_velocity_wrench, added_mass_wrench
    from hydrodynamics.buoyancy import buoyancy_wrench, gravity_wrench
    from hydrodynamics.coriolis import coriolis_matrix, rigid_body_inertia
    from hydrodynamics.current import relative_twist, relative_twist_rate_offset
    from hydrodynamics.damping import damping_wrench, damping_wrench_jacobian, damping_wrenches
    from hydrodynamics.spatial import force_cross, motion_cross, wrench_transform

    R = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # a quarter turn: integer entries
    nu = np.array([1, 0, -2, 0, 1, 2])
    M = np.diag([3, 4, 5, 1, 2, 3]) + np.eye(6, k=1) + np.eye(6, k=-1)
    v_c = np.array([1, 2, 0])
    cases = [
        (relative_twist, (nu, R, v_c)),
        (relative_twist_rate_offset, (nu, R, v_c)),
        (gravity_wrench, (R, 3, np.array([0, 1, -1]), 10)),
        (buoyancy_wrench, (R, 2, np.array([1, 0, 1]), 1000, 10)),
        (coriolis_matrix, (M, nu)),
        (rigid_body_inertia, (3, np.array([0, 1, 0]), np.diag([1, 2, 3]))),
        (added_mass_velocity_wrench, (M, nu)),
        (added_mass_wrench, (M, nu, nu[::-1])),
        (motion_cross, (nu, nu[::-1])),
        (force_cross, (nu, nu[::-1])),
        (wrench_transform, (R, v_c)),
    ]
    Mf = M.astype(np.float64)  # the damping law's matrices are float arrays by contract
    damping = [(damping_wrench, (nu,)), (damping_wrench_jacobian, (nu,)),
               (damping_wrenches, (nu[None],))]
    for function, (x,) in damping:
        n = Mf if x.ndim == 1 else Mf[None]
        np.testing.assert_allclose(function(n, n, n, x.astype(int)),
                                   function(n, n, n, x.astype(np.float64)), rtol=1e-15)
    for function, args in cases:
        arrays = [a for a in args if isinstance(a, np.ndarray)]
        ints, floats = integer_and_float(*arrays)
        it_i, it_f = iter(ints), iter(floats)
        as_int = [next(it_i) if isinstance(a, np.ndarray) else a for a in args]
        as_float = [next(it_f) if isinstance(a, np.ndarray) else float(a) for a in args]
        expected = np.asarray(function(*as_float))
        got = np.asarray(function(*as_int))
        assert got.dtype == np.float64, function.__name__
        np.testing.assert_allclose(got, expected, rtol=1e-15, atol=0, err_msg=function.__name__)


def test_lumped_load_normalizes_and_names_its_fields():
    from hydrodynamics.lumped import LumpedLoad, merge_lumped_inertia

    load = LumpedLoad("dvl", mass=2, volume="0.001", position_L=[1, 0, 0])
    assert type(load.mass) is float and type(load.volume) is float
    assert load.volume == 0.001
    assert isinstance(load.position_L, np.ndarray) and not load.position_L.flags.writeable
    for kwargs, message in (
        ({"mass": -1.0, "volume": 0.0}, r"^lumped load 'dvl': mass must be finite and >= 0"),
        ({"mass": 1.0, "volume": -1.0}, r"^lumped load 'dvl': volume must be finite and >= 0"),
        ({"mass": 1.0, "volume": "big"}, r"^lumped load 'dvl': volume must be a number"),
        ({"mass": 1.0, "volume": 0.0, "position_L": (1, 2)},
         r"^lumped load 'dvl': xyz must have 3 entries"),
        ({"mass": 1.0, "volume": 0.0, "position_L": ("a", 0, 0)},
         r"^lumped load 'dvl': xyz must be 3 numbers"),
        ({"mass": 0.0, "volume": 0.0}, "mass and volume are both 0"),
    ):
        with pytest.raises(HydrodynamicsError, match=message):
            LumpedLoad("dvl", **kwargs)
    for name in ("", "  ", 3):
        with pytest.raises(HydrodynamicsError,
                           match=r"^lumped load name must be a non-empty string, got "):
            LumpedLoad(name, mass=1.0, volume=0.0)
    # only loads with mass move the center of mass; a volume-only load leaves it as it was
    float_only = LumpedLoad("foam", mass=0.0, volume=0.01, position_L=(0, 0, 1))
    m, c, inertia = merge_lumped_inertia(3, [0, 0, 0], np.eye(3), [float_only])
    assert type(m) is float and m == 3.0
    np.testing.assert_array_equal(c, 0.0)
    m, c, inertia = merge_lumped_inertia(3.0, [0, 0, 0], np.eye(3), [load, float_only])
    assert m == 5.0
    np.testing.assert_allclose(c, [0.4, 0.0, 0.0])
    # about the new center: 3 kg at -0.4 m and 2 kg at +0.6 m along x
    expected = np.eye(3) + (3 * 0.4**2 + 2 * 0.6**2) * np.diag([0.0, 1.0, 1.0])
    np.testing.assert_allclose(inertia, expected, atol=1e-15)


def test_coriolis_matrix_blocks_of_a_body():
    """``C(nu) = [[0, -S(M11 v + M12 w)], [-S(M11 v + M12 w), -S(M21 v + M22 w)]]``
    (Fossen 2011 eq. 6.43), checked entry by entry on a full M."""
    from hydrodynamics.coriolis import coriolis_matrix
    from hydrodynamics.spatial import skew

    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    M = A @ A.T + 6 * np.eye(6)
    nu = rng.normal(size=6)
    p = M @ nu
    C = coriolis_matrix(M, nu)
    np.testing.assert_allclose(C[:3, :3], 0.0)
    np.testing.assert_allclose(C[:3, 3:], -skew(p[:3]))
    np.testing.assert_allclose(C[3:, :3], -skew(p[:3]))
    np.testing.assert_allclose(C[3:, 3:], -skew(p[3:]))
    np.testing.assert_allclose(nu @ C @ nu, 0.0, atol=1e-12)  # it does no work


def test_spatial_cross_products_of_a_batch():
    from hydrodynamics.spatial import force_cross, motion_cross

    rng = np.random.default_rng(4)
    nu, m = rng.normal(size=(5, 6)), rng.normal(size=(5, 6))
    out = motion_cross(nu, m)
    assert out.shape == (5, 6)
    for k in range(5):
        np.testing.assert_allclose(out[k], motion_cross(nu[k], m[k]))
        # duality: (nu x m) . f = -m . (nu x* f)
        f = rng.normal(size=6)
        assert np.dot(motion_cross(nu[k], m[k]), f) == pytest.approx(
            -np.dot(m[k], force_cross(nu[k], f)), abs=1e-12)


# ---------------------------------------------------------------- meshes (mesh_shape.py)
def box_mesh(size, center):
    """A closed box of 8 vertices and 12 outward triangles."""
    sx, sy, sz = (0.5 * np.asarray(size, dtype=float))
    corners = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
             [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    return corners + np.asarray(center, dtype=float), np.array(faces)


TETRAHEDRON = (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]),
               np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))


def test_a_tetrahedron_is_the_smallest_mesh():
    from hydrodynamics.mesh_shape import MeshShape

    vertices, faces = TETRAHEDRON
    mesh = MeshShape(vertices, faces, "tet")
    assert mesh.volume == pytest.approx(1.0 / 6.0, rel=1e-14)
    np.testing.assert_allclose(mesh.center_of_buoyancy, [0.25, 0.25, 0.25], atol=1e-15)
    assert mesh.vertices.dtype == np.float64 and not mesh.vertices.flags.writeable
    assert mesh.faces.dtype == np.intp and not mesh.faces.flags.writeable
    assert mesh.equivalent_cylinder is None and len(mesh.equivalent_semi_axes) == 3
    for bad_vertices, bad_faces, message in (
        (vertices[:3], faces, r"^mesh 'tet': needs at least 4 vertices of 3 coordinates, got "
                              r"shape \(3, 3\)"),
        (vertices[:, :2], faces, "needs at least 4 vertices of 3 coordinates"),
        (vertices, faces[:3], r"^mesh 'tet': needs at least 4 triangles, got shape \(3, 3\)"),
        (vertices, faces[:, :2], "needs at least 4 triangles"),
        (vertices, np.where(faces == 3, 4, faces), "a face refers to a vertex that does not"),
        (vertices, faces[:, ::-1], r"^mesh 'tet': volume -0.166667 m\^3: its faces point inward"),
        (vertices * [1, 1, 0], faces, r"volume 0 m\^3: it encloses no volume"),
        (vertices, [["a", "b", "c"]] * 4, r"^mesh 'tet': vertices and faces must be numeric"),
    ):
        with pytest.raises(HydrodynamicsError, match=message):
            MeshShape(bad_vertices, bad_faces, "tet")


def test_sections_of_an_offset_box_are_its_cross_sections():
    """A 0.8 x 0.3 x 0.2 m box centered at (1, -2, 0.5): the strip axis e_1 is its long
    axis; every station cuts the full 0.3 x 0.2 section, centered on the axis through the
    centroid, at the Gauss-Legendre stations of [-0.4, 0.4]."""
    from hydrodynamics.mesh_shape import MeshShape
    from hydrodynamics.quadrature import gauss_legendre

    center = np.array([1.0, -2.0, 0.5])
    mesh = MeshShape(*box_mesh((0.8, 0.3, 0.2), center), "box")
    assert mesh.volume == pytest.approx(0.8 * 0.3 * 0.2, rel=1e-13)
    axes = mesh.principal_axes_S
    assert abs(axes[:, 0] @ [1, 0, 0]) == pytest.approx(1.0)
    sec = mesh.sections(5)
    s, w = gauss_legendre(5, -0.4, 0.4)
    np.testing.assert_allclose(sorted(np.abs(sec.s)), sorted(np.abs(s)), atol=1e-12)
    np.testing.assert_allclose(sec.weights, w, atol=1e-12)
    np.testing.assert_allclose(np.sort(sec.widths, axis=1), [[0.2, 0.3]] * 5, atol=1e-12)
    expected = center + np.outer(sec.s, axes[:, 0])
    np.testing.assert_allclose(sec.centers_S, expected, atol=1e-12)
    # a box is not a cylinder: its equivalent ellipsoid has semi-axes in the box's ratios
    assert mesh.equivalent_cylinder is None
    a = sorted(mesh.equivalent_semi_axes)
    np.testing.assert_allclose(np.array(a) / a[-1], [0.25, 0.375, 1.0], rtol=1e-12)


def test_sections_of_a_triangular_prism_are_its_triangle():
    """A prism 1 m long along x over the triangle (y, z) = (0, 0), (0.3, 0), (0, 0.2),
    offset: every station's cut is the triangle, so its extents along e_2, e_3 and their
    middle follow from the triangle's three corners projected on those axes (an
    independent computation: corners, not the cut edges)."""
    from hydrodynamics.mesh_shape import MeshShape

    tri = np.array([[0.0, 0.0], [0.3, 0.0], [0.0, 0.2]])
    offset = np.array([2.0, -1.0, 0.5])
    vertices = np.array([[x, y, z] for x in (-0.5, 0.5) for y, z in tri]) + offset
    faces = np.array([[0, 2, 1], [3, 4, 5],  # the end caps, outward
                      [0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [2, 0, 3], [2, 3, 5]])
    mesh = MeshShape(vertices, faces, "prism")
    assert mesh.volume == pytest.approx(0.03, rel=1e-13)
    R_SP = mesh.principal_axes_S
    centroid = mesh.center_of_buoyancy
    assert abs(R_SP[0, 0]) == pytest.approx(1.0)  # the strip axis is the prism's
    corners = (np.column_stack([np.zeros(3), tri]) + offset - centroid) @ R_SP
    lo, hi = corners[:, 1:].min(axis=0), corners[:, 1:].max(axis=0)
    sec = mesh.sections(4)
    for k, s in enumerate(sec.s):
        np.testing.assert_allclose(sec.widths[k], hi - lo, atol=1e-12)
        np.testing.assert_allclose(sec.centers_S[k],
                                   centroid + R_SP @ np.array([s, *(0.5 * (lo + hi))]),
                                   atol=1e-12)
    assert np.abs(0.5 * (lo + hi)).max() > 0.01  # the cut is not centered on the axis


def test_psd_tolerances_are_relative_to_the_largest_entry():
    """1e-9 times the largest entry, for small and for large matrices alike."""
    small = 1e-6 * (np.eye(6) + 1e-6 * np.triu(np.ones((6, 6)), 1))  # asymmetric by 1e-6
    with pytest.raises(HydrodynamicsError, match="must be symmetric"):
        symmetric_psd("M_A", small)
    large = 1e4 * np.eye(6)
    large[0, 1] += 1e-8  # 1e-12 relative: round-off, accepted
    symmetric_psd("M_A", large)
    near_singular = 1e4 * np.diag([1.0, 1, 1, 1, 1, 0]) - 1e-8 * np.diag([0, 0, 0, 0, 0, 1.0])
    np.testing.assert_allclose(symmetric_psd("M_A", near_singular), near_singular)


def test_a_single_line_has_drag():
    """One two-axis line of a box (the smallest SegmentSet) moving across: not zero."""
    from hydrodynamics import Cuboid
    from hydrodynamics.line_drag import SegmentSet, cuboid_segments, segment_wrenches

    six = cuboid_segments(Cuboid((0.7, 0.5, 0.5)), 0.5 * 1025.0 * 1.05, np.eye(3), np.zeros(3))
    one = SegmentSet(**{name: getattr(six, name)[:1] for name in
                        ("c_L", "a_L", "n_L", "half_length", "coef", "force_scale")})
    assert len(one) == 1
    nu = np.array([[0.3, 0.4, 0.5, 0.1, -0.2, 0.3]])
    wrench = segment_wrenches(one, np.zeros(1, dtype=np.intp), nu)
    assert np.abs(wrench).max() > 1e-3
    empty = SegmentSet.empty()
    np.testing.assert_array_equal(segment_wrenches(empty, np.zeros(0, dtype=np.intp), nu), 0.0)


def test_a_massless_link_with_a_float_keeps_its_inertia():
    """A link of mass 0 whose only load is a volume: nothing to average (no division by a
    zero total mass)."""
    from hydrodynamics.lumped import LumpedLoad, merge_lumped_inertia

    foam = LumpedLoad("foam", mass=0.0, volume=0.01, position_L=(0, 0, 1))
    m, c, inertia = merge_lumped_inertia(0.0, [0.1, 0, 0], np.zeros((3, 3)), [foam])
    assert m == 0.0
    np.testing.assert_array_equal(c, [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(inertia, 0.0)


def test_a_mesh_gets_the_default_drag_coefficient_of_what_it_is_recognized_as():
    """A cylinder mesh: 1.1 (DNV-RP-C205, smooth cylinder); a box mesh: 1.05 (bluff body),
    not the base class's 1.0; the recognized cylinder keeps its radius and length."""
    import trimesh

    from hydrodynamics.mesh_shape import MeshShape

    tm = trimesh.creation.cylinder(radius=0.04, height=0.3, sections=256)
    cylinder = MeshShape(np.asarray(tm.vertices), np.asarray(tm.faces), "cyl")
    assert cylinder.default_drag_coefficient == 1.1
    assert cylinder.equivalent_cylinder.radius == pytest.approx(0.04, rel=1e-3)
    assert cylinder.equivalent_semi_axes is None
    box = MeshShape(*box_mesh((0.8, 0.3, 0.2), (0.0, 0.0, 0.0)), "box")
    assert box.default_drag_coefficient == 1.05
    assert box.equivalent_cylinder is None
