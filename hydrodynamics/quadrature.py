"""Gauss-Legendre quadrature on an interval."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from hydrodynamics.errors import HydrodynamicsError

__all__ = ["gauss_legendre"]


@lru_cache(maxsize=64)
def _nodes(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    x, w = np.polynomial.legendre.leggauss(order)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def gauss_legendre(
    order: int, lower: float, upper: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Nodes and weights of the ``order``-point Gauss-Legendre rule on [lower, upper].

    Args:
        order: Number of nodes, >= 1.
        lower: Lower bound of the interval.
        upper: Upper bound of the interval.

    Returns:
        ``(nodes, weights)``, each of shape (order,); the weights sum to
        ``upper - lower``.
    """
    if not isinstance(order, (int, np.integer)) or isinstance(order, bool) or order < 1:
        raise HydrodynamicsError(f"quadrature order must be an integer >= 1, got {order!r}")
    x, w = _nodes(int(order))
    half = 0.5 * (upper - lower)
    return 0.5 * (upper + lower) + half * x, half * w
