"""hydrodynamics.spatial: cross products and skew matrices broadcast over stacks of vectors."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics.spatial import cross, skew


# ------------------------------------------------------------------ spatial
def test_cross_and_skew_broadcast_over_stacks():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(4, 3)), rng.normal(size=3)
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), rtol=1e-15)
    np.testing.assert_allclose(cross(b, a), np.cross(b, a), rtol=1e-15)
    W = skew(a)
    assert W.shape == (4, 3, 3)
    np.testing.assert_allclose(W @ b, np.cross(a, b), rtol=1e-15)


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
