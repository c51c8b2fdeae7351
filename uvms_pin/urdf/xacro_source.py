"""Expand a ``.xacro`` description into URDF text with the ``xacro`` package (optional).

``pip install uvms-pin[xacro]`` installs the pure-Python ``xacro`` from PyPI.
:func:`expand_xacro` runs it with

* the arguments given (``--arg name:=value``, ``xacro_args={"name": "value"}``); one
  that no ``<xacro:arg>`` of the file or its includes declares is refused (xacro
  itself would ignore it);
* ``$(find NAME)`` resolved to the package roots of :func:`uvms_pin.urdf.meshes.mesh_roots`
  (``--package-path NAME=DIR``, an installed ``example-robot-data``), never ROS's index;
* the file rule of every file named inside another file: each ``xacro:include`` and
  ``load_yaml`` must lie (real path) inside the xacro file's folder or a package root,
  and every included XML document passes the same DTD/entity check as a URDF before
  xacro parses it.

Errors name the file, the macro being expanded and the include chain, as one
:class:`uvms_pin.errors.URDFError`. A xacro file is a program (its ``${...}``
expressions are evaluated by the xacro package): expand only descriptions you trust.
The xacro package keeps its state in module globals, so expansions are serialized by a
lock (one at a time; thread-safe).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Mapping
from pathlib import Path

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from uvms_pin._files import resolve_inside
from uvms_pin.errors import ExportError, UnsafeXMLError, URDFError
from uvms_pin.urdf.meshes import mesh_roots
from uvms_pin.urdf.xml_text import read_xml_file

__all__ = ["XACRO_SUFFIX", "expand_xacro", "is_xacro"]

XACRO_SUFFIX = ".xacro"
_LOCK = threading.Lock()
_ARG_DECLARATION = re.compile(r"<xacro:arg\s[^>]*?name\s*=\s*[\"']([^\"']+)[\"']")


def is_xacro(path: str | Path) -> bool:
    """True for a file name ending in ``.xacro`` (``robot.urdf.xacro`` too)."""
    return str(path).endswith(XACRO_SUFFIX)


def expand_xacro(
    path: str | Path,
    *,
    xacro_args: Mapping[str, str] | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
) -> str:
    """The URDF text of a xacro file.

    Args:
        path: The ``.xacro`` file.
        xacro_args: Values of its ``<xacro:arg>`` arguments, name -> text.
        package_paths: Package roots for ``$(find NAME)`` and ``package://``, name -> folder.

    Returns:
        The expanded document.

    Raises:
        URDFError: naming the file and macro when the package is missing, a file is
            outside the allowed roots, an argument or package is unknown, or xacro fails.
        UnsafeXMLError: when a document declares a DTD or entities.
    """
    file = Path(path)
    label = str(file)
    try:
        import xacro
        import xacro.substitution_args as subst
    except ImportError as exc:
        raise URDFError("reading a .xacro file needs the xacro package: "
                        "pip install 'uvms-pin[xacro]'", path=label) from exc
    if not file.is_file():
        raise URDFError("no such xacro file", path=label)
    packages, allowed = mesh_roots(file, package_paths)

    def find(name: str) -> str:
        if name not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise xacro.XacroException(f"$(find {name}): unknown package (known: {known}); "
                                       f"give it with --package-path {name}=DIR")
        return str(packages[name])

    declared: set[str] = set()
    original_abs = xacro.abs_filename_spec
    original_parse = xacro.parse

    def checked_abs(spec: str) -> str:
        filename = original_abs(spec)
        try:
            resolve_inside(filename, allowed, what=f"'{spec}'")
        except ExportError as exc:
            raise xacro.XacroException(str(exc)) from exc
        return filename

    def checked_parse(inp, filename=None):  # xacro.parse.s signature
        if inp is None and filename is not None:
            try:
                real = resolve_inside(Path(xacro.root_dir) / filename, allowed,
                                      what=f"'{filename}'")
            except ExportError as exc:
                raise xacro.XacroException(str(exc)) from exc
            try:  # decoded by its declared encoding, nesting bounded (as a URDF)
                text = read_xml_file(real, filename)
            except URDFError as exc:
                raise xacro.XacroException(str(exc)) from exc
            declared.update(_ARG_DECLARATION.findall(text))
            try:
                SafeET.fromstring(text, forbid_dtd=True, forbid_entities=True,
                                  forbid_external=True)
            except DefusedXmlException as exc:
                raise UnsafeXMLError(f"'{filename}' declares a DTD, entities or external "
                                     "references, which are refused", path=label) from exc
            except SafeET.ParseError as exc:
                raise xacro.XacroException(f"malformed XML in '{filename}': {exc}") from exc
            return original_parse(text)
        return original_parse(inp, filename)

    with _LOCK:
        saved = (xacro.abs_filename_spec, xacro.parse, subst._eval_find)
        xacro.abs_filename_spec, xacro.parse, subst._eval_find = checked_abs, checked_parse, find
        try:
            doc = xacro.process_file(str(file.resolve()), mappings=dict(xacro_args or {}))
            unused = sorted(set(xacro_args or {}) - declared)
            if unused:
                raise URDFError(f"arguments {unused} are declared by no <xacro:arg> of the "
                                f"file or its includes (declared: {sorted(declared)})",
                                path=label)
            return doc.toprettyxml(indent="  ")
        except URDFError:
            raise
        except Exception as exc:  # xacro raises assorted types (XacroException, NameError...)
            macros = [m.body.getAttribute("name") for m in (xacro.macrostack or [])]
            files = [str(f) for f in (xacro.filestack or []) if f]
            where = f" in macro '{macros[-1]}'" if macros else ""
            chain = f" (file {' <- '.join(reversed(files))})" if len(files) > 1 else ""
            message = str(exc).strip() or type(exc).__name__
            if isinstance(exc, subst.ArgException):
                message = f"undefined argument {exc}; give it with --arg {exc}:=VALUE"
            raise URDFError(f"xacro expansion failed{where}{chain}: {message}",
                            path=label) from exc
        finally:
            xacro.abs_filename_spec, xacro.parse, subst._eval_find = saved
