"""XML documents as the project reads them: bytes decoded once, nesting bounded first.

Every XML file the project reads (a URDF, a xacro file or its includes, a COLLADA
mesh) goes through :func:`read_xml_file` or :func:`decode_xml`, so that all the
parsers behind it (defusedxml, Pinocchio's urdfdom, yourdfpy's lxml, xacro,
trimesh, the browser's) see the same text:

* the bytes are decoded once: a byte order mark (UTF-8, UTF-16, UTF-32) decides the
  encoding, else the ``encoding=`` of the XML declaration (ISO-8859-1, Windows-1252,
  ...), else UTF-8, as the XML specification says; a mark that contradicts the
  declaration, an unknown encoding or bytes that are not in it are refused;
* the mark and the XML declaration are removed from the text (it is a Python
  string now; a declaration that still named an encoding would make lxml refuse
  it, and the declared encoding would be wrong for the UTF-8 the text is handed
  on as). Comments, processing instructions, CRLF line ends and non-ASCII names
  are kept: every parser reads them;
* before any parser builds a tree, :func:`check_nesting_depth` bounds how deeply
  elements nest (:data:`uvms_pin.limits.MAX_XML_DEPTH`): 200,000 nested elements
  crash the recursive C++ and C code behind the parsers (a segmentation fault),
  while a real description nests fewer than 10 deep.
"""

from __future__ import annotations

import codecs
import re
from pathlib import Path

from uvms_pin.errors import URDFError
from uvms_pin.limits import MAX_XML_DEPTH

__all__ = ["decode_xml", "strip_declaration", "check_nesting_depth", "read_xml_file",
           "XMLDepthError"]

_BOMS = (  # longest first: the UTF-32 LE mark starts with the UTF-16 LE one
    (codecs.BOM_UTF32_LE, "utf-32-le"),
    (codecs.BOM_UTF32_BE, "utf-32-be"),
    (codecs.BOM_UTF8, "utf-8"),
    (codecs.BOM_UTF16_LE, "utf-16-le"),
    (codecs.BOM_UTF16_BE, "utf-16-be"),
)
_UNMARKED_UTF16 = ((b"<\x00?\x00", "utf-16-le"), (b"\x00<\x00?", "utf-16-be"))
_DECLARATION = re.compile(r"\A\s*<\?xml(?=\s)[^>]*?\?>", re.DOTALL)
_ENCODING = re.compile(r"""\sencoding\s*=\s*(["'])([A-Za-z][A-Za-z0-9._-]*)\1""")
_TAG_END = re.compile(r"""[^"'>]*(?:(?:"[^"]*"|'[^']*')[^"'>]*)*>""")


class XMLDepthError(URDFError):
    """An XML document nests its elements more deeply than the limit."""


def _codec(name: str, label: str | None) -> str:
    try:
        return codecs.lookup(name).name
    except LookupError:
        raise URDFError(f"the XML declaration names the encoding {name!r}, which Python "
                        "does not know", path=label) from None


def decode_xml(raw: bytes, label: str | None = None) -> str:
    """The text of an XML document's bytes, without byte order mark and declaration.

    Args:
        raw: The file's bytes.
        label: The file, for messages.

    Raises:
        URDFError: for an unknown encoding, a byte order mark that contradicts the
            declaration, or bytes that are not in the encoding (naming the offset).
    """
    marked = next(((bom, enc) for bom, enc in _BOMS if raw.startswith(bom)), None)
    if marked is None:
        marked = next(((b"", enc) for start, enc in _UNMARKED_UTF16 if raw.startswith(start)),
                      None)
    if marked is not None:
        bom, encoding = marked
        body = raw[len(bom):]
    else:
        head = raw[:1024].decode("latin-1")
        declaration = _DECLARATION.match(head)
        declared = _ENCODING.search(declaration.group(0)) if declaration else None
        encoding = _codec(declared.group(2), label) if declared else "utf-8"
        body = raw
    try:
        text = body.decode(encoding)
    except UnicodeDecodeError as exc:
        raise URDFError(f"byte {exc.start} is not valid {encoding} ({exc.reason}); "
                        "the XML declaration's encoding= must name the file's encoding",
                        path=label) from None
    if marked is not None:
        declaration = _DECLARATION.match(text)
        declared = _ENCODING.search(declaration.group(0)) if declaration else None
        if declared is not None:
            family = encoding[:-3] if encoding.endswith(("-le", "-be")) else encoding
            if not _codec(declared.group(2), label).startswith(family):
                raise URDFError(f"the byte order mark says {encoding} but the XML declaration "
                                f"says {declared.group(2)!r}", path=label)
    return strip_declaration(text)


def strip_declaration(text: str) -> str:
    """``text`` without a leading byte order mark and XML declaration (kept otherwise)."""
    text = text.removeprefix("\ufeff")
    declaration = _DECLARATION.match(text)
    return text[declaration.end():].lstrip("\r\n") if declaration else text


def check_nesting_depth(text: str, label: str | None = None, *,
                        max_xml_depth: int | None = None) -> int:
    """Refuse a document whose elements nest deeper than the limit, without parsing it.

    A linear scan of the tags (comments, CDATA sections, processing instructions and
    declarations skipped; quoted attribute values may hold ``>``). Malformed markup
    ends the scan: the parser that follows says what is wrong.

    Args:
        text: The document.
        label: The file, for messages.
        max_xml_depth: The limit; default :data:`uvms_pin.limits.MAX_XML_DEPTH`
            (``UVMS_MAX_XML_DEPTH``).

    Returns:
        The deepest nesting seen (the root element is depth 1).

    Raises:
        XMLDepthError: "nesting depth N exceeds the limit L", naming the file.
    """
    limit = MAX_XML_DEPTH.value(max_xml_depth)
    depth = deepest = 0
    find, n = text.find, len(text)
    i = find("<")
    while 0 <= i < n - 1:
        nxt = text[i + 1]
        if nxt == "!":
            closing = "-->" if text.startswith("<!--", i) else (
                "]]>" if text.startswith("<![CDATA[", i) else ">")
            end = find(closing, i + 2)
            i = -1 if end < 0 else find("<", end + len(closing))
            continue
        if nxt == "?":
            end = find("?>", i + 2)
            i = -1 if end < 0 else find("<", end + 2)
            continue
        match = _TAG_END.match(text, i + 1)
        if match is None:
            break
        if nxt == "/":
            depth -= 1
        elif text[match.end() - 2] != "/":
            depth += 1
            deepest = max(deepest, depth)
        i = find("<", match.end())
    if deepest > limit:
        raise XMLDepthError(f"nesting depth {deepest:,} exceeds the limit {limit:,} on "
                            f"{MAX_XML_DEPTH.what} (raise it with max_xml_depth=... or the "
                            f"environment variable {MAX_XML_DEPTH.env})", path=label)
    return deepest


def read_xml_file(path: Path, label: str | None = None, *,
                  max_xml_depth: int | None = None) -> str:
    """The checked text of an XML file (:func:`decode_xml`, :func:`check_nesting_depth`).

    Raises:
        URDFError: when the file cannot be read, is not in its encoding, or nests
            too deeply.
    """
    label = str(path) if label is None else label
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise URDFError(f"cannot read the file: {exc.strerror or exc}", path=label) from exc
    text = decode_xml(raw, label)
    check_nesting_depth(text, label, max_xml_depth=max_xml_depth)
    return text
