"""Strip-theory drag (eqs. 40.3-40.8): analytic values, dissipation, quadrature convergence."""

import re

import numpy as np
import pytest
from scipy import integrate

from hydrodynamics import (
    Cuboid,
    Cylinder,
    HydrodynamicsError,
    Sphere,
    drag_wrench,
    shape_strips,
)
from hydrodynamics.drag import StripSet
from hydrodynamics.line_drag import SegmentSet

RHO = 1025.0
EYE = np.eye(3)


def strips(shape, order=8, cd=1.1, method="two_axis", R=EYE, p=np.zeros(3)):
    return shape_strips(shape, R, p, rho=RHO, drag_coefficient=cd, order=order,
                        cuboid_method=method)


@pytest.mark.parametrize("order", [1, 3, 8])
def test_cylinder_cross_flow_drag_is_half_rho_cd_2rl_u2(order):
    cyl = Cylinder(radius=0.04, length=0.3)
    U = 1.7
    # body moves along +x (normal to its z axis) in still water: drag along -x
    F = drag_wrench(strips(cyl, order), np.array([U, 0, 0, 0, 0, 0]))
    expected = 0.5 * RHO * 1.1 * (2 * 0.04 * 0.3) * U**2
    np.testing.assert_allclose(F, [-expected, 0, 0, 0, 0, 0], rtol=1e-13, atol=1e-12)


def test_cylinder_has_no_axial_drag():
    F = drag_wrench(strips(Cylinder(0.05, 0.2)), np.array([0, 0, 2.0, 0, 0, 0]))
    np.testing.assert_allclose(F, 0.0, atol=1e-14)


def test_sphere_drag():
    s = Sphere(0.1)
    nu = np.array([0.3, -0.4, 1.2, 0.5, 0.1, 2.0])  # rotation does not matter at the center
    F = drag_wrench(strips(s, cd=0.47), nu)
    speed = np.linalg.norm(nu[:3])
    np.testing.assert_allclose(F[:3], -0.5 * RHO * 0.47 * np.pi * 0.01 * speed * nu[:3])
    np.testing.assert_allclose(F[3:], 0.0, atol=1e-14)


@pytest.mark.parametrize("method", ["two_axis", "face_integral"])
def test_cuboid_translation_drag_on_each_face(method):
    box = Cuboid((0.7, 0.5, 0.4))
    for axis, area in zip(range(3), box.projected_areas):
        nu = np.zeros(6)
        nu[axis] = -0.8
        F = drag_wrench(strips(box, 6, 1.05, method), nu)
        expected = np.zeros(6)
        expected[axis] = 0.5 * RHO * 1.05 * area * 0.8**2
        np.testing.assert_allclose(F, expected, rtol=1e-13, atol=1e-12)


def test_cuboid_yaw_rotation_moment_matches_closed_form():
    """Pure yaw rate r: faces normal to y see U_y = -r x; moment -1/2 rho C_D h r|r| l^4/32 x2."""
    length, w, h = 0.7, 0.5, 0.4
    box = Cuboid((length, w, h))
    r = 1.3
    F = drag_wrench(strips(box, 64, 1.0, "face_integral"), np.array([0, 0, 0, 0, 0, r]))
    # face normal y: int_{-l/2}^{l/2} x * (-|r x| r x) h dx = -r|r| h l^4 / 32
    # face normal x: int_{-w/2}^{w/2} -(y) * (|r y| r y) ... same form with w
    expected = -0.5 * RHO * 1.0 * r * abs(r) * h * (length**4 + w**4) / 32.0
    assert F[5] == pytest.approx(expected, rel=1e-4)
    two_axis = drag_wrench(strips(box, 64, 1.0, "two_axis"), np.array([0, 0, 0, 0, 0, r]))
    assert two_axis[5] == pytest.approx(expected, rel=1e-4)
    np.testing.assert_allclose(F[:5], 0.0, atol=1e-12)


def test_drag_on_current_equals_drag_on_motion():
    """Drag depends on the relative velocity only (strips receive nu_r)."""
    cyl = Cylinder(0.05, 0.3)
    s = strips(cyl, 16, method="two_axis", R=np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]),
               p=np.array([0.15, 0.0, 0.0]))
    nu = np.array([0.2, -0.5, 0.3, 0.4, -0.7, 0.9])
    np.testing.assert_allclose(drag_wrench(s, nu), -drag_wrench(s, -nu), rtol=1e-14)


@pytest.mark.slow
@pytest.mark.parametrize(
    "shape, method",
    [
        (Cylinder(0.04, 0.3), "two_axis"),
        (Cuboid((0.7, 0.5, 0.5)), "two_axis"),
        (Cuboid((0.7, 0.5, 0.5)), "face_integral"),
        (Sphere(0.2), "two_axis"),
    ],
)
def test_drag_only_dissipates(shape, method):
    rng = np.random.default_rng(5)
    s = strips(shape, 8, 1.1, method, R=np.linalg.qr(rng.normal(size=(3, 3)))[0] * [1, 1, 1],
               p=rng.normal(size=3) * 0.1)
    for _ in range(2000):
        nu = rng.normal(size=6) * rng.uniform(0.01, 3.0, size=6)
        F = drag_wrench(s, nu)
        assert F @ nu <= 1e-12 * np.abs(F) @ np.abs(nu)


def test_bad_arguments():
    with pytest.raises(HydrodynamicsError, match="drag method"):
        strips(Cuboid((1, 1, 1)), method="exact")
    with pytest.raises(HydrodynamicsError, match="quadrature order"):
        strips(Cylinder(0.1, 0.1), order=0)
    with pytest.raises(HydrodynamicsError, match="drag coefficient"):
        strips(Cylinder(0.1, 0.1), cd=-1.0)


# ---------------------------------------------------------------- convergence
NU = np.array([0.3, -0.2, 0.25, 0.9, 1.4, -1.1])  # kinks inside every strip family


def _normal_speed_force(U, e, kind):
    un = U @ e
    if kind == "axis":
        perp = U - un * e
    else:
        perp = un * e
    return np.linalg.norm(perp) * perp


def _quad_vec(f, lo, hi, epsrel=1e-12, points=None):
    return integrate.quad_vec(f, lo, hi, epsabs=1e-13, epsrel=epsrel, limit=400,
                              points=points)[0]


def _wrench_density(r, nu, e, kind, width, cd):
    """[dF; r x dF] per unit length (or area when width is 1) at point r."""
    U = -(nu[:3] + np.cross(nu[3:], r))
    dF = 0.5 * RHO * cd * width * _normal_speed_force(U, e, kind)
    return np.concatenate([dF, np.cross(r, dF)])


def cylinder_reference(cyl, nu, cd):
    """scipy.integrate.quad_vec of eq. 40.8 for a cylinder along z centered at the origin."""
    half = cyl.length / 2
    return _quad_vec(lambda z: _wrench_density(z * EYE[2], nu, EYE[2], "axis",
                                               2 * cyl.radius, cd), -half, half)


def cuboid_reference(box, nu, cd, method):
    """scipy.integrate.quad_vec of eqs. 40.5-40.7 (two_axis) or of the face integral."""
    size = np.array(box.size)
    total = np.zeros(6)
    for n_axis, (a, c) in enumerate(((1, 2), (0, 2), (0, 1))):
        e = EYE[n_axis]
        if method == "two_axis":
            for along, across in ((a, c), (c, a)):
                w = _quad_vec(lambda s: _wrench_density(s * EYE[along], nu, e, "normal",
                                                        size[across], cd),
                              -size[along] / 2, size[along] / 2)
                total += np.concatenate([0.5 * w[:3], w[3:]])  # eq. 40.7
        else:
            def inner(s):
                # U . e is linear in t: tell quad_vec where it changes sign (the kink)
                def normal_speed(t):
                    return -(nu[:3] + np.cross(nu[3:], s * EYE[a] + t * EYE[c])) @ e

                u0, slope = normal_speed(0.0), normal_speed(1.0) - normal_speed(0.0)
                kink = [-u0 / slope] if slope != 0 and abs(u0 / slope) < size[c] / 2 else None
                return _quad_vec(lambda t: _wrench_density(s * EYE[a] + t * EYE[c], nu, e,
                                                           "normal", 1.0, cd),
                                 -size[c] / 2, size[c] / 2, epsrel=1e-11, points=kink)

            total += _quad_vec(inner, -size[a] / 2, size[a] / 2, epsrel=1e-10)
    return total


def relative_errors(shape, reference, method, orders, nu=NU):
    scale = np.abs(reference).max()
    return [np.abs(drag_wrench(strips(shape, n, 1.1, method), nu) - reference).max() / scale
            for n in orders]


def assert_converges(errors, final):
    assert errors[-1] < final
    assert errors[3] < errors[0] / 10
    # the kinks make convergence algebraic and not monotone; it must not diverge
    assert all(e2 < 3 * e1 + 1e-12 for e1, e2 in zip(errors, errors[1:]))


def test_cylinder_quadrature_converges_to_scipy_quad():
    cyl = Cylinder(0.04, 0.3)
    nu = NU * [1, 1, 1, 4, 4, 4]
    ref = cylinder_reference(cyl, nu, 1.1)
    errors = relative_errors(cyl, ref, "two_axis", [2, 4, 8, 16, 32, 64], nu)
    assert_converges(errors, 1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["two_axis", "face_integral"])
def test_cuboid_quadrature_converges_to_scipy(method):
    box = Cuboid((0.7, 0.5, 0.5))
    ref = cuboid_reference(box, NU, 1.1, method)
    errors = relative_errors(box, ref, method, [2, 4, 8, 16, 32, 64])
    assert_converges(errors, 1e-5)


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


# -------------------------------------------------------------- strip sets
def _strip_set(n: int = 2, **override) -> dict:
    fields = dict(r_L=np.zeros((n, 3)), e_L=np.tile([1.0, 0.0, 0.0], (n, 1)),
                  alpha=np.ones(n), beta=np.zeros(n), coef=np.ones(n), force_scale=np.ones(n))
    fields.update(override)
    return fields


def test_strip_set_vectors_need_their_shape():
    # the number of strips is r_L's: e_L must match it, and both must be (n, 3)
    assert _message(StripSet, **_strip_set(e_L=np.zeros((3, 3)))) == (
        "StripSet.e_L must have shape (2, 3)")
    assert _message(StripSet, **_strip_set(r_L=np.zeros((2, 2)))) == (
        "StripSet.r_L must have shape (2, 3)")


@pytest.mark.parametrize("name", ["alpha", "beta", "coef", "force_scale"])
def test_strip_set_scalars_need_their_shape(name):
    assert _message(StripSet, **_strip_set(**{name: np.ones(3)})) == (
        f"StripSet.{name} must have shape (2,)")


def test_strip_and_segment_sets_are_read_only():
    strips = StripSet(**_strip_set())
    for name in ("r_L", "e_L", "alpha", "beta", "coef", "force_scale"):
        assert not getattr(strips, name).flags.writeable, name
    segments = SegmentSet(c_L=np.zeros((1, 3)), a_L=np.array([[1.0, 0, 0]]),
                          n_L=np.array([[0, 0, 1.0]]), half_length=np.ones(1), coef=np.ones(1),
                          force_scale=np.ones(1))
    for name in ("c_L", "a_L", "n_L", "half_length", "coef", "force_scale"):
        assert not getattr(segments, name).flags.writeable, name


def test_shape_strips_default_method_is_two_axis_and_names_its_arguments():
    box = Cuboid((0.3, 0.2, 0.1))
    default = shape_strips(box, np.eye(3), np.zeros(3), rho=1025.0, drag_coefficient=1.0,
                           order=2)
    explicit = shape_strips(box, np.eye(3), np.zeros(3), rho=1025.0, drag_coefficient=1.0,
                            order=2, cuboid_method="two_axis")
    np.testing.assert_array_equal(default.r_L, explicit.r_L)
    np.testing.assert_array_equal(default.coef, explicit.coef)
    for kwargs, word in (({"rho": -1.0, "drag_coefficient": 1.0}, "rho"),
                         ({"rho": 1025.0, "drag_coefficient": 0.0}, "drag coefficient")):
        message = _message(shape_strips, box, np.eye(3), np.zeros(3), order=2, **kwargs)
        assert re.match(rf"{word} must be finite and > 0", message), message
    assert _message(shape_strips, "box", np.eye(3), np.zeros(3), rho=1025.0,
                    drag_coefficient=1.0, order=2) == "no drag model for shape 'box'"
