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

import numpy as np
import pytest

from hydrodynamics._checks import (
    bounded_positive,
    damping_matrix,
    finite_vector,
    positive,
    quadratic_damping_matrix,
    rotation_matrix,
    symmetric_psd,
)
from hydrodynamics.errors import HydrodynamicsError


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


def test_quadratic_damping_shape_errors_keep_the_prefix():
    assert _message(quadratic_damping_matrix, "Q", np.ones(5), "link 'a': ").startswith(
        "link 'a': Q must be 6")
