"""Shapes: volumes, areas and added mass against closed forms and Lamb's tables."""

import math

import numpy as np
import pytest

from hydrodynamics import Cuboid, Cylinder, HydrodynamicsError, Sphere
from hydrodynamics.ellipsoid import ellipsoid_added_mass, lamb_integrals

RHO = 1025.0


def test_lamb_integrals_sum_to_two_and_sphere_values():
    for axes in [(1, 1, 1), (3, 1, 0.5), (0.2, 2, 1.1)]:
        assert sum(lamb_integrals(*axes)) == pytest.approx(2.0, rel=1e-13)
    np.testing.assert_allclose(lamb_integrals(2, 2, 2), [2 / 3] * 3, rtol=1e-14)


def test_prolate_spheroid_matches_lamb_k_factors():
    """Lamb (1932) section 373 table, L/D = 5: k1 = 0.059, k2 = 0.895, k' = 0.700."""
    a, b = 5.0, 1.0
    M = ellipsoid_added_mass(a, b, b, 1.0)
    V = 4 / 3 * math.pi * a * b * b
    assert M[0, 0] / V == pytest.approx(0.0591, abs=2e-4)
    assert M[1, 1] / V == pytest.approx(0.8943, abs=2e-4)
    assert M[2, 2] == pytest.approx(M[1, 1])
    I_body = V * (a * a + b * b) / 5  # moment of inertia of displaced fluid about y
    assert M[4, 4] / I_body == pytest.approx(0.6999, abs=2e-4)
    assert M[3, 3] == 0.0  # rotation about the symmetry axis


def test_sphere_added_mass():
    s = Sphere(0.3)
    np.testing.assert_allclose(np.diag(s.added_mass(RHO)),
                               [0.5 * RHO * s.volume] * 3 + [0, 0, 0])
    assert s.volume == pytest.approx(4 / 3 * math.pi * 0.027)


def test_cylinder_added_mass_strip_theory():
    r, L = 0.04, 0.3
    M = Cylinder(r, L).added_mass(RHO)
    transverse = RHO * math.pi * r * r * L
    assert M[0, 0] == pytest.approx(transverse)
    assert M[1, 1] == pytest.approx(transverse)
    assert M[3, 3] == pytest.approx(transverse * L * L / 12)
    assert M[4, 4] == pytest.approx(transverse * L * L / 12)
    assert M[5, 5] == 0.0
    # axial: equivalent spheroid (semi-axes r, r, L/2), a mass of the order of rho r^2 L
    spheroid = ellipsoid_added_mass(r, r, L / 2, RHO)
    assert M[2, 2] == spheroid[2, 2]
    assert 0.0 < M[2, 2] < transverse
    np.testing.assert_array_equal(M, np.diag(np.diag(M)))


def test_cuboid_added_mass_is_equal_volume_ellipsoid():
    box = Cuboid((0.7, 0.5, 0.5))
    M = box.added_mass(RHO)
    s = (6 / math.pi) ** (1 / 3)
    np.testing.assert_allclose(M, ellipsoid_added_mass(0.35 * s, 0.25 * s, 0.25 * s, RHO))
    # equal volume: 4/3 pi abc == lx ly lz
    assert 4 / 3 * math.pi * (0.35 * s) * (0.25 * s) ** 2 == pytest.approx(box.volume)
    cube = Cuboid((1, 1, 1)).added_mass(RHO)
    assert cube[0, 0] == pytest.approx(0.5 * RHO)  # a sphere of the cube's volume


def test_projected_areas():
    np.testing.assert_allclose(Cuboid((0.7, 0.5, 0.4)).projected_areas, [0.2, 0.28, 0.35])
    np.testing.assert_allclose(Cylinder(0.1, 0.5).projected_areas, [0.1, 0.1, math.pi * 0.01])


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Cuboid((1, 0, 1)), "ly"),
        (lambda: Cylinder(-1, 1), "radius"),
        (lambda: Cylinder(1, float("nan")), "length"),
        (lambda: Sphere(0), "radius"),
        (lambda: Cuboid((1, 1)), "3 entries"),
    ],
)
def test_invalid_shapes(make, match):
    with pytest.raises(HydrodynamicsError, match=match):
        make()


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
