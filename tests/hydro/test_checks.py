"""What the mutmut run of this session found untested in _checks.py, fluid.py, drag.py,
line_drag.py and spatial.py (issue 19 item 6, docs/testing.md).

The validators name their argument and keep their prefix (``where``), take their
documented shapes and only those, set their tolerance where the docstring says (1e-9
of the largest entry, with a floor for a tiny matrix), return read-only arrays; ``Fluid``
stores converted values, keeps its fields through ``with_current`` and hashes by value;
the strip and segment sets check their shapes and are read-only; the cross product and
the skew matrix broadcast over stacks.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from hydrodynamics import Fluid
from hydrodynamics._checks import (
    bounded_positive,
    damping_matrix,
    finite_vector,
    positive,
    quadratic_damping_matrix,
    rotation_matrix,
)
from hydrodynamics.drag import StripSet, shape_strips
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.line_drag import SegmentSet
from hydrodynamics.shapes import Cuboid
from hydrodynamics.spatial import cross, skew


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


# ------------------------------------------------------------------- _checks
def test_positive_names_a_non_number_and_refuses_zero():
    assert _message(positive, "mass", "heavy", "link 'a': ") == (
        "link 'a': mass must be a number, got 'heavy'")
    assert _message(positive, "mass", 0.0) == "mass must be finite and > 0, got 0.0"


def test_bounded_positive_keeps_the_prefix_and_shows_a_unit_only_when_given():
    assert _message(bounded_positive, "size", 3.0, 1.0, 2.0) == (
        "size must lie in [1, 2], got 3.0")
    assert _message(bounded_positive, "size", 3.0, 1.0, 2.0, unit="m") == (
        "size must lie in [1, 2] m, got 3.0")
    assert _message(bounded_positive, "size", -1.0, 1.0, 2.0, "box: ") == (
        "box: size must be finite and > 0, got -1.0")


def test_finite_vector_flattens_a_column():
    out = finite_vector("p", [[1.0], [2.0], [3.0]], 3)
    assert out.shape == (3,)
    np.testing.assert_array_equal(out, [1.0, 2.0, 3.0])


def _rotation_with_det_below_one() -> np.ndarray:
    rng = np.random.default_rng(5)
    for _ in range(1000):
        q, r = np.linalg.qr(rng.normal(size=(3, 3)))
        R = q * np.sign(np.diag(r))
        if np.linalg.det(R) < 0:
            R[:, 0] = -R[:, 0]
        if np.linalg.det(R) < 1.0:
            return R
    raise AssertionError("no rotation with a computed determinant below 1")


def test_rotation_matrix_shape_tolerance_and_read_only():
    assert _message(rotation_matrix, "R_LS", np.eye(2), "shape: ") == (
        "shape: R_LS must be a finite 3x3 matrix")
    R = _rotation_with_det_below_one()
    out = rotation_matrix("R", R)  # a proper rotation whose det rounds below 1
    assert not out.flags.writeable
    off = np.eye(3)
    off[0, 1] = off[1, 0] = 2.5e-9  # R^T R off the identity by 5e-9 > 1e-9 (not 1e-8)
    assert _message(rotation_matrix, "R", off) == "R is not a proper rotation matrix"


@pytest.mark.parametrize("shape", [(6,), (1, 6), (6, 1)])
def test_damping_matrix_takes_a_diagonal_as_a_row_column_or_vector(shape):
    D = damping_matrix("D_L", np.arange(1.0, 7.0).reshape(shape), dissipative=True)
    np.testing.assert_array_equal(D, np.diag(np.arange(1.0, 7.0)))
    assert not D.flags.writeable


@pytest.mark.parametrize("shape", [(2, 3), (3, 2), (4, 9), (9, 4), (2, 18)])
def test_damping_matrix_refuses_other_shapes_of_6_or_36(shape):
    size = int(np.prod(shape))
    message = _message(damping_matrix, "D_L", np.ones(size).reshape(shape), dissipative=False)
    assert message == ("D_L must be 6 (diagonal) or 36 (row-major 6x6) numbers, got shape "
                       f"{shape}")


def test_damping_matrix_names_a_non_number():
    assert _message(damping_matrix, "D_L", "lots", dissipative=True) == (
        "D_L must be 6 or 36 numbers, got 'lots'")
    np.testing.assert_array_equal(damping_matrix("D_L", np.ones(36), dissipative=True),
                                  np.ones((6, 6)))


def test_damping_matrix_tolerance_is_relative_to_its_largest_entry():
    # smallest eigenvalue of the symmetric part -0.4e-9 of the largest entry: accepted;
    # -2e-9: refused, at any scale (1e3 and 1e-12)
    for scale in (1e3, 1e-12):
        accepted = np.diag([1.0, 1.0, 1.0, 1.0, 1.0, -0.4e-9]) * scale
        damping_matrix("D_L", accepted, dissipative=True)
        refused = np.diag([1.0, 1.0, 1.0, 1.0, 1.0, -2e-9]) * scale
        message = _message(damping_matrix, "D_L", refused, dissipative=True)
        assert message.startswith("D_L must be dissipative (positive = dissipative)")


def test_quadratic_damping_names_its_argument_and_the_entry():
    Q = np.diag([1.0, 2.0, -1.0, 1.0, 1.0, 1.0])
    assert _message(quadratic_damping_matrix, "Q", Q, "link 'a': ") == (
        "link 'a': Q diagonal must be >= 0 (positive = dissipative), got -1.0 at (2, 2)")
    assert _message(quadratic_damping_matrix, "Q_x", np.ones(5)).startswith("Q_x must be 6")


def _bounded_by(row_sum: float, column_sum: float, diagonal: float, k: int = 3) -> np.ndarray:
    """A Q whose entry k has the given off-diagonal row and column sums."""
    Q = np.diag(np.full(6, 100.0))
    Q[k, k] = diagonal
    j = (k + 1) % 6
    Q[k, j] = row_sum
    Q[j, k] = column_sum
    return Q


def test_quadratic_damping_bound_is_a_third_of_the_row_and_two_thirds_of_the_column():
    # bound = 3/3 + 2 * 3 / 3 = 3: a diagonal of 2.9 is refused, 3.0 accepted (the
    # neighbouring entry j has 100 on its diagonal, far above its own bound)
    message = _message(quadratic_damping_matrix, "Q", _bounded_by(3.0, 3.0, 2.9))
    assert message.startswith("Q off-diagonal entries too large to be surely dissipative: "
                              "Q[3, 3] = 2.9 < (1/3) row + (2/3) column off-diagonal sum = 3")
    quadratic_damping_matrix("Q", _bounded_by(3.0, 3.0, 3.0))


def test_quadratic_damping_bound_tolerance_scales_with_the_matrix():
    for scale in (1e-12, 1e3):
        quadratic_damping_matrix("Q", _bounded_by(3.0, 3.0, 3.0 - 1e-10) * scale)
        with pytest.raises(HydrodynamicsError):
            quadratic_damping_matrix("Q", _bounded_by(3.0, 3.0, 3.0 - 1e-6) * scale)


# --------------------------------------------------------------------- Fluid
def test_fluid_stores_converted_values_and_names_its_fields():
    fluid = Fluid(rho=1000, g=9, current=[1, 0, 0])
    assert type(fluid.rho) is float and type(fluid.g) is float
    assert isinstance(fluid.current, np.ndarray) and fluid.current.dtype == np.float64
    assert _message(Fluid, rho=-1.0) == "Fluid: rho (fluid density) must be finite and > 0, " \
                                        "got -1.0"
    assert _message(Fluid, g=-1.0) == "Fluid: g (gravity) must be finite and >= 0, got -1.0"
    assert _message(Fluid, current=(0.0, np.nan, 0.0)) == (
        "Fluid: current (v_c_W) must be finite, got [0.0, nan, 0.0]")


def test_with_current_keeps_the_density_and_gravity():
    fluid = Fluid(rho=1000.0, g=9.81).with_current((0.2, -0.1, 0.0))
    assert (fluid.rho, fluid.g) == (1000.0, 9.81)
    np.testing.assert_array_equal(fluid.current, [0.2, -0.1, 0.0])


def test_fluid_hash_follows_its_value():
    assert hash(Fluid(current=(0.1, 0.0, 0.0))) == hash(Fluid(current=[0.1, 0, 0]))
    assert len({hash(Fluid()), hash(Fluid(rho=1000.0)), hash(Fluid(g=9.81)),
                hash(Fluid(current=(0.1, 0.0, 0.0)))}) == 4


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


def test_segment_set_with_a_scalar_center_is_refused():
    message = _message(SegmentSet, c_L=np.float64(0.0), a_L=np.zeros((1, 3)),
                       n_L=np.zeros((1, 3)), half_length=np.ones(1), coef=np.ones(1),
                       force_scale=np.ones(1))
    assert message == "SegmentSet.c_L must have shape (N, 3)"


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


# ------------------------------------------------------------------ spatial
def test_cross_and_skew_broadcast_over_stacks():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(4, 3)), rng.normal(size=3)
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), rtol=1e-15)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), rtol=1e-15)
    W = skew(a)
    assert W.shape == (4, 3, 3)
    np.testing.assert_allclose(W @ b, np.cross(a, b), rtol=1e-15)
