r"""Text from files, made safe to print: :func:`printable` escapes control characters.

A header cell, a file name or a key read from a file reaches the terminal in error
messages and tables. A terminal acts on control characters (``ESC [ 2 J`` clears the
screen, ``ESC ] 8`` writes a link, a carriage return overwrites the line, U+202E turns
the text around), so every such character is shown escaped instead: ``\x1b``,
``\r``, ``\u202e``. Everything else, non-ASCII letters included, is kept.
"""

from __future__ import annotations

import unicodedata

__all__ = ["printable"]

_NAMED = {"\t": "\\t", "\n": "\\n", "\r": "\\r"}
_UNSAFE_CATEGORIES = ("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp")


def _escape(char: str) -> str:
    if char in _NAMED:
        return _NAMED[char]
    code = ord(char)
    if code < 0x100:
        return f"\\x{code:02x}"
    if code < 0x10000:
        return f"\\u{code:04x}"
    return f"\\U{code:08x}"


def printable(text: object) -> str:
    r"""``str(text)`` with every control, format, separator or unassigned character escaped.

    Escaped: the C0 and C1 controls and DEL (category Cc: ESC, BEL, CR, ...), format
    characters (Cf: bidirectional overrides, zero-width joiners), surrogates, private-use
    and unassigned code points, and the line and paragraph separators U+2028/U+2029.
    Printable text, spaces and non-ASCII letters pass unchanged.

    >>> printable("axis\x1b[2Jx")
    'axis\\x1b[2Jx'
    """
    text = str(text)
    if text.isprintable():  # the common case: nothing to escape (spaces are printable)
        return text
    return "".join(_escape(c) if unicodedata.category(c) in _UNSAFE_CATEGORIES else c
                   for c in text)
