"""Read a URDF file safely: no entity expansion, no external references.

The text is parsed once with :mod:`defusedxml`, which refuses any DTD (and so
"billion laughs" entity bombs and external entities) before anything is expanded.
Only text that passed this check is handed to Pinocchio's or yourdfpy's parser.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from uvms_pin.errors import UnsafeXMLError, URDFError, URDFFileNotFoundError
from uvms_pin.urdf.model_names import canonical_model_name

__all__ = ["BUNDLED_MODELS", "URDFSource", "bundled_urdf_path", "read_urdf", "parse_urdf_text"]

BUNDLED_URDF_NAME = "uvms_five_function.urdf"


@dataclass(frozen=True)
class URDFSource:
    """A URDF document that passed the safety check.

    Attributes:
        path: File it was read from, or None for an in-memory string.
        text: The document text.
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

    Installed, the file is the package data ``uvms_pin.bundled_urdf``; imported from a
    source checkout without installing, it is the repository's ``urdf/`` folder.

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
    try:
        return Path(str(resources.files("uvms_pin.bundled_urdf").joinpath(file_name)))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "urdf" / file_name


def parse_urdf_text(text: str, path: Path | None = None) -> URDFSource:
    """Check and parse URDF text.

    Args:
        text: The XML document.
        path: Where it came from, for messages.

    Returns:
        The checked source.

    Raises:
        UnsafeXMLError: when the document has a DTD, entities or external references.
        URDFError: when it is not well-formed XML or its root is not ``<robot>``.
    """
    label = str(path) if path is not None else None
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
    return URDFSource(path=path, text=text, root=root)


def read_urdf(
    path: str | Path | None = None,
    *,
    xacro_args: Mapping[str, str] | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
) -> URDFSource:
    """Read and check a URDF file, or a bundled model (None: the default; or a name).

    A name of :data:`BUNDLED_MODELS` (e.g. ``"bluerov2_heavy_alpha5"``) that is not an
    existing file reads that bundled model; a ``.xacro`` file is expanded.

    Args:
        path: The file; a name ending in ``.xacro`` is expanded first
            (:func:`uvms_pin.urdf.xacro_source.expand_xacro`).
        xacro_args: Arguments of a xacro file, name -> value.
        package_paths: Package roots for a xacro's ``$(find NAME)``, name -> folder.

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
    from uvms_pin.urdf.xacro_source import expand_xacro, is_xacro

    if is_xacro(file):
        text = expand_xacro(file, xacro_args=xacro_args, package_paths=package_paths)
        return parse_urdf_text(text, file)
    if xacro_args:
        raise URDFError(f"xacro arguments {sorted(xacro_args)} given for a file that is not "
                        ".xacro", path=str(file))
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise URDFError(f"cannot read the file: {exc}", path=str(file)) from exc
    return parse_urdf_text(text, file)
