"""The reading context and the element readers every part of a URDF shares (private).

:class:`Context` knows the file (its label, where its meshes are, what was read but
ignored) and makes the errors that name it; the functions read an attribute in
urdfdom's grammar (:mod:`uvms_pin.readers.numbers`) or refuse it in one line naming the
file, the element and the value. :mod:`uvms_pin.readers.description` (links) and
:mod:`uvms_pin.readers.joints` read with them.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import HydroModelError, URDFStructureError
from uvms_pin.readers.ignored import IgnoredElement
from uvms_pin.readers.numbers import NumberSyntaxError, parse_double, parse_vector
from uvms_pin.readers.rpy import rpy_to_matrix
from uvms_pin.readers.safe_xml import URDFSource

__all__ = ["MAX_LENGTH", "Context", "bounded", "double", "origin", "positive", "rpy_to_matrix",
           "single", "vector"]

FloatArray = NDArray[np.float64]

MAX_LENGTH = 1.0e6
"""Largest coordinate of an origin or center of mass accepted at load [m] (1000 km;
the shapes' own dimension limit is :data:`hydrodynamics.MAX_DIMENSION`)."""

class Context:
    """Error factory that knows the file (and how to find its meshes)."""

    def __init__(self, source: URDFSource, package_paths: Mapping[str, str] | None = None,
                 mesh_volume: str = "mesh", continuous_unlimited: bool = False,
                 mesh_dirs: Sequence[str] = ()):
        self.label = source.label
        self.continuous_unlimited = continuous_unlimited
        self.mesh_dirs = tuple(mesh_dirs)
        self.path = source.path
        self.package_paths = package_paths
        self.mesh_volume = mesh_volume
        self.ignored: list[IgnoredElement] = []

    def error(self, element: str, message: str) -> URDFStructureError:
        return URDFStructureError(message, path=self.label, element=element)

    def hydro_error(self, element: str, message: str) -> HydroModelError:
        return HydroModelError(message, path=self.label, element=element)


def vector(ctx: Context, where: str, what: str, text: str | None) -> FloatArray:
    """A 3-vector attribute in urdfdom's grammar (:func:`uvms_pin.readers.numbers.parse_vector`)."""
    if text is None:
        raise ctx.error(where, f"{what} is missing")
    try:
        values = parse_vector(text, 3)
    except NumberSyntaxError as exc:
        raise ctx.error(where, f"{what} must be 3 numbers, got {text!r}: {exc.reason}") from None
    return values


def double(ctx: Context, where: str, what: str, text: str | None) -> float:
    """A scalar attribute in urdfdom's grammar (:func:`uvms_pin.readers.numbers.parse_double`)."""
    if text is None:
        raise ctx.error(where, f"{what} is missing")
    try:
        return parse_double(text)
    except NumberSyntaxError as exc:
        raise ctx.error(where, f"{what} must be a number, got {text!r}: {exc.reason}") from None


def bounded(ctx: Context, where: str, what: str, value: float | FloatArray, limit: float,
             unit: str) -> None:
    """Refuse a value whose size exceeds the load limit (docs/robustness.md)."""
    size = float(np.max(np.abs(value)))
    if size > limit:
        raise ctx.error(where, f"{what} {np.asarray(value).tolist()} exceeds the limit of "
                               f"{limit:g} {unit} (docs/robustness.md)")


def positive(ctx: Context, where: str, what: str, text: str | None) -> float:
    value = double(ctx, where, what, text)
    if value <= 0.0:
        raise ctx.error(where, f"{what} must be > 0, got {value:g}")
    return value


def single(ctx: Context, where: str, elem: ET.Element, tag: str) -> ET.Element | None:
    """The one ``<tag>`` child of ``elem``, or None; two or more are refused.

    urdfdom reads only the first of a repeated element and ignores the others;
    nothing from a file is silently ignored here.
    """
    found = elem.findall(tag)
    if len(found) > 1:
        raise ctx.error(where, f"<{elem.tag}> has {len(found)} <{tag}> elements; "
                               "urdfdom reads only the first, so only one is accepted")
    return found[0] if found else None


def origin(ctx: Context, where: str, elem: ET.Element | None) -> tuple[FloatArray, FloatArray]:
    if elem is None:
        return np.zeros(3), np.zeros(3)
    xyz = vector(ctx, where, "origin xyz", elem.get("xyz", "0 0 0"))
    rpy = vector(ctx, where, "origin rpy", elem.get("rpy", "0 0 0"))
    bounded(ctx, where, "origin xyz", xyz, MAX_LENGTH, "m")
    return xyz, rpy
