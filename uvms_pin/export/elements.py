"""The exports' XML writing: numbers as text that reads back exactly, and sub-elements."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

__all__ = ["num", "nums", "sub"]


def num(x: float) -> str:
    """The shortest text that reads back as ``x`` (``0``, not ``-0.0``)."""
    return "0" if x == 0.0 else repr(float(x))


def nums(values: object) -> str:
    """The numbers of ``values`` (any shape, flattened) separated by single spaces."""
    return " ".join(num(x) for x in np.ravel(values))


def sub(parent: ET.Element, tag: str, text: str | None = None, **attrib: str) -> ET.Element:
    """A new child ``<tag attrib...>text</tag>`` of ``parent``."""
    elem = ET.SubElement(parent, tag, attrib)
    elem.text = text
    return elem
