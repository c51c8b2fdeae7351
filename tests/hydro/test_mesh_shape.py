"""Meshes as hydrodynamic shapes: primitives written as meshes give the primitives' values.

The meshes are generated with trimesh (an independent implementation of the volume
integrals). Tolerances are the meshes' own resolution: a box is exact (round-off);
an n-gon cylinder encloses ``n sin(2 pi / n) / (2 pi)`` of the circle's area (3e-5
relative for n = 512 and 1e-4 for n = 256); an icosphere of subdivision 5 encloses
5e-4 less than the sphere.
"""

import math

import numpy as np
import pytest
import trimesh

from hydrodynamics import Cuboid, Cylinder, HydrodynamicsError, Sphere
from hydrodynamics.drag import drag_wrench, shape_strips
from hydrodynamics.mesh_shape import MeshShape, mesh_volume_properties
from hydrodynamics.spatial import transform_inertia_to

RHO = 1025.0


def _mesh(tm: trimesh.Trimesh, label: str = "test") -> MeshShape:
    return MeshShape(np.asarray(tm.vertices), np.asarray(tm.faces), label)


def _random_pose(rng: np.random.Generator) -> np.ndarray:
    T = trimesh.transformations.random_rotation_matrix(rng.random(3))
    T[:3, 3] = rng.uniform(-0.3, 0.3, 3)
    return T


def test_box_mesh_equals_cuboid_exactly():
    size = (0.7, 0.5, 0.4)
    box = Cuboid(size)
    mesh = _mesh(trimesh.creation.box(extents=size))
    assert mesh.volume == pytest.approx(box.volume, rel=1e-13)
    np.testing.assert_allclose(mesh.center_of_buoyancy, 0.0, atol=1e-14)
    np.testing.assert_allclose(mesh.added_mass(RHO), box.added_mass(RHO),
                               rtol=1e-12, atol=1e-12 * RHO)
    assert mesh.equivalent_cylinder is None


def test_moved_box_mesh_gives_the_cuboid_at_its_placement():
    rng = np.random.default_rng(7)
    size = (0.3, 0.12, 0.2)
    T = _random_pose(rng)
    mesh = _mesh(trimesh.creation.box(extents=size, transform=T))
    np.testing.assert_allclose(mesh.center_of_buoyancy, T[:3, 3], atol=1e-13)
    expected = transform_inertia_to(Cuboid(size).added_mass(RHO), T[:3, :3], T[:3, 3])
    np.testing.assert_allclose(mesh.added_mass(RHO), expected, rtol=1e-9, atol=1e-9 * RHO)


@pytest.mark.parametrize(("radius", "length"), [(0.04, 0.05), (0.03, 0.4), (0.2, 0.1)])
def test_cylinder_mesh_equals_cylinder_to_resolution(radius, length):
    sections = 512
    polygon = sections * math.sin(2 * math.pi / sections) / (2 * math.pi)
    rng = np.random.default_rng(3)
    T = _random_pose(rng)
    mesh = _mesh(trimesh.creation.cylinder(radius=radius, height=length,
                                           sections=sections, transform=T))
    cyl = Cylinder(radius, length)
    assert mesh.volume == pytest.approx(cyl.volume * polygon, rel=1e-12)
    assert mesh.volume == pytest.approx(cyl.volume, rel=3e-5)
    np.testing.assert_allclose(mesh.center_of_buoyancy, T[:3, 3], atol=1e-12)
    assert mesh.equivalent_cylinder is not None
    assert mesh.equivalent_cylinder.length == pytest.approx(length, rel=1e-12)
    expected = transform_inertia_to(cyl.added_mass(RHO), T[:3, :3], T[:3, 3])
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(mesh.added_mass(RHO), expected, rtol=1e-4, atol=1e-4 * scale)


def test_sphere_mesh_equals_sphere_to_resolution():
    radius = 0.1
    tm = trimesh.creation.icosphere(subdivisions=5, radius=radius)
    tm.apply_translation((0.1, -0.2, 0.05))
    mesh = _mesh(tm)
    sphere = Sphere(radius)
    assert mesh.volume == pytest.approx(sphere.volume, rel=6e-4)
    np.testing.assert_allclose(mesh.center_of_buoyancy, (0.1, -0.2, 0.05), atol=1e-12)
    expected = transform_inertia_to(sphere.added_mass(RHO), np.eye(3), (0.1, -0.2, 0.05))
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(mesh.added_mass(RHO), expected, rtol=6e-4, atol=6e-4 * scale)


def test_volume_integrals_equal_trimesh_on_a_concave_mesh():
    rng = np.random.default_rng(11)
    a = trimesh.creation.box(extents=(0.4, 0.1, 0.1))
    b = trimesh.creation.box(extents=(0.1, 0.1, 0.3))
    b.apply_translation((0.15, 0.0, 0.2))
    tm = trimesh.util.concatenate([a, b])  # an L shape: two disjoint closed boxes
    tm.apply_transform(_random_pose(rng))
    volume, centroid, second = mesh_volume_properties(np.asarray(tm.vertices),
                                                      np.asarray(tm.faces))
    assert volume == pytest.approx(tm.volume, rel=1e-12)
    np.testing.assert_allclose(centroid, tm.center_mass, atol=1e-12)
    # trimesh's inertia at unit density about the centroid: trace(S) I - S
    expected = np.trace(second) * np.eye(3) - second
    np.testing.assert_allclose(tm.moment_inertia, expected, rtol=1e-9, atol=1e-15)


def test_cylinder_mesh_drag_equals_cylinder_strips():
    radius, length = 0.04, 0.3
    mesh = _mesh(trimesh.creation.cylinder(radius=radius, height=length, sections=512))
    kwargs = {"rho": RHO, "drag_coefficient": 1.1, "order": 8}
    s_mesh = shape_strips(mesh, np.eye(3), np.zeros(3), **kwargs)
    s_cyl = shape_strips(Cylinder(radius, length), np.eye(3), np.zeros(3), **kwargs)
    assert len(s_mesh) == len(s_cyl)  # round sections: no face strips
    rng = np.random.default_rng(5)
    for _ in range(5):
        nu = rng.normal(size=6)
        np.testing.assert_allclose(drag_wrench(s_mesh, nu), drag_wrench(s_cyl, nu),
                                   rtol=1e-4, atol=1e-6)


def test_flat_box_mesh_drag_sees_each_projected_width():
    # a plate 0.6 long (x), 0.3 wide (y), 0.05 thick (z): flow along z sees 0.6 x 0.3,
    # flow along y sees 0.6 x 0.05
    size = (0.6, 0.3, 0.05)
    mesh = _mesh(trimesh.creation.box(extents=size))
    strips = shape_strips(mesh, np.eye(3), np.zeros(3), rho=RHO, drag_coefficient=1.0, order=6)
    for axis, area in ((2, 0.6 * 0.3), (1, 0.6 * 0.05)):
        nu = np.zeros(6)
        nu[axis] = 1.0
        F = drag_wrench(strips, nu)
        assert F[axis] == pytest.approx(-0.5 * RHO * area, rel=1e-12)
        np.testing.assert_allclose(np.delete(F[:3], axis), 0.0, atol=1e-9)


def test_inward_faces_and_open_meshes_are_refused():
    tm = trimesh.creation.box(extents=(1, 1, 1))
    with pytest.raises(HydrodynamicsError, match="mesh 'inside': .*point inward"):
        MeshShape(np.asarray(tm.vertices), np.asarray(tm.faces)[:, ::-1], "inside")
    with pytest.raises(HydrodynamicsError, match="does not exist"):
        MeshShape(np.asarray(tm.vertices), np.asarray(tm.faces) + 100, "bad")
    with pytest.raises(HydrodynamicsError, match="non-finite"):
        v = np.asarray(tm.vertices).copy()
        v[0, 0] = np.nan
        MeshShape(v, np.asarray(tm.faces), "nan")


def test_sources_name_the_file_and_the_method():
    mesh = _mesh(trimesh.creation.cylinder(radius=0.1, height=0.5, sections=128), "link.stl")
    text = dict(mesh.sources)
    assert "link.stl" in text["volume"]
    assert "cylinder" in text["added mass"]
    box = dict(_mesh(trimesh.creation.box(extents=(1, 2, 3))).sources)
    assert "ellipsoid" in box["added mass"]


def test_projected_areas_of_a_sphere_and_a_box_mesh():
    np.testing.assert_allclose(Sphere(0.2).projected_areas, [math.pi * 0.04] * 3)
    import trimesh

    box = trimesh.creation.box(extents=(0.8, 0.3, 0.2))
    vertices, faces = np.asarray(box.vertices), np.asarray(box.faces)
    mesh = MeshShape.from_arrays(vertices, faces, label="box")
    assert isinstance(mesh, MeshShape) and mesh.label == "box"
    assert mesh.volume == pytest.approx(0.048, rel=1e-13)
    np.testing.assert_allclose(sorted(mesh.projected_areas), sorted([0.06, 0.16, 0.24]),
                               rtol=1e-12)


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


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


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


# ------------------------------------------------- shells (mesh_shells.py, issue 33)
def _trimesh_box(size, center=(0.0, 0.0, 0.0), inward=False):
    box = trimesh.creation.box(extents=size)
    box.apply_translation(center)
    if inward:
        box.invert()
    return box


def test_winding_numbers_are_one_inside_and_zero_outside():
    from hydrodynamics.mesh_shells import winding_numbers

    box = _trimesh_box((2, 2, 2))
    tri = np.asarray(box.triangles)
    w = winding_numbers(np.array([[0.0, 0, 0], [0.9, -0.9, 0.5], [1.5, 0, 0], [0, 0, 5]]), tri)
    np.testing.assert_allclose(w, [1, 1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(winding_numbers(np.array([[0.0, 0, 0]]), tri[:, ::-1]), -1,
                               atol=1e-12)


def test_orient_shells_refuses_an_open_surface_and_meshshape_an_inward_shell():
    from hydrodynamics.mesh_shells import orient_shells

    box = _trimesh_box((1, 1, 1))
    with pytest.raises(HydrodynamicsError, match="not a closed, consistently wound surface"):
        orient_shells(np.asarray(box.vertices), np.asarray(box.faces)[1:])
    both = trimesh.util.concatenate([box, _trimesh_box((0.5, 0.5, 0.5), (3, 0, 0), inward=True)])
    with pytest.raises(HydrodynamicsError, match=r"^mesh 'two': shell 2 of 2 \(12 triangles\): "
                                                 r"volume -0.125 m\^3: its faces point inward"):
        MeshShape(np.asarray(both.vertices), np.asarray(both.faces), "two")
    shells = orient_shells(np.asarray(both.vertices), np.asarray(both.faces))
    assert shells.turned == (2,) and shells.count == 2
    assert MeshShape(shells.vertices, shells.faces, "two").volume == pytest.approx(1.125)
