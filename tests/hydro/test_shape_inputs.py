"""What the full mutmut run of this session found untested in shapes.py, ellipsoid.py,
quadrature.py and conventions.py (issue 19 item 6, docs/testing.md).

Every shape names its class, the field and the unit in its errors (as a word: a renamed
field inside a longer word does not pass), numpy scalars are shown as numbers, the sizes
are stored as Python floats, the cuboid's added mass names the cuboid (not the ellipsoid
it is computed from); the Gauss-Legendre rule takes integer orders only and maps its
nodes in order onto any interval; half-turn rotations give the quaternion with the
rotation axis positive. The rotational added inertia of a near-spheroid keeps the
fifth-power scaling at every size and meets its axisymmetric limit continuously; the
mesh drag of a body whose sections turn their wider side gives each section its own
width across the flow.
"""

from __future__ import annotations

import numpy as np
import pytest

import hydrodynamics.conventions as cv
from hydrodynamics._checks import quadratic_damping_matrix
from hydrodynamics.ellipsoid import ellipsoid_added_mass, lamb_integrals
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.quadrature import gauss_legendre
from hydrodynamics.shapes import Cuboid, Cylinder, Sphere


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


@pytest.mark.parametrize("make, message", [
    (lambda: Cuboid((1.0, -1.0, 1.0)), "Cuboid: ly must be finite and > 0, got -1.0"),
    (lambda: Cuboid((0.0, 1.0, 1.0)), "Cuboid: lx must be finite and > 0, got 0.0"),
    (lambda: Cuboid((1.0, 1.0, 2e6)), "Cuboid: lz must lie in [1e-06, 1e+06] m, got 2000000.0"),
    (lambda: Cuboid((1.0, 1.0)), "Cuboid: size must have 3 entries, got 2"),
    (lambda: Cylinder(-1.0, 1.0), "Cylinder: radius must be finite and > 0, got -1.0"),
    (lambda: Cylinder(1.0, 1e7), "Cylinder: length must lie in [1e-06, 1e+06] m, got 10000000.0"),
    (lambda: Sphere(1e-7), "Sphere: radius must lie in [1e-06, 1e+06] m, got 1e-07"),
    (lambda: Cuboid((1.0, 1.0, 1.0)).added_mass(-1.0),
     "Cuboid: rho must be finite and > 0, got -1.0"),
    (lambda: Cylinder(1.0, 1.0).added_mass(0.0), "Cylinder: rho must be finite and > 0, got 0.0"),
    (lambda: Sphere(1.0).added_mass(-1.0), "Sphere: rho must be finite and > 0, got -1.0"),
    (lambda: lamb_integrals(-1.0, 2.0, 1.0), "ellipsoid: a must be finite and > 0, got -1.0"),
    (lambda: lamb_integrals(1.0, -2.0, 1.0), "ellipsoid: b must be finite and > 0, got -2.0"),
    (lambda: lamb_integrals(1.0, 2.0, 0.0), "ellipsoid: c must be finite and > 0, got 0.0"),
    (lambda: ellipsoid_added_mass(1.0, 2.0, 3.0, -1.0),
     "ellipsoid: rho must be finite and > 0, got -1.0"),
])
def test_shape_errors_say_the_class_the_field_and_the_unit(make, message):
    assert _message(make) == message


def test_shape_sizes_are_stored_as_floats():
    box = Cuboid([1, 2, 3])
    assert box.size == (1.0, 2.0, 3.0) and all(type(x) is float for x in box.size)
    cylinder, sphere = Cylinder(1, 2), Sphere(1)
    assert type(cylinder.radius) is float and type(cylinder.length) is float
    assert type(sphere.radius) is float


def test_quadratic_damping_shape_errors_keep_the_prefix():
    assert _message(quadratic_damping_matrix, "Q", np.ones(5), "link 'a': ").startswith(
        "link 'a': Q must be 6")


@pytest.mark.parametrize("order", [2.5, True, 0, "3"])
def test_gauss_legendre_takes_integer_orders_only(order):
    assert _message(gauss_legendre, order, 0.0, 1.0) == (
        f"quadrature order must be an integer >= 1, got {order!r}")


def test_gauss_legendre_maps_its_nodes_in_order_onto_the_interval():
    nodes, weights = gauss_legendre(3, 2.0, 5.0)
    assert np.all(np.diff(nodes) > 0) and 2.0 < nodes[0] and nodes[-1] < 5.0
    np.testing.assert_allclose(weights.sum(), 3.0, rtol=1e-15)
    # exact for degree 5: the integral of x^5 over [2, 5] is (5^6 - 2^6) / 6
    np.testing.assert_allclose(weights @ nodes**5, (5.0**6 - 2.0**6) / 6.0, rtol=1e-13)


# ---------------------------------------------------------- near-spheroids
# The rotational added inertia about e_z of semi-axes (L, L (1 + eps), c) is
# rho V / 5 (a^2 - b^2)^2 (beta0 - alpha0) / (2 (a^2 - b^2) + (a^2 + b^2)(alpha0 - beta0)),
# 0/0 at eps = 0, where its limit is 0 (rotation about a symmetry axis displaces no
# fluid). Near the limit it goes as eps^2 and, as every added inertia, as L^5.
def _near_spheroid_inertia(L: float, eps: float) -> float:
    return ellipsoid_added_mass(L, L * (1.0 + eps), 0.5 * L, 1000.0)[5, 5]


@pytest.mark.parametrize("eps", [1e-3, 1e-5])
def test_near_spheroid_rotational_inertia_scales_as_the_fifth_power_of_size(eps):
    # the spheroid's tolerance is relative to the semi-axes squared: a body ten times
    # smaller or a hundred times larger keeps its term (a tolerance in m^2 would zero the
    # small ones, whose a^2 - b^2 is below it)
    unit = _near_spheroid_inertia(1.0, eps)
    assert unit > 0.0
    for L in (1e-3, 1e-2, 0.1, 10.0, 100.0):
        assert _near_spheroid_inertia(L, eps) == pytest.approx(unit * L**5, rel=1e-9)


def test_near_spheroid_rotational_inertia_tends_to_the_limit_as_eps_squared():
    # the general formula is well conditioned down to the tolerance (1e-10 of a^2 + b^2):
    # I / eps^2 settles on one constant (to O(eps)) from eps = 1e-5 to 1e-9, so the jump to the
    # limit 0 below the tolerance is below 1e-19 rho L^5; within the tolerance the value
    # is the limit itself, exactly (an axisymmetric body up to round-off has no term)
    ratios = [_near_spheroid_inertia(1.0, eps) / eps**2 for eps in (1e-5, 1e-6, 1e-8, 1e-9)]
    np.testing.assert_allclose(ratios, ratios[0], rtol=1e-5)
    assert ratios[0] > 0.0
    for L in (1e-3, 1.0, 100.0):
        assert _near_spheroid_inertia(L, 1e-11) == 0.0
        assert _near_spheroid_inertia(L, -1e-11) == 0.0
        assert _near_spheroid_inertia(L, 0.0) == 0.0


@pytest.mark.parametrize("axis", range(3))
def test_a_half_turn_gives_the_quaternion_with_its_axis_positive(axis):
    R = -np.eye(3)
    R[axis, axis] = 1.0
    expected = np.zeros(4)
    expected[axis] = 1.0  # (x, y, z, w): w = 0, the axis entry +1
    np.testing.assert_array_equal(cv.matrix_to_quaternion(R), expected)


# ------------------------------------------------------------------- meshes
def _box_mesh(size, offset=(0.0, 0.0, 0.0)):
    """A closed box mesh (12 outward triangles) of the given size, centered at offset."""
    from hydrodynamics.mesh_shape import MeshShape

    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5)
                        for z in (-0.5, 0.5)]) * np.asarray(size) + np.asarray(offset)
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    return MeshShape.from_arrays(corners, np.array(faces), label="box")


def test_a_mesh_encloses_a_volume_relative_to_its_largest_side():
    # accepted above 1e-12 of its largest bounding-box side cubed, refused at or below
    assert _box_mesh((10.0, 10.0, 2e-11)).volume == pytest.approx(2e-9, rel=1e-6)
    message = _message(_box_mesh, (10.0, 10.0, 5e-12))
    assert message.startswith("mesh 'box': volume 5e-10 m^3: it encloses no volume")
    # the side, not the spread of all coordinates nor of a vertex's: far from the origin too
    assert _box_mesh((1.0, 1.0, 1e-9), offset=(100.0, 0.0, 0.0)).volume == pytest.approx(
        1e-9, rel=1e-4)


def test_a_flat_mesh_has_zero_volume_properties():
    from hydrodynamics.mesh_shape import mesh_volume_properties

    square = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    faces = np.array([(0, 1, 2), (0, 2, 3), (0, 2, 1), (0, 3, 2)])  # both sides
    volume, center, second = mesh_volume_properties(square, faces)
    assert volume == 0.0
    np.testing.assert_array_equal(center, [0.5, 0.5, 0.0])
    assert second.shape == (3, 3) and not np.any(second)


def test_mesh_from_arrays_defaults():
    box = _box_mesh((1.0, 2.0, 3.0))
    from hydrodynamics.mesh_shape import MeshShape

    plain = MeshShape.from_arrays(box.vertices.tolist(), box.faces.tolist())
    assert plain.label == "<mesh>" and plain.volume_method == "mesh"
    assert plain.volume == pytest.approx(6.0, rel=1e-12)


def _octahedron(L: float = 2.0, a: float = 1.0, b: float = 0.5):
    """The diamond with tips at x = +-L and half-diagonals a (y), b (z) at x = 0."""
    from hydrodynamics.mesh_shape import MeshShape

    vertices = np.array([[L, 0, 0], [-L, 0, 0], [0, a, 0], [0, -a, 0], [0, 0, b], [0, 0, -b]],
                        dtype=float)
    faces = np.array([(0, 2, 4), (0, 4, 3), (0, 3, 5), (0, 5, 2),
                      (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)])
    return MeshShape.from_arrays(vertices, faces, label="diamond")


def test_mesh_sections_of_a_diamond_are_its_rhombi():
    # the cut at x = s is a rhombus of half-diagonals a (1 - |s|/L), b (1 - |s|/L): its
    # widths along e_2 (y) and e_3 (z) are twice those; edges from the far tip do not
    # cross the cut and must not count, the near ones do
    L, a, b = 2.0, 1.0, 0.5
    diamond = _octahedron(L, a, b)
    assert diamond.volume == pytest.approx(4.0 / 3.0 * L * a * b, rel=1e-12)
    section = diamond.sections(5)
    scale = 1.0 - np.abs(section.s) / L
    np.testing.assert_allclose(section.widths, np.column_stack([2 * a * scale, 2 * b * scale]),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(section.centers_S[:, 1:], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(section.centers_S[:, 0]), np.abs(section.s),
                               rtol=1e-12)


def test_mesh_sections_of_a_small_diamond_count_only_crossing_edges():
    # at a small scale every product (d_a - s)(d_b - s) is below 1: the sign decides
    L, a, b = 0.2, 0.1, 0.05
    section = _octahedron(L, a, b).sections(5)
    scale = 1.0 - np.abs(section.s) / L
    np.testing.assert_allclose(section.widths, np.column_stack([2 * a * scale, 2 * b * scale]),
                               rtol=1e-12, atol=1e-14)


def _joined(first, second, label: str):
    """One mesh of the triangles of two (their vertices stacked, the second's renumbered)."""
    from hydrodynamics.mesh_shape import MeshShape

    return MeshShape.from_arrays(np.vstack([first.vertices, second.vertices]),
                                 np.vstack([first.faces, second.faces + len(first.vertices)]),
                                 label=label)


def test_a_station_in_a_gap_of_the_mesh_has_zero_widths_on_the_axis():
    two = _joined(_box_mesh((1.0, 0.6, 0.4), (-1.5, 0.0, 0.0)),
                  _box_mesh((1.0, 0.6, 0.4), (1.5, 0.0, 0.0)), "two boxes")
    section = two.sections(3)  # the middle station at the centroid, in the gap
    assert section.s[1] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_array_equal(section.widths[1], [0.0, 0.0])
    np.testing.assert_allclose(section.centers_S[1], two.center_of_buoyancy, atol=1e-12)
    np.testing.assert_allclose(section.widths[0], [0.6, 0.4], rtol=1e-12)


def _cylinder_mesh(radius: float, length: float, n: int = 256):
    from hydrodynamics.mesh_shape import MeshShape

    angles = 2.0 * np.pi * np.arange(n) / n
    ring = np.column_stack([radius * np.cos(angles), radius * np.sin(angles)])
    vertices = np.vstack([np.column_stack([ring, np.full(n, -0.5 * length)]),
                          np.column_stack([ring, np.full(n, 0.5 * length)]),
                          [[0.0, 0.0, -0.5 * length], [0.0, 0.0, 0.5 * length]]])
    faces = []
    for k in range(n):
        k1 = (k + 1) % n
        faces += [(k, k1, n + k1), (k, n + k1, n + k), (2 * n, k1, k), (2 * n + 1, n + k, n + k1)]
    return MeshShape.from_arrays(vertices, np.array(faces), label="cylinder")


@pytest.mark.parametrize("scale", [1e-2, 1.0, 1e2])
def test_a_cylinder_mesh_is_recognized_at_any_scale(scale):
    cylinder = _cylinder_mesh(0.5 * scale, 3.0 * scale)
    equivalent = cylinder.equivalent_cylinder
    assert equivalent is not None
    assert equivalent.length == pytest.approx(3.0 * scale, rel=1e-9)
    assert equivalent.radius == pytest.approx(0.5 * scale, rel=1e-3)


def test_mesh_drag_strips_of_a_diamond_follow_its_sections():
    # axial strips weighted by the round width min(w2, w3) of each station, face strips
    # along e_3 by the excess w2 - w3 where it exceeds 1e-3 of that station's width: here
    # 1.5e-3 of it at every station (kept everywhere, whatever the station's size)
    from hydrodynamics.drag import shape_strips

    L, a = 2.0, 1.0
    b = a * (1.0 - 1.5e-3)
    diamond = _octahedron(L, a, b)
    rho, cd, order = 1000.0, 1.2, 5
    strips = shape_strips(diamond, np.eye(3), np.zeros(3), rho=rho, drag_coefficient=cd,
                          order=order)
    section = diamond.sections(order)
    half = 0.5 * rho * cd
    axial = half * section.widths.min(axis=1) * section.weights
    excess = half * (section.widths[:, 0] - section.widths[:, 1]) * section.weights
    assert len(strips) == 2 * order
    np.testing.assert_allclose(strips.coef[:order], axial, rtol=1e-12)
    np.testing.assert_allclose(strips.coef[order:], excess, rtol=1e-9)
    e3 = diamond.principal_axes_S[:, 2]
    np.testing.assert_allclose(np.abs(strips.e_L[order:] @ e3), 1.0, rtol=1e-12)


def test_mesh_drag_of_a_body_whose_sections_turn_meets_each_sections_own_width():
    # two boxes end to end: 1 m wide 0.6 (y) by 0.2 (z), then 1 m wide 0.2 (y) by 0.4 (z);
    # e_2 is y (the wider on the whole), so the second half is wider along e_3 than along
    # e_2 and its excess w_3 - w_2 is a face strip normal to e_2. A flow along y meets the
    # z-extents (0.2 then 0.4 over 1 m each), one along z the y-extents (0.6 then 0.2):
    # exact with an even number of stations (as many in each half, symmetric weights)
    from hydrodynamics.drag import shape_strips, strip_forces

    turn = _joined(_box_mesh((1.0, 0.6, 0.2), (-0.5, 0.0, 0.0)),
                   _box_mesh((1.0, 0.2, 0.4), (0.5, 0.0, 0.0)), "turn")
    np.testing.assert_allclose(np.abs(turn.principal_axes_S), np.eye(3), atol=1e-12)
    rho, cd, speed = 1000.0, 1.2, 0.7
    strips = shape_strips(turn, np.eye(3), np.zeros(3), rho=rho, drag_coefficient=cd, order=4)
    for flow, extent in (((0.0, speed, 0.0), 0.2 + 0.4), ((0.0, 0.0, speed), 0.6 + 0.2)):
        force = strip_forces(strips, np.tile(flow, (len(strips), 1))).sum(axis=0)
        expected = 0.5 * rho * cd * extent * speed**2 * np.asarray(flow) / speed
        np.testing.assert_allclose(force, expected, rtol=1e-12, atol=1e-12)


def test_mesh_sections_read_every_edge_slot_of_the_faces():
    # the same diamond with its faces' vertices rotated (the same triangles, the same
    # orientation) so that an extreme edge of the x > 0 half sits in the same slot of
    # both its faces: (0, 2) first, (0, 5) second, (0, 3) third; a cut that skipped or
    # misread a slot would lose that extreme
    from hydrodynamics.mesh_shape import MeshShape

    L, a, b = 2.0, 1.0, 0.5
    base = _octahedron(L, a, b)
    faces = np.array([(0, 2, 4), (0, 4, 3), (3, 5, 0), (2, 0, 5),
                      (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)])
    rotated = MeshShape.from_arrays(base.vertices, faces, label="diamond")
    section = rotated.sections(5)
    scale = 1.0 - np.abs(section.s) / L
    np.testing.assert_allclose(section.widths, np.column_stack([2 * a * scale, 2 * b * scale]),
                               rtol=1e-12, atol=1e-12)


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
