"""Bad states get a StateError naming the argument, never a Pinocchio traceback."""

import numpy as np
import pytest

from uvms_pin import StateError


def test_wrong_shapes(bundled):
    q, v = bundled.neutral(), np.zeros(bundled.nv)
    with pytest.raises(StateError, match=r"q must have shape \(11,\), got \(10,\)"):
        bundled.mass_matrix(q[:-1])
    with pytest.raises(StateError, match=r"v must have shape \(10,\)"):
        bundled.nonlinear_effects(q, np.zeros(3))
    with pytest.raises(StateError, match=r"tau must have shape \(10,\)"):
        bundled.forward_dynamics(q, v, np.zeros((2, 10)))
    with pytest.raises(StateError, match=r"a must have shape"):
        bundled.inverse_dynamics(q, v, np.zeros(11))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_values(bundled, bad):
    q, v = bundled.neutral(), np.zeros(bundled.nv)
    v[7] = bad
    with pytest.raises(StateError, match=r"v has non-finite entries at indices \[7\]"):
        bundled.forward_dynamics(q, v, np.zeros(bundled.nv))
    q[0] = bad
    with pytest.raises(StateError, match=r"q has non-finite entries at indices \[0\]"):
        bundled.mass_matrix(q)


def test_non_numeric(bundled):
    with pytest.raises(StateError, match="q must be an array of 11 numbers"):
        bundled.mass_matrix(["a"] * 11)


def test_quaternion_far_from_unit_is_refused(bundled):
    q = bundled.neutral()
    q[3:7] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(StateError, match=r"quaternion.*unit norm, got norm 2"):
        bundled.mass_matrix(q)


def test_quaternion_near_unit_is_normalized(bundled):
    q = bundled.neutral()
    q[6] = 1.0 + 1e-8
    M = bundled.mass_matrix(q)
    np.testing.assert_allclose(M, bundled.mass_matrix(bundled.neutral()), rtol=1e-12, atol=1e-12)


def test_inputs_are_not_modified(bundled):
    q = bundled.neutral()
    q[6] = 1.0 + 1e-8
    before = q.copy()
    bundled.mass_matrix(q)
    np.testing.assert_array_equal(q, before)


def test_wxyz_identity_is_a_valid_xyzw_roll_of_180_deg(bundled):
    """docs/conventions.md: [1, 0, 0, 0] read as xyzw is a 180 deg roll, so it is accepted."""
    q = bundled.neutral()
    q[3:7] = [1.0, 0.0, 0.0, 0.0]
    q = bundled.check_configuration(q)
    np.testing.assert_array_equal(q[3:7], [1.0, 0.0, 0.0, 0.0])
    kin = bundled.body_kinematics(q, np.zeros(bundled.nv))
    np.testing.assert_allclose(kin.R_WL[0], np.diag([1.0, -1.0, -1.0]), atol=1e-15)
