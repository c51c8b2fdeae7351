"""UUV Simulator's text form of a value (``<volume>0.2</volume>``) next to the attribute form.

This project's ``<hydrodynamics>`` element writes values as attributes
(``<volume value="0.2"/>``); UUV Simulator, whose vocabulary it follows, writes them
as element text. Both are accepted; giving both in one element is refused.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable

__all__ = ["attribute_or_text"]


def attribute_or_text(
    elem: ET.Element, attribute: str, fail: Callable[[str], Exception]
) -> tuple[str, str | None]:
    """The value of ``<tag attribute="...">`` or of ``<tag>...</tag>``, and its name.

    Args:
        elem: The element.
        attribute: The attribute name of the attribute form.
        fail: Builds the error to raise (with the message) when both forms are given.

    Returns:
        ``(what, text)``: the form's name for messages (``<volume value>`` or
        ``<volume>``) and the text (None when neither form is given).
    """
    value = elem.get(attribute)
    text = elem.text if elem.text is not None and elem.text.strip() else None
    if value is not None and text is not None:
        raise fail(f"<{elem.tag}> gives both a {attribute}= attribute and a text value; "
                   "give one")
    if text is not None:
        return f"<{elem.tag}>", text
    return f"<{elem.tag} {attribute}>", value
