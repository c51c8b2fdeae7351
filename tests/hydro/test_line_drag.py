"""Closed-form two-axis cuboid drag (eqs. 40.5-40.7): exact against scipy and the strips."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from hydrodynamics import Cuboid, HydrodynamicsError, drag_wrench, shape_strips
from hydrodynamics.line_drag import (
    SegmentSet,
    cuboid_segments,
    segment_wrenches,
    signed_square_moments,
)

RHO, CD = 1025.0, 1.05
HALF_RHO_CD = 0.5 * RHO * CD
finite = st.floats(-5.0, 5.0, allow_nan=False, allow_infinity=False)


def quad_moments(alpha, beta, h, tol):
    """K0, K1 by adaptive quadrature, told where u changes sign."""
    root = [-alpha / beta] if beta != 0.0 and abs(alpha) < abs(beta) * h else None
    out = []
    for power in (0, 1):
        with warnings.catch_warnings():  # the round-off notice when the tolerance is tight
            warnings.simplefilter("ignore", integrate.IntegrationWarning)
            value, _ = integrate.quad(lambda s, p=power: s**p * abs(alpha + beta * s)
                                      * (alpha + beta * s), -h, h, points=root,
                                      epsabs=tol, epsrel=1e-13, limit=200)
        out.append(value)
    return np.array(out)


@settings(max_examples=300, deadline=None)
@given(alpha=finite, beta=finite, h=st.floats(1e-3, 2.0))
def test_moments_equal_adaptive_quadrature(alpha, beta, h):
    exact = np.array(signed_square_moments(alpha, beta, h))
    scale = 2 * h * (abs(alpha) + abs(beta) * h) ** 2 * max(1.0, h)  # bounds |K0|, |K1|
    np.testing.assert_allclose(exact, quad_moments(alpha, beta, h, 1e-15 * scale), rtol=0,
                               atol=1e-13 * scale + 1e-300)


@pytest.mark.parametrize(("alpha", "beta", "h", "expected"), [
    (2.0, 0.0, 0.5, (4.0, 0.0)),          # uniform flow: 2h u|u|, no moment
    (-2.0, 0.0, 0.5, (-4.0, 0.0)),
    (0.0, 3.0, 1.0, (0.0, 4.5)),          # pure rotation: odd force, 2 beta^2 h^4 / 4
    (0.0, -3.0, 1.0, (0.0, -4.5)),
    (0.0, 0.0, 1.0, (0.0, 0.0)),
    (1.0, 1.0, 1.0, (8 / 3, 4 / 3)),      # root at the end: int_0^2 x^2, int (x-1) x^2
])
def test_moments_closed_forms(alpha, beta, h, expected):
    np.testing.assert_allclose(signed_square_moments(alpha, beta, h), expected, rtol=1e-15,
                               atol=1e-15)


def box_and_pose():
    box = Cuboid((0.7, 0.5, 0.4))
    angle = 0.4
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                  [0, 0, 1]]) @ np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    return box, R, np.array([0.1, -0.2, 0.05])


def exact_wrench(box, R, p, nu):
    segments = cuboid_segments(box, HALF_RHO_CD, R, p)
    return segment_wrenches(segments, np.zeros(len(segments), dtype=np.intp), nu[None])[0]


def strip_wrench(box, R, p, nu, order):
    strips = shape_strips(box, R, p, rho=RHO, drag_coefficient=CD, order=order,
                          cuboid_method="two_axis")
    return drag_wrench(strips, nu)


def test_without_a_sign_change_two_gauss_points_are_already_exact():
    # |u| u = +-u^2 is a polynomial of degree 2 (3 with the moment arm) on every line
    # when the flow does not change sign along it: Gauss-Legendre with 2 points is exact
    box, R, p = box_and_pose()
    nu = np.array([1.5, -1.2, 0.9, 0.2, -0.1, 0.15])
    np.testing.assert_allclose(exact_wrench(box, R, p, nu), strip_wrench(box, R, p, nu, 2),
                               rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_strips_converge_to_the_closed_form(seed):
    box, R, p = box_and_pose()
    nu = np.random.default_rng(seed).normal(size=6) * [0.05, 0.05, 0.05, 2.0, 2.0, 2.0]
    exact = exact_wrench(box, R, p, nu)
    scale = np.abs(exact).max()
    errors = [np.abs(strip_wrench(box, R, p, nu, n) - exact).max() / scale
              for n in (8, 64, 512)]
    assert errors[0] > 1e-9  # the kinks are inside: the strips are not exact
    assert errors[2] < errors[0] / 100
    assert errors[2] < 1e-6


def test_translation_along_a_face_normal_is_half_rho_cd_area_u2():
    box = Cuboid((0.7, 0.5, 0.4))
    for axis, area in ((0, 0.5 * 0.4), (1, 0.7 * 0.4), (2, 0.7 * 0.5)):
        nu = np.zeros(6)
        nu[axis] = 1.3
        wrench = exact_wrench(box, np.eye(3), np.zeros(3), nu)
        expected = np.zeros(6)
        expected[axis] = -HALF_RHO_CD * area * 1.3**2
        np.testing.assert_allclose(wrench, expected, rtol=1e-14, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(nu=st.lists(finite, min_size=6, max_size=6))
def test_closed_form_drag_only_dissipates(nu):
    box, R, p = box_and_pose()
    nu = np.array(nu)
    assert exact_wrench(box, R, p, nu) @ nu <= 1e-12 * (1 + np.abs(nu).max() ** 3)


def test_segments_of_several_bodies_and_bad_sets():
    box, R, p = box_and_pose()
    one = cuboid_segments(box, HALF_RHO_CD, R, p)
    both = SegmentSet.concatenate([one, one])
    nu = np.array([[0.3, 0.1, -0.2, 0.5, -0.3, 0.4], [-0.1, 0.2, 0.3, -0.4, 0.1, 0.2]])
    owners = np.repeat([0, 1], len(one))
    wrenches = segment_wrenches(both, owners, nu)
    for k in range(2):
        np.testing.assert_allclose(wrenches[k], exact_wrench(box, R, p, nu[k]), rtol=1e-14)
    assert len(SegmentSet.concatenate([])) == 0
    assert np.all(segment_wrenches(SegmentSet.empty(), owners[:0], nu) == 0.0)
    with pytest.raises(HydrodynamicsError, match="half_length"):
        SegmentSet(one.c_L, one.a_L, one.n_L, one.half_length[:2], one.coef, one.force_scale)
    with pytest.raises(HydrodynamicsError, match="a_L"):
        SegmentSet(one.c_L, one.a_L[:, :2], one.n_L, one.half_length, one.coef,
                   one.force_scale)


def test_bodies_carry_closed_form_lines_for_two_axis_boxes_only():
    from hydrodynamics import Cylinder, HydroBody, PlacedShape

    shapes = [PlacedShape(Cuboid((0.7, 0.5, 0.4)), np.eye(3), np.zeros(3)),
              PlacedShape(Cylinder(0.05, 0.4), np.eye(3), np.array([0.0, 0.0, 0.5]))]
    exact = HydroBody.from_shapes("b", shapes, rho=RHO)
    assert len(exact.segments) == 6 and len(exact.strips) == 8  # the cylinder's strips
    strips = HydroBody.from_shapes("b", shapes, rho=RHO, exact_lines=False, drag_order=4)
    assert len(strips.segments) == 0 and len(strips.strips) == 6 * 4 + 4
    face = HydroBody.from_shapes("b", shapes, rho=RHO, cuboid_method="face_integral",
                                 drag_order=4)
    assert len(face.segments) == 0 and len(face.strips) == 3 * 16 + 4
    nu = np.array([0.3, -0.2, 0.1, 0.6, -0.4, 0.5])
    owner = np.zeros(6, dtype=np.intp)
    np.testing.assert_allclose(
        segment_wrenches(exact.segments, owner, nu[None])[0],
        exact_wrench(Cuboid((0.7, 0.5, 0.4)), np.eye(3), np.zeros(3), nu) * 1.05 / CD)


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


def test_segment_set_with_a_scalar_center_is_refused():
    message = _message(SegmentSet, c_L=np.float64(0.0), a_L=np.zeros((1, 3)),
                       n_L=np.zeros((1, 3)), half_length=np.ones(1), coef=np.ones(1),
                       force_scale=np.ones(1))
    assert message == "SegmentSet.c_L must have shape (N, 3)"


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
