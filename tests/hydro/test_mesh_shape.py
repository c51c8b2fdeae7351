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
