"""Reading the values of a simulator's ``<gazebo><plugin>`` block (private helpers).

Gazebo's SDF values are element texts (``<volume>0.2</volume>``), numbers split on
white space, booleans ``true/false/1/0``. Each helper raises one
:class:`uvms_pin.errors.HydroModelError` naming the file, the plugin, the element
and the value.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import HydroModelError
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list

__all__ = ["BlockContext", "plugin_label"]

FloatArray = NDArray[np.float64]

_TRUE = ("true", "1")
_FALSE = ("false", "0")


def plugin_label(plugin: ET.Element) -> str:
    """``<plugin filename='...' name='...'>`` for messages."""
    return (f"<gazebo><plugin filename='{plugin.get('filename', '')}' "
            f"name='{plugin.get('name', '')}'>")


@dataclass(frozen=True)
class BlockContext:
    """Where in the file a block is, for messages.

    Attributes:
        label: File name, or '<string>'.
        where: The element path, e.g. ``<gazebo><plugin ...> <link name='base'>``.
    """

    label: str
    where: str

    def inside(self, element: str) -> BlockContext:
        """The context of a child element."""
        return BlockContext(self.label, f"{self.where} {element}")

    def error(self, message: str) -> HydroModelError:
        """A :class:`HydroModelError` naming the file and the element."""
        return HydroModelError(message, path=self.label, element=self.where)

    def check_children(self, elem: ET.Element, known: Collection[str]) -> None:
        """Refuse any child element not in ``known`` (nothing is silently ignored)."""
        for child in elem:
            if not isinstance(child.tag, str):  # comments
                continue
            if child.tag not in known:
                raise self.error(f"unknown element <{child.tag}>; this block reads "
                                 f"{sorted(known)}")

    def single(self, elem: ET.Element, tag: str) -> ET.Element | None:
        """The only child ``<tag>``, or None; two of them are refused."""
        found = elem.findall(tag)
        if len(found) > 1:
            raise self.error(f"<{tag}> is given {len(found)} times")
        return found[0] if found else None

    def numbers(self, elem: ET.Element, counts: Collection[int]) -> FloatArray:
        """The finite numbers of an element's text, as many as one of ``counts``."""
        text = elem.text or ""
        what = f"<{elem.tag}>"
        if not text.split():
            raise self.error(f"{what} is empty")
        try:  # urdfdom's grammar, as every number of the file ("1_0" is not 10)
            values = parse_number_list(text)
        except NumberSyntaxError as exc:
            raise self.error(f"{what} must be numbers, got {text.strip()!r}: "
                             f"{exc.reason}") from None
        if values.size not in counts:
            wanted = " or ".join(str(c) for c in sorted(counts))
            raise self.error(f"{what} needs {wanted} numbers, got {values.size}")
        if not np.all(np.isfinite(values)):
            raise self.error(f"{what} must be finite, got {text.strip()!r}")
        return values

    def number(self, elem: ET.Element) -> float:
        """The one finite number of an element's text."""
        return float(self.numbers(elem, (1,))[0])

    def positive(self, elem: ET.Element) -> float:
        """The one number of an element's text, which must be > 0."""
        value = self.number(elem)
        if not value > 0.0:
            raise self.error(f"<{elem.tag}> must be > 0, got {value:g}")
        return value

    def boolean(self, elem: ET.Element) -> bool:
        """An SDF boolean: ``true``/``1`` or ``false``/``0``."""
        text = (elem.text or "").strip().lower()
        if text in _TRUE:
            return True
        if text in _FALSE:
            return False
        raise self.error(f"<{elem.tag}> must be true, false, 1 or 0, got {text!r}")

    def text(self, elem: ET.Element) -> str:
        """An element's non-empty text, stripped."""
        text = (elem.text or "").strip()
        if not text:
            raise self.error(f"<{elem.tag}> is empty")
        return text
