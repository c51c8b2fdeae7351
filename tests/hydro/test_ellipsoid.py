"""hydrodynamics.ellipsoid: a near-spheroid's rotational added inertia: scaling, limit."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics.ellipsoid import ellipsoid_added_mass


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
