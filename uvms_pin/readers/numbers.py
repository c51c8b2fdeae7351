"""The number grammar of URDF files: exactly the texts urdfdom accepts.

Pinocchio reads a URDF with urdfdom, which converts every number with
``urdf::strToDouble`` (urdfdom_headers ``urdf_model/utils.h``): a
``std::stringstream`` imbued with the classic "C" locale, ``ss >> value``, and a
failure unless the stream failed on nothing and reached the end of the text. That
accepts, and only accepts,

* optional leading C whitespace (space, tab, newline, vertical tab, form feed,
  carriage return: ``operator>>`` skips it), then
* an optional sign, ASCII digits with at most one decimal point and at least one
  digit (``1``, ``+1``, ``.5``, ``5.``, ``-0.25``), then
* an optional exponent ``e``/``E``, optional sign, at least one ASCII digit, then
* the end of the text: no trailing whitespace, no suffix, no thousands separator,
  and a value that does not overflow (``1e400`` fails; underflow gives 0 or a
  subnormal, as strtod does).

So ``" 1"`` is read and ``"1 "`` is not; ``1_0``, ``0x10``, ``1,5``, ``inf``,
``nan``, Arabic-Indic or full-width digits and the empty text are refused.
Vectors (``xyz``, ``rpy``, ``size``, ``scale``; ``urdf::Vector3::init``) are split
at single spaces only, empty pieces are skipped and each piece goes through the
same conversion, so ``"0  0 1"`` is three numbers but a tab between two numbers
makes one invalid piece. (Behaviour checked through ``pinocchio.buildModelFromXML``
with Pinocchio 4.1 / urdfdom 6.0; tests/readers/test_model_matches_file.py.)

urdfdom does not stop at a bad number: it logs to stderr and drops the element
(a link's inertial becomes mass 0 or inertia 0, a collision disappears). The
project refuses such a file instead, so a model never silently differs from the
file. Every parser of the project reads its numbers through this module; the
element text of the project's own ``<hydrodynamics>`` children (e.g. the 36
entries of ``<added_mass>``) is split at any XML whitespace
(:func:`parse_number_list`), each entry in the same grammar.
"""

from __future__ import annotations

import math
import re

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "NumberSyntaxError",
    "parse_double",
    "parse_vector",
    "parse_number_list",
]

FloatArray = NDArray[np.float64]

_C_WHITESPACE = " \t\n\v\f\r"
_DOUBLE = re.compile(r"[ \t\n\v\f\r]*[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_XML_WHITESPACE = re.compile(r"[ \t\n\r]+")


class NumberSyntaxError(ValueError):
    """A text is not a number in urdfdom's grammar.

    Callers turn it into the project's error naming the file, the link or joint
    and the attribute (:class:`uvms_pin.errors.URDFStructureError`,
    :class:`uvms_pin.errors.HydroModelError`).

    Attributes:
        text: The refused text.
        reason: Why, e.g. "is not a number" or "overflows a double".
    """

    def __init__(self, text: str, reason: str):
        self.text = text
        self.reason = reason
        super().__init__(f"{text!r} {reason}")


def parse_double(text: str) -> float:
    """Convert one number as ``urdf::strToDouble`` does.

    Args:
        text: The attribute text.

    Returns:
        The value (finite; an underflow gives 0 or a subnormal).

    Raises:
        NumberSyntaxError: when urdfdom would refuse the text.
    """
    if _DOUBLE.fullmatch(text) is None:
        if text.strip(_C_WHITESPACE) != text.lstrip(_C_WHITESPACE):
            raise NumberSyntaxError(text, "has trailing whitespace, which urdfdom refuses")
        raise NumberSyntaxError(
            text, "is not a number in urdfdom's grammar ([+-]digits[.digits][e[+-]digits])"
        )
    value = float(text)
    if not math.isfinite(value):
        raise NumberSyntaxError(text, "overflows a double")
    return value


def parse_vector(text: str, count: int) -> FloatArray:
    """Convert a vector attribute as ``urdf::Vector3::init`` does.

    Args:
        text: The attribute text, e.g. ``"0 0 0.1"``.
        count: Number of entries required (3 for xyz, rpy, size, scale).

    Returns:
        The values, shape (count,).

    Raises:
        NumberSyntaxError: for a piece urdfdom would refuse or a wrong count.
    """
    pieces = [p for p in text.split(" ") if p != ""]
    values = np.array([parse_double(p) for p in pieces], dtype=np.float64)
    if values.size != count:
        raise NumberSyntaxError(text, f"has {values.size} numbers, {count} expected")
    return values


def parse_number_list(text: str, count: int | None = None) -> FloatArray:
    """Convert element text holding numbers separated by XML whitespace.

    Used for the project's own elements (``<added_mass>``), whose text spans lines.

    Args:
        text: The element text.
        count: Number of entries required, or None for any positive number.

    Returns:
        The values.

    Raises:
        NumberSyntaxError: for an entry outside the grammar, no entry, or a wrong count.
    """
    pieces = [p for p in _XML_WHITESPACE.split(text) if p != ""]
    if not pieces:
        raise NumberSyntaxError(text, "holds no number")
    values = np.array([parse_double(p) for p in pieces], dtype=np.float64)
    if count is not None and values.size != count:
        raise NumberSyntaxError(text.strip(), f"has {values.size} numbers, {count} expected")
    return values
