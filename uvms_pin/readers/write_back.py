"""Identified values written back into a URDF, each where the readers take it from.

:func:`write_back` takes a model (a URDF or ``.xacro`` file, a bundled model's name, or
URDF text) and a list of :class:`ModelEdit` and returns the model's URDF text (a xacro
expanded) with each value written in the element its reader takes it from, in that
element's dialect; :func:`write_back_file` writes it atomically. The values are given as
the model uses them (SI, link frame, about the link origin, linear first, positive added
mass, positive = dissipative damping):

* ``volume`` [m^3], the link's own (its lumped loads' volumes add to it, as when it is
  read): ``<hydrodynamics><volume>``; a UUV Simulator block's ``<volume>``
  (``V / scaling - offset``; a ``<neutrally_buoyant>`` is switched off);
* ``center_of_buoyancy`` (3,) [m], before the lumped loads: ``<hydrodynamics>
  <center_of_buoyancy>``; a UUV block's ``<center_of_buoyancy>`` (FLU, as read);
* ``center_of_mass`` (3,) [m]: ``<inertial><origin xyz>`` in every dialect (its rpy, the
  inertia about the center of mass and the lumped loads unchanged);
* ``added_mass`` (6, 6): ``<hydrodynamics><added_mass>``; a UUV block's ``<added_mass>``
  (``T M_A T / scaling - offset I``, FRD); a gz-sim block's ``<xDotU>`` ... ``<nDotR>``
  (``-M_A``);
* ``linear_damping`` (6,), the diagonal of D_L: ``<hydrodynamics><linear_damping
  value>`` (a 36-number matrix keeps its other entries); a UUV block's
  ``<linear_damping>`` (``-D / scaling - offset``, Fossen sign); a gz-sim block's
  ``<xU>`` ... ``<nR>`` (``-D``);
* ``quadratic_damping`` (6,), the diagonal of Q: the same places (gz-sim: ``<xUabsU>``);
* ``drag_coefficient``: ``<hydrodynamics><drag coefficient>`` (the strips' C_D);

and, for the robot, ``imu_rotation`` (R_LI, (3, 3) or rpy [rad], in the frame of the
given link, by default the root link: R_BI) and
``clock_shift`` [s] in ``<measurement>`` (:mod:`uvms_pin.readers.measurement`), created
when absent.

A value the link's file has no element for is added where the readers will read it: to
the link's ``<hydrodynamics>`` (created when absent) for a link without a plugin block,
or into the link's UUV Simulator or gz-sim block, since a ``<hydrodynamics>`` next to a
block is refused (docs/urdf.md, "Precedence"). What no element can hold unambiguously is
refused with a :class:`~uvms_pin.errors.WriteBackError` saying why: a volume, center of
buoyancy or C_D of a gz-sim link (gz-sim takes them from the collision shapes), a C_D of
a UUV Simulator link, any hydrodynamic value of a freefloating_gazebo link or of a link
Gazebo merges into another's block, a value a UUV model type overwrites with its closed
forms. The text written is read back (:func:`~uvms_pin.readers.parse_description`) and
each value compared with the one asked: what does not read back is refused too.

A comment at the top says the file was written by ``uvms identify`` and lists each value
changed (before -> after, and where).
"""

from __future__ import annotations

import os
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import defusedxml.ElementTree as SafeET
import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._files import atomic_write_text
from uvms_pin.errors import URDFError, WriteBackError
from uvms_pin.readers._write_dialects import (
    TreeEditor,
    number_text,
    write_center_of_mass,
    write_gz,
    write_hydrodynamics,
    write_measurement,
    write_uuv,
)
from uvms_pin.readers.description import URDFDescription, parse_description
from uvms_pin.readers.freefloating_block import FFG_ELEMENTS
from uvms_pin.readers.gz_block import is_gz_hydrodynamics_block
from uvms_pin.readers.measurement import rotation_matrix
from uvms_pin.readers.numbers import parse_vector
from uvms_pin.readers.rpy import matrix_to_rpy
from uvms_pin.readers.safe_xml import URDFSource, parse_urdf_text, read_urdf
from uvms_pin.readers.uuv_block import is_uuv_block

__all__ = ["LINK_QUANTITIES", "QUANTITIES", "ROBOT_QUANTITIES", "ModelEdit", "write_back",
           "write_back_file"]

FloatArray = NDArray[np.float64]

LINK_QUANTITIES = {"volume": (), "center_of_buoyancy": (3,), "center_of_mass": (3,),
                   "added_mass": (6, 6), "linear_damping": (6,), "quadratic_damping": (6,),
                   "drag_coefficient": ()}
"""The quantities of a link and their shapes (module docstring)."""

ROBOT_QUANTITIES = {"imu_rotation": (3, 3), "clock_shift": ()}
"""The quantities of the robot (``<measurement>``) and their shapes."""

QUANTITIES = (*LINK_QUANTITIES, *ROBOT_QUANTITIES)

_POSITIVE = ("volume", "drag_coefficient")
_ON_GZ = ("added_mass", "linear_damping", "quadratic_damping")
_ON_UUV = ("volume", "center_of_buoyancy", "added_mass", "linear_damping",
           "quadratic_damping")
_READ_BACK_RTOL = 1e-12


@dataclass(frozen=True, eq=False)
class ModelEdit:
    """One value to write back.

    Attributes:
        quantity: One of :data:`QUANTITIES`.
        value: SI, the link frame (module docstring); ``imu_rotation`` a (3, 3) rotation
            matrix or (3,) rpy [rad]; after validation a float or an array.
        link: The link (every link quantity); for ``imu_rotation`` the link the rotation
            is given in, which becomes the ``<imu link>`` (None: the vehicle's root link,
            so the value is R_BI, the IMU's axes in the vehicle frame); None for
            ``clock_shift``.

    Raises:
        WriteBackError: for an unknown quantity, a missing link, a value of the wrong
            shape, non-finite, or not positive (volume, C_D), an added mass that is not
            symmetric, a rotation that is not one.
    """

    quantity: str
    value: ArrayLike
    link: str | None = None

    def __post_init__(self) -> None:
        where = f"edit '{self.quantity}'" + (f" of link '{self.link}'" if self.link else "")

        def fail(message: str) -> WriteBackError:
            return WriteBackError(message, element=where)

        if self.quantity not in QUANTITIES:
            raise fail(f"unknown quantity; expected one of {list(QUANTITIES)}")
        if self.quantity in LINK_QUANTITIES and not self.link:
            raise fail("needs the link it is a value of")
        if self.quantity == "clock_shift" and self.link is not None:
            raise fail("is a value of the robot (<measurement>), not of a link")
        if self.quantity == "imu_rotation":
            try:
                value = rotation_matrix(self.value)
            except ValueError as exc:
                raise fail(str(exc)) from None
        else:
            shape = LINK_QUANTITIES.get(self.quantity, ROBOT_QUANTITIES.get(self.quantity))
            try:
                value = np.array(self.value, dtype=np.float64)
            except (TypeError, ValueError):
                raise fail(f"must be numbers of shape {shape}, got {self.value!r}") from None
            if value.shape != shape:
                raise fail(f"must have shape {shape}, got {value.shape}")
            if not np.all(np.isfinite(value)):
                raise fail(f"must be finite, got {value.tolist()}")
            if self.quantity in _POSITIVE and not value > 0.0:
                raise fail(f"must be > 0, got {float(value):g}")
            if self.quantity == "added_mass" and np.max(np.abs(value - value.T)) > 1e-12 * max(
                    1.0, float(np.max(np.abs(value)))):
                raise fail("must be symmetric (the kinetic energy sees only the symmetric "
                           "part)")
            value = float(value) if value.shape == () else value
        object.__setattr__(self, "value", value)

    @property
    def where(self) -> str:
        """The edit, for messages."""
        return f"link '{self.link}' {self.quantity}" if self.quantity in LINK_QUANTITIES else (
            f"robot {self.quantity}")


def _read(model: str | Path | URDFSource, xacro_args: Mapping[str, str] | None,
          package_paths: Mapping[str, str | Path] | None, trust_xacro: bool) -> URDFSource:
    if isinstance(model, URDFSource):
        return model
    if isinstance(model, str) and model.lstrip().startswith("<"):
        return parse_urdf_text(model)
    return read_urdf(model, xacro_args=xacro_args, package_paths=package_paths,
                     trust_xacro=trust_xacro)


def parse_tree(source: URDFSource) -> tuple[list[str], ET.Element]:
    """Of a checked document: what comes before ``<robot>``, and the tree with its comments.

    Returns:
        The comments and processing instructions before ``<robot>`` as text, and the
        ``<robot>`` element with its comments and processing instructions.
    """
    before: list[str] = []
    pull = ET.XMLPullParser(events=("comment", "pi", "start"))
    pull.feed(source.text)
    for event, item in pull.read_events():
        if event == "start":
            break
        before.append(f"<!--{item.text}-->" if event == "comment" else
                      f"<?{item.text}?>")
    parser = SafeET.XMLParser(target=ET.TreeBuilder(insert_comments=True, insert_pis=True),
                              forbid_dtd=True)
    parser.feed(source.text)
    return before, parser.close()


def _home(editor: TreeEditor, desc: URDFDescription, link: str) -> tuple[str, ET.Element]:
    """Where the link's hydrodynamic values live: (dialect, element)."""
    role = desc.hydro_roles.get(link)
    if role is not None and role.body != link:
        raise editor.error(f"link '{link}'", (
            f"is fixed to link '{role.body}', whose plugin block describes the body Gazebo "
            "merges them into (docs/urdf.md, \"Merged bodies\"): its hydrodynamic values are "
            f"that body's; write them to link '{role.body}'"))
    for plugin in editor.root.iter("plugin"):
        if is_uuv_block(plugin):
            for block_link in plugin.findall("link"):
                if block_link.get("name") == link:
                    return "uuv", block_link
        elif is_gz_hydrodynamics_block(plugin) and (
                plugin.findtext("link_name") or "").strip() == link:
            return "gz", plugin
    elem = next(e for e in editor.root.findall("link") if e.get("name") == link)
    if any(elem.find(tag) is not None for tag in FFG_ELEMENTS):
        return "freefloating", elem
    return "hydrodynamics", elem


def _refusal(dialect: str, quantity: str) -> str | None:
    """Why ``quantity`` cannot be written for a link of ``dialect``, or None."""
    if dialect == "gz" and quantity not in _ON_GZ:
        return ("gz-sim takes the volume and center of buoyancy from the link's collision "
                "shapes (its Buoyancy system) and has no drag coefficient; the block has no "
                f"element for the {quantity.replace('_', ' ')}, and a <hydrodynamics> next to "
                "the block is refused (docs/urdf.md, \"Precedence\")")
    if dialect == "uuv" and quantity not in _ON_UUV:
        return ("a UUV Simulator block has no drag coefficient (its damping replaces the strip "
                "drag), and a <hydrodynamics> next to the block is refused (docs/urdf.md, "
                "\"Precedence\")")
    if dialect == "freefloating":
        return ("writing into freefloating_gazebo's <buoyancy>/<fluid> is not supported, and "
                "a <hydrodynamics> next to them is refused (docs/urdf.md, \"Precedence\")")
    return None


def _value_text(value: object) -> str:
    """A value for the header and messages (None: the file does not give it)."""
    if value is None:
        return "not in the file"
    array = np.asarray(value, dtype=np.float64)
    if array.size == 1:
        return number_text(float(array.ravel()[0]))
    if array.size <= 6:
        return "[" + " ".join(f"{x:.9g}" for x in array.ravel()) + "]"
    return f"6x6 matrix, diagonal {_value_text(np.diag(array.reshape(6, 6)))}"


def _before(desc: URDFDescription, edit: ModelEdit) -> object:
    """The value the model reads now, for the header (None: not given in the file)."""
    if edit.quantity == "center_of_mass":
        return None
    if edit.quantity in ROBOT_QUANTITIES:
        m = desc.measurement
        return m.imu_rpy if edit.quantity == "imu_rotation" else m.clock_shift
    override = desc.links[str(edit.link)].override
    value = None if override is None else getattr(override, edit.quantity)
    if value is not None and edit.quantity in ("linear_damping", "quadratic_damping"):
        return np.diag(np.asarray(value))
    return value


def _robot_edit(editor: TreeEditor, desc: URDFDescription, edit: ModelEdit) -> str:
    """Write an ``imu_rotation`` or a ``clock_shift``; return the header's line for it."""
    before = _value_text(_before(desc, edit))
    if edit.quantity == "clock_shift":
        where = write_measurement(editor, "clock_shift", edit.value, None)  # type: ignore[arg-type]
        return f"robot clock_shift [s]: {before} -> {_value_text(edit.value)} ({where})"
    imu = edit.link or desc.root_link
    if imu not in desc.links:
        raise editor.error(f"<measurement> <imu link='{imu}'>",
                           f"link {imu!r} is not a link of the model")
    where = write_measurement(editor, "imu_rotation", edit.value, imu)  # type: ignore[arg-type]
    after = _value_text(matrix_to_rpy(edit.value))  # type: ignore[arg-type]
    return f"robot imu_rotation (rpy [rad], link '{imu}'): {before} -> {after} ({where})"


def _apply(editor: TreeEditor, desc: URDFDescription, edit: ModelEdit) -> str:
    """Write one edit; return the header's line for it."""
    if edit.quantity in ROBOT_QUANTITIES:
        return _robot_edit(editor, desc, edit)
    link = str(edit.link)
    elem = next(e for e in editor.root.findall("link") if e.get("name") == link)
    if edit.quantity == "center_of_mass":
        origin = elem.find("inertial/origin")
        before = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
        where = write_center_of_mass(editor, elem, edit.value)  # type: ignore[arg-type]
        return (f"link '{link}' center_of_mass [m]: [{before}] -> {_value_text(edit.value)} "
                f"({where})")
    dialect, home = _home(editor, desc, link)
    refusal = _refusal(dialect, edit.quantity)
    if refusal is not None:
        raise editor.error(f"link '{link}'", f"cannot write its {edit.quantity}: {refusal}")
    writer = {"hydrodynamics": write_hydrodynamics, "uuv": write_uuv, "gz": write_gz}[dialect]
    where = writer(editor, home, edit.quantity, edit.value)  # type: ignore[arg-type]
    return (f"link '{link}' {edit.quantity}: {_value_text(_before(desc, edit))} -> "
            f"{_value_text(edit.value)} ({where})")


def _expected(desc: URDFDescription, edit: ModelEdit) -> FloatArray:
    """What the written file must read back as (a damping edit: its diagonal, the rest kept)."""
    if edit.quantity not in ("linear_damping", "quadratic_damping"):
        return np.asarray(edit.value, dtype=np.float64)
    override = desc.links[str(edit.link)].override
    old = None if override is None else getattr(override, edit.quantity)
    matrix = np.zeros((6, 6)) if old is None else np.array(old, dtype=np.float64)
    matrix[np.diag_indices(6)] = edit.value
    return matrix


def _read_value(written: URDFDescription, root: ET.Element, edit: ModelEdit) -> object:
    """The value the written file gives for the edited quantity (None: none)."""
    if edit.quantity == "clock_shift":
        return written.measurement.clock_shift
    if edit.quantity == "imu_rotation":
        return written.measurement.imu_rotation
    if edit.quantity == "center_of_mass":
        elem = next(e for e in root.findall("link") if e.get("name") == edit.link)
        return parse_vector(elem.find("inertial/origin").get("xyz", "0 0 0"), 3)  # type: ignore[union-attr]
    override = written.links[str(edit.link)].override
    return None if override is None else getattr(override, edit.quantity)


def _check_read_back(source: URDFSource, text: str, desc: URDFDescription,
                     edits: Sequence[ModelEdit], *, package_paths: Mapping[str, str | Path] | None,
                     mesh_dirs: Sequence[str | Path]) -> None:
    """Read the written text as every path reads a file; each value must be the one asked."""
    try:
        written_source = parse_urdf_text(text, source.path)
        written = parse_description(written_source, package_paths=package_paths,
                                    mesh_volume=desc.mesh_volume,
                                    continuous_unlimited=desc.continuous_unlimited,
                                    mesh_dirs=mesh_dirs)
    except URDFError as exc:
        reason = str(exc).removeprefix(f"file '{exc.path}', ") if exc.path else str(exc)
        raise WriteBackError(f"the values written give a file that is refused when read: "
                             f"{reason}", path=source.label) from exc
    for edit in edits:
        got = _read_value(written, written_source.root, edit)
        want = _expected(desc, edit)
        scale = max(1.0, float(np.max(np.abs(want))))
        if got is None or not np.allclose(np.asarray(got, dtype=np.float64), want,
                                          rtol=_READ_BACK_RTOL, atol=_READ_BACK_RTOL * scale):
            raise WriteBackError(f"written, the value reads back as {_value_text(got)}, not "
                                 f"{_value_text(want)}: it cannot be written unambiguously",
                                 path=source.label, element=edit.where)


def _header(tool: str, label: str, lines: Sequence[str]) -> str:
    """The comment at the top of the written file (no ``--``, which a comment cannot hold)."""
    head = f" written by {tool} from '{label}' (uvms_pin.readers.write_back): "
    head += (f"{len(lines)} value(s) changed" if lines else "no value changed")
    body = "".join(f"\n     {line}" for line in lines)
    return "<!--" + (head + body).replace("--", "- -") + "\n-->"


def write_back(
    model: str | Path | URDFSource,
    edits: Sequence[ModelEdit],
    *,
    xacro_args: Mapping[str, str] | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
    mesh_dirs: Sequence[str | Path] = (),
    trust_xacro: bool = False,
    tool: str = "uvms identify",
) -> str:
    """The URDF text of ``model`` with ``edits`` written where the readers take them from.

    Args:
        model: A URDF or ``.xacro`` file (expanded: the text written is URDF), a bundled
            model's name, URDF text (starting with ``<``), or a checked source.
        edits: The values (module docstring), at most one per link and quantity.
        xacro_args: Arguments of a ``.xacro`` model.
        package_paths: Package roots of the model's ``package://`` meshes and
            ``$(find NAME)``.
        mesh_dirs: Folders for relative mesh paths of URDF text.
        trust_xacro: Evaluate a ``.xacro`` model with Python (docs/urdf.md).
        tool: Named in the header comment.

    Returns:
        The URDF text: an XML declaration, the header comment, the file's own comments
        before ``<robot>``, and ``<robot>`` with its comments and everything not edited
        as it was.

    Raises:
        WriteBackError: for an unknown link, two edits of one value, a value the file
            has no unambiguous place for, or a written value that does not read back.
        URDFError: for a model that cannot be read.

    Warns:
        HydroModelWarning, UVMSWarning: the model's, once; and those the written file
            brings besides (e.g. an off-diagonal added mass in a gz-sim block).
    """
    source = _read(model, xacro_args, package_paths, trust_xacro)
    with warnings.catch_warnings(record=True) as model_warnings:
        warnings.simplefilter("always")
        desc = parse_description(source, package_paths=package_paths, mesh_dirs=mesh_dirs)
    for item in model_warnings:  # the model's own, once
        warnings.warn(item.message, stacklevel=2)
    before, root = parse_tree(source)
    editor = TreeEditor(root, source.label)
    seen: set[tuple[str, str | None]] = set()
    for edit in edits:
        if not isinstance(edit, ModelEdit):
            raise WriteBackError(f"an edit must be a ModelEdit, got {edit!r}", path=source.label)
        if edit.quantity in LINK_QUANTITIES and edit.link not in desc.links:
            raise editor.error(edit.where, f"link {edit.link!r} is not a link of the model "
                                           f"(links: {sorted(desc.links)})")
        key = (edit.quantity, edit.link if edit.quantity in LINK_QUANTITIES else None)
        if key in seen:
            raise editor.error(edit.where, "is given twice; give each value once")
        seen.add(key)
    lines = [_apply(editor, desc, edit) for edit in edits]
    root.tail = None
    text = "\n".join(['<?xml version="1.0"?>', _header(tool, source.label, lines), *before,
                      ET.tostring(root, encoding="unicode")]) + "\n"
    with warnings.catch_warnings(record=True) as written_warnings:
        warnings.simplefilter("always")
        _check_read_back(source, text, desc, edits, package_paths=package_paths,
                         mesh_dirs=mesh_dirs)
    known = {str(item.message) for item in model_warnings}
    for item in written_warnings:  # what only the written values bring (a gz off-diagonal)
        if str(item.message) not in known:
            warnings.warn(item.message, stacklevel=2)
    return text


def meshes_for(text: str, source_dir: Path | None, output_dir: Path) -> str:
    """``text`` with relative mesh paths rewritten relative to ``output_dir``."""
    if source_dir is None or source_dir.resolve() == output_dir.resolve():
        return text
    before, root = parse_tree(parse_urdf_text(text))
    changed = False
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if not name or name.startswith(("package://", "file://")) or Path(name).is_absolute():
            continue
        mesh.set("filename", os.path.relpath((source_dir / name).resolve(),
                                             output_dir.resolve()))
        changed = True
    if not changed:
        return text
    return "\n".join(['<?xml version="1.0"?>', *before,
                      ET.tostring(root, encoding="unicode")]) + "\n"


def write_back_file(path: str | Path, model: str | Path | URDFSource,
                    edits: Sequence[ModelEdit], **options: object) -> Path:
    """Write :func:`write_back`'s text to ``path`` atomically; return ``path``.

    Relative mesh paths are rewritten relative to ``path``'s folder (``package://`` paths
    are kept), as ``uvms mount`` does; a mesh outside that folder then needs its folder
    as a package root when the file is read (docs/urdf.md, "Where a mesh is read from").

    Args:
        path: The file to write (``DIR/identified.urdf``).
        model: As for :func:`write_back`.
        edits: As for :func:`write_back`.
        **options: The keyword arguments of :func:`write_back`.

    Raises:
        WriteBackError, URDFError: as :func:`write_back`.
        ExportError: when the file cannot be written.
    """
    path = Path(path)
    source = _read(model, options.get("xacro_args"), options.get("package_paths"),  # type: ignore[arg-type]
                   bool(options.get("trust_xacro", False)))
    text = write_back(source, edits, **options)  # type: ignore[arg-type]
    folder = source.path.resolve().parent if source.path is not None else None
    return atomic_write_text(path, meshes_for(text, folder, path.parent))
