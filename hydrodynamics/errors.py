"""Root exception of the :mod:`hydrodynamics` package."""

from __future__ import annotations

__all__ = ["HydrodynamicsError"]


class HydrodynamicsError(ValueError):
    """Invalid physical parameter or input (non-positive size, non-finite value...)."""
