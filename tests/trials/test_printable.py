"""uvms_pin._text.printable: text from files is escaped before it reaches a terminal."""

import sys

import pytest

from uvms_pin._text import printable


@pytest.mark.parametrize("text, shown", [
    ("axis_b_pos", "axis_b_pos"),
    ("durée 日本 a b", "durée 日本 a b"),
    ("w_\x1b[2Jori", "w_\\x1b[2Jori"),
    ("a\rb\nc\td", "a\\rb\\nc\\td"),
    ("bell\x07 del\x7f csi\x9b", "bell\\x07 del\\x7f csi\\x9b"),
    ("abc\u202edcb", "abc\\u202edcb"),               # right-to-left override
    ("x\u2028y\u200bz", "x\\u2028y\\u200bz"),        # line separator, zero-width space
    ("\U000e0041", "\\U000e0041"),                   # a tag character (format)
])
def test_printable_escapes_control_and_format_characters(text, shown):
    assert printable(text) == shown


@pytest.mark.slow
def test_no_code_point_comes_out_unescaped_unless_printable():
    for code in range(sys.maxunicode + 1):
        out = printable(chr(code))
        assert out.isprintable() or out == "\u00a0" or out.isspace(), hex(code)
        assert "\x1b" not in out and "\r" not in out


def test_printable_takes_any_object():
    assert printable(3.5) == "3.5"
    assert printable(ValueError("bad \x1b")) == "bad \\x1b"
