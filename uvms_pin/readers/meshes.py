"""Collision meshes named in a URDF: where they are, and their hydrodynamic shapes.

:func:`resolve_mesh_path` turns a ``<mesh filename>`` into a file under one of the
allowed roots and refuses everything else (issue 12's rule for files named inside
another file): the URDF's own folder, the package roots the user gives
(``package_paths={"NAME": DIR}``, ``--package-path NAME=DIR``), and the data of an
installed ``example-robot-data`` wheel (its ``package://example-robot-data/...``
paths). ``package://NAME/rest`` is looked up as ``ROOT/rest`` for the root of
``NAME``; a relative path from the URDF's folder; ``file://`` and absolute paths
only when they lie inside an allowed root. The real path (symlinks resolved) must
lie inside a root (:func:`uvms_pin._files.resolve_inside`, the project's one file
rule), and a file larger than :data:`uvms_pin.limits.MAX_MESH_BYTES` is refused
before it is read; so is a compressed one (``.stl.bz2``, ``.zip``...) whose content is,
counted while it is decompressed (:mod:`uvms_pin.readers.compressed_meshes`). A COLLADA
file passes the checks of every XML document the project reads (its encoding, nesting
depth, no DTD or entities: :mod:`uvms_pin.readers.xml_text`) before trimesh parses it.

:func:`load_mesh_shape` reads the file with trimesh (STL, OBJ, DAE...), scales it (a
COLLADA file first by its ``<asset><unit meter>``, as Gazebo does; its ``<up_axis>`` is
not applied, as in Gazebo), repairs what can be repaired (merged duplicate vertices,
degenerate and duplicate faces removed, small holes filled, faces wound consistently),
turns each shell outward on its own and sets apart shells nested inside others
(:func:`hydrodynamics.mesh_shells.orient_shells`), and returns a
:class:`hydrodynamics.MeshShape`. A mesh that stays open is refused with its file and
how many edges are open, unless ``mesh_volume="hull"`` asks for its convex hull;
:func:`load_collision_mesh` accepts it where the link is given every value the mesh
would give. Loaded shapes are cached by file, modification time, scale and method, so
the Pinocchio path and the Kane path read each file once.
"""

from __future__ import annotations

import functools
import math
import sys
import urllib.parse
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hydrodynamics import HydrodynamicsError, MeshShape
from hydrodynamics.mesh_shells import orient_shells
from uvms_pin._files import resolve_inside
from uvms_pin.errors import ExportError, HydroModelError, HydroModelWarning
from uvms_pin.limits import MAX_MESH_BYTES
from uvms_pin.readers.compressed_meshes import check_decompressed_size

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "MESH_VOLUME_METHODS",
    "installed_package_roots",
    "mesh_roots",
    "resolve_mesh_path",
    "load_collision_mesh",
    "load_mesh_shape",
]

MESH_VOLUME_METHODS = ("mesh", "hull")
"""``"mesh"``: the closed surface itself (refused when open); ``"hull"``: its convex hull."""

_ERD = "example-robot-data"


@functools.lru_cache(maxsize=1)
def installed_package_roots() -> dict[str, Path]:
    """Package roots of installed description wheels: ``example-robot-data``'s share folder.

    ``robot_descriptions`` downloads its descriptions at run time (from git), which
    this toolkit never does; give such a folder with ``package_paths``.
    """
    roots: dict[str, Path] = {}
    for entry in sys.path:
        candidate = Path(entry or ".") / "cmeel.prefix" / "share" / _ERD
        if candidate.is_dir():
            roots[_ERD] = candidate.resolve()
            break
    return roots


def mesh_roots(
    urdf_path: Path | None, package_paths: Mapping[str, str | Path] | None
) -> tuple[dict[str, Path], tuple[Path, ...]]:
    """The package roots by name and every folder a mesh may be read from.

    Args:
        urdf_path: The URDF file (its folder is allowed), or None for text.
        package_paths: User package roots, name -> folder.

    Returns:
        ``(packages, allowed)``: the package roots (user roots first, then
        installed ones), and all allowed folders, real paths.

    Raises:
        HydroModelError: when a user package root is not a folder.
    """
    packages = dict(installed_package_roots())
    for name, folder in (package_paths or {}).items():
        path = Path(folder).expanduser()
        if not path.is_dir():
            raise HydroModelError(f"package path {name}={folder}: not a folder")
        packages[str(name)] = path.resolve()
    allowed = list(packages.values())
    if urdf_path is not None:
        allowed.insert(0, Path(urdf_path).resolve().parent)
    return packages, tuple(allowed)


def _inside(candidate: Path, allowed: Sequence[Path],
            fail: Callable[[str], HydroModelError]) -> Path:
    try:
        return resolve_inside(candidate, allowed, what="mesh")
    except ExportError as exc:
        raise fail(f"{exc}; add its folder with --package-path NAME=DIR") from None


def resolve_mesh_path(
    filename: str,
    *,
    urdf_path: Path | None,
    package_paths: Mapping[str, str | Path] | None = None,
    where: str = "",
    mesh_dirs: Sequence[str | Path] = (),
) -> Path:
    """The real path of a URDF ``<mesh filename>``, inside an allowed root.

    Args:
        filename: The attribute as written (``package://``, ``file://``, relative
            or absolute).
        urdf_path: The URDF file, or None for text (then only package roots serve).
        package_paths: User package roots, name -> folder.
        where: The link, for messages.
        mesh_dirs: Folders the user gives for relative mesh paths, tried after the
            URDF's folder (the only folders of a URDF given as text).

    Raises:
        HydroModelError: naming the file and the link, when the package is unknown,
            the file does not exist, or it lies outside every allowed root.
    """
    label = str(urdf_path) if urdf_path is not None else None
    packages, allowed = mesh_roots(urdf_path, package_paths)
    dirs = [Path(d).resolve() for d in mesh_dirs]
    allowed = (*allowed, *dirs)

    def fail(message: str) -> HydroModelError:
        return HydroModelError(f"mesh '{filename}': {message}", path=label, element=where or None)

    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        name, _, inner = rest.partition("/")
        if name not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise fail(f"unknown package '{name}' (known: {known}); give its folder with "
                       f"--package-path {name}=DIR or package_paths={{'{name}': DIR}}")
        candidate = packages[name] / inner
        allowed = (*allowed, packages[name])
    elif filename.startswith("file://"):
        uri = urllib.parse.urlsplit(filename)
        if uri.netloc not in ("", "localhost"):
            raise fail("only local file:// URIs are read")
        candidate = Path(urllib.parse.unquote(uri.path))
    else:
        candidate = Path(filename)
        if not candidate.is_absolute():
            folders = ([Path(urdf_path).resolve().parent] if urdf_path is not None else [])
            folders += dirs
            if not folders:
                raise fail("a relative mesh path needs a URDF file to be relative to, or a "
                           "mesh folder (--mesh-dir DIR, mesh_dirs=[DIR])")
            options = [f / candidate for f in folders]
            for option in options:  # each inside a root before any is looked at: a
                _inside(option, allowed, fail)  # file outside is refused, found or not
            found = [option for option in options if option.exists()]
            candidate = found[0] if found else options[0]
    real = _inside(candidate, allowed, fail)
    if not real.is_file():
        raise fail("no such file")
    MAX_MESH_BYTES.check(real.stat().st_size, HydroModelError,
                         f"file '{label}', {where}: mesh '{filename}': ")
    return real


class _OpenMesh(HydrodynamicsError):
    """A mesh that stays open after repair; ``detail`` counts its open edges."""

    def __init__(self, detail: str):
        super().__init__(
            f"it is not a closed surface after repair ({detail}), so it has no volume; "
            "use --mesh-volume hull (mesh_volume='hull') for its convex hull, or give "
            "<volume> and <added_mass> in <hydrodynamics>")
        self.detail = detail


def _collada_asset(path: Path) -> tuple[float, list[tuple[str, str]]]:
    """Check a COLLADA file's XML; its ``<asset><unit meter>`` and what is noted of it.

    Gazebo scales a COLLADA mesh by its unit (gazebo-classic ``ColladaLoader::Load``:
    ``<asset><unit meter>``, then ``mesh->Scale(meter)``); trimesh keeps it as metadata
    only, so it is applied here. Gazebo does not apply ``<up_axis>`` (gazebo-classic
    issue #1305; RViz undoes it too), nor does trimesh: the coordinates are read as
    written, and an up axis other than Z_UP is noted.

    Returns:
        ``(metres per file unit, notes)``.
    """
    import defusedxml.ElementTree as SafeET
    from defusedxml import DefusedXmlException

    from uvms_pin.errors import URDFError
    from uvms_pin.readers.xml_text import read_xml_file

    try:
        root = SafeET.fromstring(read_xml_file(path), forbid_dtd=True, forbid_entities=True,
                                 forbid_external=True)
    except URDFError as exc:
        raise HydrodynamicsError(str(exc)) from None
    except DefusedXmlException:
        raise HydrodynamicsError("its XML declares a DTD, entities or external references, "
                                 "which are refused (not expanded) for safety") from None
    except SafeET.ParseError as exc:
        raise HydrodynamicsError(f"malformed XML: {exc}") from None
    ns = root.tag[:root.tag.index("}") + 1] if root.tag.startswith("{") else ""
    unit = root.find(f"{ns}asset/{ns}unit")
    up_axis = root.find(f"{ns}asset/{ns}up_axis")
    notes = []
    meter = 1.0
    text = unit.get("meter") if unit is not None else None
    if text is not None:
        try:
            meter = float(text)
        except ValueError:
            meter = math.nan
        if not (math.isfinite(meter) and meter > 0.0):
            raise HydrodynamicsError(f"its <asset><unit meter=\"{text}\"> must be a positive "
                                     "number of metres")
        if meter != 1.0:
            notes.append(("unit", f"COLLADA <unit meter=\"{text}\">: coordinates times "
                                  f"{meter:g} to metres, then the URDF scale (as Gazebo's "
                                  "ColladaLoader)"))
    axis = (up_axis.text or "").strip() if up_axis is not None else "Z_UP"
    if axis != "Z_UP":
        notes.append(("up axis", f"COLLADA <up_axis>{axis}</up_axis> not applied, as in Gazebo "
                                 "(gazebo-classic issue #1305) and RViz: coordinates as written"))
    return meter, notes


def _open_detail(mesh: trimesh.Trimesh) -> str:
    if len(mesh.faces) == 0:
        return "no faces"
    edges = mesh.edges_sorted
    _, counts = np.unique(edges, axis=0, return_counts=True)
    open_edges = int(np.sum(counts == 1))
    other = int(np.sum(counts > 2))
    return f"{open_edges} open edges" + (f", {other} edges shared by more than two faces"
                                         if other else "")


def _repaired(mesh: trimesh.Trimesh, method: str) -> trimesh.Trimesh:
    """The repaired closed surface (or its hull), consistently wound."""
    import trimesh

    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if not mesh.is_watertight:
        trimesh.repair.fill_holes(mesh)
    if method == "hull":
        mesh = mesh.convex_hull
    elif not mesh.is_watertight:
        raise _OpenMesh(_open_detail(mesh))
    trimesh.repair.fix_winding(mesh)  # each shell's faces one way round; orient_shells
    return mesh  # turns each shell outward on its own


@functools.lru_cache(maxsize=256)
def _load_cached(real: str, mtime_ns: int, scale: tuple[float, float, float],
                 method: str, max_bytes: int) -> tuple[MeshShape, tuple[str, ...]]:
    """The shape of a mesh file and the warnings its reading gives (emitted per load)."""
    import trimesh

    check_decompressed_size(Path(real), max_bytes)
    meter, notes = _collada_asset(Path(real)) if real.lower().endswith(".dae") else (1.0, [])
    try:
        loaded = trimesh.load(real, force="mesh", process=True)
    except Exception as exc:  # trimesh raises assorted types on unreadable files
        raise HydrodynamicsError(f"trimesh cannot read it: {type(exc).__name__}: {exc}") from exc
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise HydrodynamicsError("it holds no triangles")
    mesh = loaded.copy()
    if not np.all(np.isfinite(mesh.vertices)):
        raise HydrodynamicsError("it has non-finite vertex coordinates")
    # a mirroring scale turns the faces inside out: orient_shells turns each shell back
    mesh.apply_scale(meter * np.asarray(scale, dtype=np.float64))
    try:
        mesh = _repaired(mesh, method)
    except HydrodynamicsError:
        raise
    except Exception as exc:  # trimesh's repair on a pathological surface
        raise HydrodynamicsError(f"trimesh cannot repair it: {type(exc).__name__}: "
                                 f"{exc}") from exc
    shells = orient_shells(np.asarray(mesh.vertices, dtype=np.float64),
                           np.asarray(mesh.faces, dtype=np.intp))
    if shells.summary is not None:
        notes.append(("shells", shells.summary))
    warned = (shells.overlap_text,) if shells.overlap_matters else ()
    return MeshShape(shells.vertices, shells.faces, Path(real).name, method,
                     tuple(notes)), warned


def _either(names: Sequence[str]) -> str:
    """'a', 'a or b', 'a, b or c'."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def load_mesh_shape(
    path: Path,
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
    *,
    mesh_volume: str = "mesh",
    label: str | None = None,
    where: str = "",
) -> MeshShape:
    """Read a collision mesh as a hydrodynamic shape in its (scaled) file frame.

    Args:
        path: The mesh file, already resolved (:func:`resolve_mesh_path`).
        scale: The URDF ``<mesh scale>`` (dimensionless, each != 0), applied after a
            COLLADA file's ``<unit meter>``.
        mesh_volume: One of :data:`MESH_VOLUME_METHODS`.
        label: The URDF file, for messages.
        where: The link, for messages.

    Raises:
        HydroModelError: naming the URDF, the link and the mesh file.

    Warns:
        HydroModelWarning: when its shells overlap by more than
            :data:`hydrodynamics.mesh_shells.OVERLAP_WARNING` of its volume (the
            common part is counted twice).
    """
    if mesh_volume not in MESH_VOLUME_METHODS:
        raise HydroModelError(f"mesh_volume must be one of {MESH_VOLUME_METHODS}, "
                              f"got {mesh_volume!r}", path=label)
    scale_t = tuple(float(x) for x in scale)
    try:
        if len(scale_t) != 3 or not all(np.isfinite(scale_t)) or 0.0 in scale_t:
            raise HydrodynamicsError(f"mesh scale must be 3 finite non-zero numbers, "
                                     f"got {scale_t}")
        st = path.stat()
        shape, warned = _load_cached(str(path), st.st_mtime_ns,
                                     scale_t,  # type: ignore[arg-type]
                                     mesh_volume, MAX_MESH_BYTES.value())
    except (HydrodynamicsError, OSError) as exc:
        raise HydroModelError(f"mesh '{path}': {exc}", path=label,
                              element=where or None) from exc
    for text in warned:
        place = ", ".join(x for x in (f"file '{label}'" if label else "", where) if x)
        warnings.warn(f"{place}: mesh '{path.name}': {text}; give <volume> in <hydrodynamics>",
                      HydroModelWarning, stacklevel=2)
    return shape


def load_collision_mesh(
    path: Path,
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
    *,
    needed: Sequence[str],
    mesh_volume: str = "mesh",
    label: str | None = None,
    where: str = "",
) -> tuple[MeshShape | None, str]:
    """A link's collision mesh: its shape, or None for an open mesh that is not needed.

    An open mesh (after repair) gives no volume, center of buoyancy, added mass or
    strip drag. It is accepted when the link is given each of these elsewhere
    (``<hydrodynamics>``, a plugin block: ``needed`` is empty); the mesh then serves
    for contact and visuals only. Otherwise it is refused, naming what is missing.

    Args:
        path: The mesh file, already resolved (:func:`resolve_mesh_path`).
        scale: The URDF ``<mesh scale>``.
        needed: The values the link gets from nowhere but its collision shapes
            (:meth:`uvms_pin.readers.hydro_sources.LinkHydroParameters.shape_values_needed`).
        mesh_volume: One of :data:`MESH_VOLUME_METHODS`.
        label: The URDF file, for messages.
        where: The link, for messages.

    Returns:
        ``(shape, "")`` for a closed mesh; ``(None, detail)`` for an accepted open one,
        ``detail`` counting its open edges.

    Raises:
        HydroModelError: as :func:`load_mesh_shape`, and for an open mesh whose
            values are needed.
    """
    try:
        return load_mesh_shape(path, scale, mesh_volume=mesh_volume, label=label,
                               where=where), ""
    except HydroModelError as exc:
        cause = exc.__cause__
        if not isinstance(cause, _OpenMesh):
            raise
        if not needed:
            return None, cause.detail
        raise HydroModelError(
            f"mesh '{path}': it is not a closed surface after repair ({cause.detail}), so it "
            f"gives no {_either(needed)}, which the link is given nowhere else; give "
            f"{'them' if len(needed) > 1 else 'it'} in <hydrodynamics> (docs/urdf.md), or "
            "use --mesh-volume hull (mesh_volume='hull') for its convex hull",
            path=label, element=where or None) from exc
