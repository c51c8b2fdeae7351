"""Validation helpers for the actuation dataclasses (private)."""

from __future__ import annotations

import math
from typing import Any

from uvms_pin.actuation.errors import ActuationError

__all__ = ["number", "positive", "nonnegative", "angle_range", "name"]


def number(owner: str, field: str, value: Any, joint: str | None = None) -> float:
    """``value`` as a finite float, or an ActuationError naming ``owner.field``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ActuationError(f"{owner}.{field} must be a number, got {value!r}",
                             joint=joint) from None
    if not math.isfinite(x):
        raise ActuationError(f"{owner}.{field} must be finite, got {value!r}", joint=joint)
    return x


def positive(owner: str, field: str, value: Any, joint: str | None = None) -> float:
    """``value`` as a finite float > 0."""
    x = number(owner, field, value, joint)
    if x <= 0.0:
        raise ActuationError(f"{owner}.{field} must be > 0, got {value!r}", joint=joint)
    return x


def nonnegative(owner: str, field: str, value: Any, joint: str | None = None) -> float:
    """``value`` as a finite float >= 0."""
    x = number(owner, field, value, joint)
    if x < 0.0:
        raise ActuationError(f"{owner}.{field} must be >= 0, got {value!r}", joint=joint)
    return x


def angle_range(owner: str, field: str, value: Any, joint: str | None = None
                ) -> tuple[float, float]:
    """``value`` as a (lower, upper) pair of finite angles [rad] with lower < upper."""
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ActuationError(f"{owner}.{field} must be (lower, upper) [rad], got {value!r}",
                             joint=joint) from None
    lo = number(owner, f"{field}[0]", lo, joint)
    hi = number(owner, f"{field}[1]", hi, joint)
    if not lo < hi:
        raise ActuationError(f"{owner}.{field} needs lower < upper, got ({lo!r}, {hi!r}) rad",
                             joint=joint)
    return lo, hi


def name(owner: str, field: str, value: Any) -> str:
    """``value`` as a non-empty string."""
    if not isinstance(value, str) or not value:
        raise ActuationError(f"{owner}.{field} must be a non-empty string, got {value!r}")
    return value
