"""hydrodynamics.quadrature: Gauss-Legendre: integer orders only, nodes mapped in order."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.quadrature import gauss_legendre


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


@pytest.mark.parametrize("order", [2.5, True, 0, "3"])
def test_gauss_legendre_takes_integer_orders_only(order):
    assert _message(gauss_legendre, order, 0.0, 1.0) == (
        f"quadrature order must be an integer >= 1, got {order!r}")


def test_gauss_legendre_maps_its_nodes_in_order_onto_the_interval():
    nodes, weights = gauss_legendre(3, 2.0, 5.0)
    assert np.all(np.diff(nodes) > 0) and 2.0 < nodes[0] and nodes[-1] < 5.0
    np.testing.assert_allclose(weights.sum(), 3.0, rtol=1e-15)
    # exact for degree 5: the integral of x^5 over [2, 5] is (5^6 - 2^6) / 6
    np.testing.assert_allclose(weights @ nodes**5, (5.0**6 - 2.0**6) / 6.0, rtol=1e-13)
