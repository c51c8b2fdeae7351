"""A link's ``<hydrodynamics>`` element: the parameters a URDF gives one body (docs/urdf.md).

:func:`parse_hydro_override` reads the element into a
:class:`hydrodynamics.HydroOverride`: a drag coefficient, a volume [m^3], a center of
buoyancy in the link frame [m], a 6x6 added mass about the link origin (link axes,
linear first), the damping law's matrices (:mod:`hydrodynamics.damping`) and lumped
loads. Both readers of the hydrodynamic parameters use it: the description
(:mod:`uvms_pin.readers.description`) and the merge with the simulators' plugin blocks
(:mod:`uvms_pin.readers.hydro_sources`), and through them the Kane path.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable

import numpy as np

from hydrodynamics import HydrodynamicsError, HydroOverride, LumpedLoad
from uvms_pin.errors import HydroModelError
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list
from uvms_pin.readers.text_form import attribute_or_text

__all__ = ["parse_hydro_override"]


def parse_hydro_override(
    elem: ET.Element | None, link: str, label: str | None = None
) -> HydroOverride | None:
    """Parse a link's ``<hydrodynamics>`` element (docs/urdf.md).

    Args:
        elem: The ``<hydrodynamics>`` element, or None.
        link: Name of the link, for messages.
        label: File name, for messages.

    Returns:
        The override, or None when there is no element.

    Raises:
        HydroModelError: naming the link for a malformed element: wrong number of
            added-mass entries, non-numeric text, non-positive volume or drag
            coefficient, non-symmetric or indefinite added mass, unknown child.
    """
    if elem is None:
        return None
    where = f"link '{link}' <hydrodynamics>"

    def fail(message: str) -> HydroModelError:
        return HydroModelError(message, path=label, element=where)

    def numbers(what: str, text: str | None, count: int | None) -> list[float]:
        if text is None or not text.split():
            raise fail(f"{what} is missing")
        try:
            values = parse_number_list(text)
        except NumberSyntaxError as exc:
            raise fail(f"{what} must be numeric, got {text.strip()!r}: {exc.reason}") from None
        if count is not None and values.size != count:
            raise fail(f"{what} needs {count} numbers, got {values.size}")
        return [float(v) for v in values]

    known = {"drag", "volume", "center_of_buoyancy", "added_mass", *_INTEROP_CHILDREN}
    for child in elem:
        if not isinstance(child.tag, str):  # comments
            continue
        if child.tag not in known:
            raise fail(f"unknown child <{child.tag}>; expected one of {sorted(known)}")
    kwargs: dict[str, object] = {}
    if (drag := elem.find("drag")) is not None:
        kwargs["drag_coefficient"] = numbers("<drag coefficient>", drag.get("coefficient"), 1)[0]
    if (volume := elem.find("volume")) is not None:
        what, text = attribute_or_text(volume, "value", fail)
        kwargs["volume"] = numbers(what, text, 1)[0]
        if not kwargs["volume"] > 0.0:  # HydroOverride takes 0 as "no buoyancy"
            raise fail(f"volume must be > 0, got {kwargs['volume']:g} ({what})")
    if (cob := elem.find("center_of_buoyancy")) is not None:
        what, text = attribute_or_text(cob, "xyz", fail)
        kwargs["center_of_buoyancy"] = numbers(what, text, 3)
    if (added := elem.find("added_mass")) is not None:
        values = numbers("<added_mass>", added.text, 36)
        kwargs["added_mass"] = np.array(values).reshape(6, 6)
    kwargs.update(_interop_children(elem, fail, numbers))
    try:
        return HydroOverride(**kwargs)  # type: ignore[arg-type]
    except HydrodynamicsError as exc:
        raise fail(str(exc)) from exc


_INTEROP_CHILDREN = (
    "linear_damping",
    "quadratic_damping",
    "linear_damping_forward_speed",
    "lumped",
)
"""``<hydrodynamics>`` children of the damping law and the lumped loads (docs/urdf.md)."""

_LUMPED_ATTRIBUTES = ("name", "mass", "volume", "xyz")


def _interop_children(
    elem: ET.Element,
    fail: Callable[[str], HydroModelError],
    numbers: Callable[[str, str | None, int | None], list[float]],
) -> dict[str, object]:
    """The damping-law matrices and lumped loads of a ``<hydrodynamics>`` element.

    ``<linear_damping value="6 or 36 numbers"/>`` (and ``quadratic_damping``,
    ``linear_damping_forward_speed``): link frame, about the link origin, linear
    first, row-major when 36, positive = dissipative (:mod:`hydrodynamics.damping`).
    ``<lumped name=".." mass="kg" volume="m^3" xyz="x y z"/>``, any number: mass and
    volume default to 0 (not both), xyz to the link origin.
    """
    out: dict[str, object] = {}
    for tag in _INTEROP_CHILDREN[:3]:
        found = elem.findall(tag)
        if len(found) > 1:
            raise fail(f"<{tag}> is given {len(found)} times; give it once")
        if found:
            child = found[0]
            extra = sorted(set(child.attrib) - {"value"})
            if extra:
                raise fail(f"<{tag}> has unknown attribute(s) {extra}; expected 'value'")
            if (child.text is not None and child.text.strip()) or len(child):
                raise fail(f"<{tag}> takes its numbers in value=\"...\", not as text or "
                           "child elements")
            values = numbers(f"<{tag} value>", child.get("value"), None)
            if len(values) not in (6, 36):
                raise fail(f"<{tag} value> needs 6 (diagonal) or 36 (row-major) numbers, "
                           f"got {len(values)}")
            out[tag] = np.array(values)
    loads = []
    for child in elem.findall("lumped"):
        name = child.get("name")
        label = f"<lumped name={name!r}>" if name else "<lumped>"
        if not name or not name.strip():
            raise fail("<lumped> needs a non-empty name attribute")
        extra = sorted(set(child.attrib) - set(_LUMPED_ATTRIBUTES))
        if extra:
            raise fail(f"{label} has unknown attribute(s) {extra}; expected {_LUMPED_ATTRIBUTES}")
        if (child.text is not None and child.text.strip()) or len(child):
            raise fail(f"{label} takes attributes only, not text or child elements")
        mass = numbers(f"{label} mass", child.get("mass", "0"), 1)[0]
        volume = numbers(f"{label} volume", child.get("volume", "0"), 1)[0]
        xyz = numbers(f"{label} xyz", child.get("xyz", "0 0 0"), 3)
        try:
            loads.append(LumpedLoad(name, mass=mass, volume=volume, position_L=xyz))
        except HydrodynamicsError as exc:
            raise fail(str(exc)) from exc
    if loads:
        out["lumped"] = tuple(loads)
    return out
