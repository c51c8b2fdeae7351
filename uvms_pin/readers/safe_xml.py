"""Read a URDF file safely: no entity expansion, no external references, bounded sizes.

The file's bytes are decoded once (:func:`uvms_pin.readers.xml_text.decode_xml`: byte
order mark, then the declared encoding, else UTF-8; the mark and declaration removed)
and the nesting depth is bounded before any parser runs
(:data:`uvms_pin.limits.MAX_XML_DEPTH`). The text is then parsed once with
:mod:`defusedxml`, which refuses any DTD (and so "billion laughs" entity bombs and
external entities) before anything is expanded, and the number of links and of joints
is bounded (:data:`uvms_pin.limits.MAX_LINKS`). Only text that passed these checks is
handed to Pinocchio's or yourdfpy's parser.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from uvms_pin.errors import UnsafeXMLError, URDFError, URDFFileNotFoundError, URDFStructureError
from uvms_pin.limits import MAX_LINKS
from uvms_pin.readers.model_names import canonical_model_name
from uvms_pin.readers.xml_text import check_nesting_depth, decode_xml, strip_declaration

__all__ = ["BUNDLED_MODELS", "URDFSource", "bundled_urdf_path", "read_urdf", "parse_urdf_text"]

BUNDLED_URDF_NAME = "uvms_five_function.urdf"


@dataclass(frozen=True)
class URDFSource:
    """A URDF document that passed the safety check.

    Attributes:
        path: File it was read from, or None for an in-memory string.
        text: The document text (decoded; no byte order mark, no XML declaration).
        root: The parsed ``<robot>`` element.
    """

    path: Path | None
    text: str
    root: ET.Element

    @property
    def label(self) -> str:
        """The file name for messages, or '<string>'."""
        return str(self.path) if self.path is not None else "<string>"


BUNDLED_MODELS = ("uvms_five_function", "bluerov2_heavy_alpha5")
"""Names of the bundled models (``urdf/<name>.urdf``); the first is the default."""


def bundled_urdf_path(name: str | None = None) -> Path:
    """Path of a bundled model, by default the paper UVMS ``urdf/uvms_five_function.urdf``.

    Args:
        name: One of :data:`BUNDLED_MODELS` (e.g. ``"bluerov2_heavy_alpha5"``), or None.

    The files are data in the repository's top-level ``urdf/`` folder: imported from a
    clone (or an editable install), the path is there, beside the ``uvms_pin`` folder;
    a non-editable install has them in ``uvms_pin/bundled_urdf/`` (CMakeLists.txt copies
    ``urdf/*.urdf`` into the wheel there).

    Raises:
        URDFFileNotFoundError: for a name that is not a bundled model.
    """
    if name is None:
        file_name = BUNDLED_URDF_NAME
    elif canonical_model_name(name) in BUNDLED_MODELS:  # either spelling (model_names)
        file_name = f"{canonical_model_name(name)}.urdf"
    else:
        raise URDFFileNotFoundError(
            f"no bundled model named {name!r}; bundled: {', '.join(BUNDLED_MODELS)}")
    package = Path(__file__).resolve().parents[1]  # the uvms_pin folder
    installed = package / "bundled_urdf" / file_name
    return installed if installed.is_file() else package.parent / "urdf" / file_name


def parse_urdf_text(text: str | bytes, path: Path | None = None, *,
                    max_xml_depth: int | None = None,
                    max_links: int | None = None) -> URDFSource:
    """Check and parse URDF text.

    Args:
        text: The XML document: a string (a byte order mark and an XML declaration
            are dropped), or the file's bytes (decoded by their declared encoding).
        path: Where it came from, for messages.
        max_xml_depth: Deepest element nesting; default
            :data:`uvms_pin.limits.MAX_XML_DEPTH` (``UVMS_MAX_XML_DEPTH``).
        max_links: Most links, and most joints; default
            :data:`uvms_pin.limits.MAX_LINKS` (``UVMS_MAX_LINKS``).

    Returns:
        The checked source.

    Raises:
        UnsafeXMLError: when the document has a DTD, entities or external references.
        XMLDepthError: when its elements nest deeper than ``max_xml_depth``.
        URDFStructureError: when it has more links or joints than ``max_links``.
        URDFError: when it is not well-formed XML, not in its declared encoding, or
            its root is not ``<robot>``.
    """
    label = str(path) if path is not None else None
    if not isinstance(text, (str, bytes)):
        raise URDFError(f"URDF text must be a str or bytes, got {type(text).__name__}",
                        path=label)
    text = decode_xml(text, label) if isinstance(text, bytes) else strip_declaration(text)
    check_nesting_depth(text, label, max_xml_depth=max_xml_depth)
    try:
        root = SafeET.fromstring(
            text, forbid_dtd=True, forbid_entities=True, forbid_external=True
        )
    except DefusedXmlException as exc:
        raise UnsafeXMLError(
            "the XML declares a DTD, entities or external references, which are refused "
            f"(not expanded) for safety: {exc!r}",
            path=label,
        ) from exc
    except ET.ParseError as exc:
        raise URDFError(f"malformed XML: {exc}", path=label) from exc
    if root.tag != "robot":
        raise URDFError(f"the root element must be <robot>, got <{root.tag}>", path=label)
    for tag in ("link", "joint"):
        MAX_LINKS.check(len(root.findall(tag)), URDFStructureError,
                        f"file '{label or '<string>'}', <{tag}>: ", max_links)
    return URDFSource(path=path, text=text, root=root)


def read_urdf(
    path: str | Path | None = None,
    *,
    xacro_args: Mapping[str, str] | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
    trust_xacro: bool = False,
    max_xml_depth: int | None = None,
    max_links: int | None = None,
) -> URDFSource:
    """Read and check a URDF file, or a bundled model (None: the default; or a name).

    A name of :data:`BUNDLED_MODELS` (e.g. ``"bluerov2_heavy_alpha5"``) that is not an
    existing file reads that bundled model; a ``.xacro`` file is expanded; a ``.sdf`` file
    is read as the URDF it describes (:mod:`uvms_pin.readers.sdf_source`).

    Args:
        path: The file; a name ending in ``.xacro`` is expanded first
            (:func:`uvms_pin.readers.xacro_source.expand_xacro`).
        xacro_args: Arguments of a xacro file, name -> value.
        package_paths: Package roots for a xacro's ``$(find NAME)``, name -> folder.
        trust_xacro: Let the xacro package evaluate the file's expressions with Python
            (any code) instead of the safe evaluator: only for a file you trust.
        max_xml_depth: Deepest element nesting (:func:`parse_urdf_text`).
        max_links: Most links, and most joints (:func:`parse_urdf_text`).

    Raises:
        URDFFileNotFoundError: when the path does not exist or is not a file.
        UnsafeXMLError: for DTDs, entities or external references.
        URDFError: for malformed XML, unreadable files or a failed xacro expansion.
    """
    if path is None:
        file = bundled_urdf_path()
    elif canonical_model_name(str(path)) in BUNDLED_MODELS and not Path(path).is_file():
        file = bundled_urdf_path(str(path))  # a bundled model by name (either spelling)
    else:
        file = Path(path)
    if not file.is_file():
        raise URDFFileNotFoundError("no such URDF file", path=str(file))
    from uvms_pin.readers.xacro_source import expand_xacro, is_xacro

    if is_xacro(file):
        text = expand_xacro(file, xacro_args=xacro_args, package_paths=package_paths,
                            trust_xacro=trust_xacro)
        return parse_urdf_text(text, file, max_xml_depth=max_xml_depth, max_links=max_links)
    if xacro_args:
        raise URDFError(f"xacro arguments {sorted(xacro_args)} given for a file that is not "
                        ".xacro", path=str(file))
    try:
        raw = file.read_bytes()
    except OSError as exc:
        raise URDFError(f"cannot read the file: {exc.strerror or exc}", path=str(file)) from exc
    from uvms_pin.readers.sdf_source import is_sdf_path, sdf_to_urdf_text

    if is_sdf_path(file):  # an SDF model, read as the URDF it describes
        raw = sdf_to_urdf_text(raw, str(file)).encode()
    return parse_urdf_text(raw, file, max_xml_depth=max_xml_depth, max_links=max_links)
