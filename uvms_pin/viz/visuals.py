"""The drawable geometry of each link: the URDF's ``<visual>`` elements.

:func:`link_visuals` reads the checked URDF document (``uvms.description.source``)
once more, because the validated description keeps only what the dynamics needs
(the collision shapes). Each ``<visual>`` gives a :class:`VisualSpec`: a box,
cylinder, sphere or mesh file, its pose in the link frame L and its color.
Materials are resolved as the URDF specification says: a ``<material>`` inside the
visual with a ``<color>``, or a reference by name to a top-level ``<material>``.

A link without any ``<visual>`` is drawn from its ``<collision>`` shapes when
``collision_fallback`` is on (neutral grey), so collision-only URDFs still show.

Mesh files (``<mesh filename=... scale=...>``) are located as follows: relative
paths against the URDF file's folder, then against each of ``mesh_dirs``;
``package://NAME/REST`` URIs as ``package_paths[NAME]/REST`` when ``NAME`` is in
``package_paths``, else as ``DIR/NAME/REST`` or ``DIR/REST`` for each ``DIR`` in
``mesh_dirs``; ``file://`` URIs and absolute paths as they are. The first candidate
that exists decides. The viewer reads STL, OBJ and COLLADA (``.dae``) files;
anything else, or a file that cannot be found, raises
:class:`~uvms_pin.viz.errors.VisualizationError` naming the link and the file.

Where meshes may be read from (docs/robustness.md, "Files named inside other
files"): a mesh is read only when its real path, symbolic links followed, lies
inside the URDF file's own folder (a URDF given as text, e.g. from a trajectory
file, has none), one of ``mesh_dirs`` or one of ``package_paths``' folders, all
passed by the user; anything else (``file:///etc/passwd``, an absolute path
elsewhere, a ``.stl`` symbolic link that points outside) is refused with
:class:`~uvms_pin.errors.ExportError` by :func:`uvms_pin._files.resolve_inside`.
A mesh larger than :data:`uvms_pin.limits.MAX_MESH_BYTES` is refused before it is
read.
"""

from __future__ import annotations

import math
import urllib.parse
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uvms_pin._files import resolve_inside
from uvms_pin.limits import MAX_MESH_BYTES
from uvms_pin.readers import URDFDescription, rpy_to_matrix
from uvms_pin.readers.numbers import NumberSyntaxError, parse_vector
from uvms_pin.viz.errors import VisualizationError

__all__ = [
    "DEFAULT_RGBA",
    "MESH_FORMATS",
    "VisualSpec",
    "link_visuals",
    "mesh_vertices",
]

FloatArray = NDArray[np.float64]

DEFAULT_RGBA: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
"""Color (red, green, blue, alpha in [0, 1]) of geometry without a material."""

MESH_FORMATS: dict[str, str] = {".stl": "stl", ".obj": "obj", ".dae": "dae"}
"""Mesh file suffixes the meshcat viewer can read, and its format names."""


@dataclass(frozen=True)
class VisualSpec:
    """One drawable geometry of a link.

    Attributes:
        link: Name of the link it belongs to.
        kind: 'box', 'cylinder', 'sphere' or 'mesh'.
        size: Box edge lengths (x, y, z) [m]; cylinder (radius, length) [m], axis
            along the geometry's z; sphere (radius,) [m]; mesh scale (sx, sy, sz) [-].
        R_LV: Orientation of the geometry frame V in the link frame L, (3, 3).
        p_LV: Origin of V in L [m], (3,).
        rgba: Color, red, green, blue and alpha in [0, 1].
        mesh_file: The resolved mesh file (kind 'mesh' only), else None.
        origin: 'visual' or 'collision' (drawn from a collision shape).
    """

    link: str
    kind: str
    size: tuple[float, ...]
    R_LV: FloatArray
    p_LV: FloatArray
    rgba: tuple[float, float, float, float]
    mesh_file: Path | None = None
    origin: str = "visual"

    @property
    def T_LV(self) -> FloatArray:
        """Homogeneous transform of V in L, (4, 4), with the mesh scale applied."""
        T = np.eye(4)
        T[:3, :3] = self.R_LV
        if self.kind == "mesh":
            T[:3, :3] = self.R_LV * np.asarray(self.size)
        T[:3, 3] = self.p_LV
        return T

    @property
    def radius(self) -> float:
        """Radius [m] of a sphere about the link origin that holds the geometry.

        For meshes it is computed from the vertices of STL and OBJ files (scaled);
        COLLADA files count as a point at p_LV.
        """
        reach = float(np.linalg.norm(self.p_LV))
        if self.kind == "box":
            return reach + 0.5 * math.hypot(*self.size)
        if self.kind == "cylinder":
            radius, length = self.size
            return reach + math.hypot(radius, 0.5 * length)
        if self.kind == "sphere":
            return reach + self.size[0]
        if self.mesh_file is None:
            return reach
        vertices = mesh_vertices(self.mesh_file)
        if vertices.size == 0:
            return reach
        p_LP = vertices * np.asarray(self.size) @ self.R_LV.T + self.p_LV
        return float(np.linalg.norm(p_LP, axis=1).max())


def mesh_vertices(path: Path) -> FloatArray:
    """Vertices of an STL (binary or ASCII) or OBJ file in its own frame, (n, 3).

    Only used to frame the camera: an unreadable file or another format gives (0, 3).
    """
    try:
        raw = path.read_bytes()
    except OSError:
        return np.zeros((0, 3))
    suffix = path.suffix.lower()
    if suffix == ".stl":
        if len(raw) >= 84:
            count = int(np.frombuffer(raw, dtype="<u4", count=1, offset=80)[0])
            if len(raw) == 84 + 50 * count:
                records = np.frombuffer(raw, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)),
                                                             ("a", "<u2")]), offset=84)
                return records["v"].reshape(-1, 3).astype(np.float64)
        lines = raw.decode("ascii", "replace").splitlines()
        rows = [line.split()[1:4] for line in lines if line.strip().startswith("vertex ")]
    elif suffix == ".obj":
        lines = raw.decode("utf-8", "replace").splitlines()
        rows = [line.split()[1:4] for line in lines if line.startswith("v ")]
    else:
        return np.zeros((0, 3))
    try:
        return np.array(rows, dtype=np.float64).reshape(-1, 3)
    except ValueError:
        return np.zeros((0, 3))


class _Reader:
    """Parses one document; knows where it came from, for messages and mesh paths."""

    def __init__(self, description: URDFDescription, mesh_dirs: Sequence[Path],
                 package_paths: Mapping[str, Path], max_mesh_bytes: int):
        source = description.source
        self.label = source.label
        self.folder = source.path.parent if source.path is not None else None
        self.mesh_dirs = tuple(Path(d) for d in mesh_dirs)
        self.package_paths = {str(k): Path(v) for k, v in package_paths.items()}
        self.roots = ([self.folder] if self.folder is not None else []) + list(
            self.mesh_dirs) + list(self.package_paths.values())
        self.max_mesh_bytes = max_mesh_bytes
        self.materials: dict[str, tuple[float, float, float, float]] = {}
        for elem in source.root.findall("material"):
            name = elem.get("name")
            color = elem.find("color")
            if name and color is not None:
                self.materials[name] = self.rgba(f"material '{name}'", color.get("rgba"))

    def error(self, where: str, message: str) -> VisualizationError:
        return VisualizationError(f"file '{self.label}', {where}: {message}")

    def numbers(self, where: str, what: str, text: str | None, count: int) -> tuple[float, ...]:
        if text is None:
            raise self.error(where, f"{what} is missing")
        try:  # urdfdom's grammar, as every URDF reader of the project
            return tuple(float(v) for v in parse_vector(text, count))
        except NumberSyntaxError as exc:
            raise self.error(
                where, f"{what} must be {count} numbers, got {text!r}: {exc.reason}"
            ) from None

    def positive(self, where: str, what: str, text: str | None, count: int) -> tuple[float, ...]:
        values = self.numbers(where, what, text, count)
        if min(values) <= 0.0:
            raise self.error(where, f"{what} must be > 0, got {text!r}")
        return values

    def rgba(self, where: str, text: str | None) -> tuple[float, float, float, float]:
        r, g, b, a = self.numbers(where, "color rgba", text, 4)
        if not all(0.0 <= c <= 1.0 for c in (r, g, b, a)):
            raise self.error(where, f"color rgba must lie in [0, 1], got {text!r}")
        return (r, g, b, a)

    def material(self, where: str, elem: ET.Element | None) -> tuple[float, float, float, float]:
        if elem is None:
            return DEFAULT_RGBA
        color = elem.find("color")
        if color is not None:
            return self.rgba(where, color.get("rgba"))
        return self.materials.get(elem.get("name", ""), DEFAULT_RGBA)

    def mesh_file(self, where: str, filename: str | None) -> Path:
        if not filename:
            raise self.error(where, "<mesh> has no filename")
        candidates: list[Path] = []
        roots = self.roots
        if filename.startswith("file://"):
            uri = urllib.parse.urlsplit(filename)
            if uri.netloc not in ("", "localhost"):
                raise self.error(where, f"mesh '{filename}': only local file:// URIs are read")
            candidates.append(Path(urllib.parse.unquote(uri.path)))
        elif filename.startswith("package://"):
            rest = filename[len("package://"):]
            package, _, inner = rest.partition("/")
            if package in self.package_paths:
                candidates.append(self.package_paths[package] / inner)
                roots = [self.package_paths[package]]
            else:
                for folder in self.mesh_dirs:
                    candidates += [folder / package / inner, folder / inner]
                roots = list(self.mesh_dirs)
        elif Path(filename).is_absolute():
            candidates.append(Path(filename))
        else:
            folders = ([self.folder] if self.folder is not None else []) + list(self.mesh_dirs)
            candidates += [folder / filename for folder in folders]
        # every candidate inside a root before any is looked at: a file outside is
        # refused in the same words whether it exists or not
        reals = [resolve_inside(candidate, roots,
                                what=f"file '{self.label}', {where}: mesh '{filename}'")
                 for candidate in candidates]
        for real in reals:
            if not real.is_file():
                continue
            if real.suffix.lower() not in MESH_FORMATS:
                raise self.error(where, f"mesh '{filename}' is not one of the formats the "
                                        f"viewer reads ({', '.join(MESH_FORMATS)})")
            MAX_MESH_BYTES.check(real.stat().st_size, VisualizationError,
                                 f"file '{self.label}', {where}: mesh '{filename}': ",
                                 self.max_mesh_bytes)
            return real
        tried = ", ".join(f"'{c}'" for c in candidates) or "nothing (no folder to look in)"
        hint = "" if self.mesh_dirs else "; pass mesh_dirs to say where meshes are"
        raise self.error(where, f"mesh '{filename}' not found (tried {tried}){hint}")

    def geometry(self, link: str, index: int, elem: ET.Element, origin: str) -> VisualSpec:
        where = f"link '{link}' <{origin}> {index}"
        pose = elem.find("origin")
        xyz = self.numbers(where, "origin xyz", "0 0 0" if pose is None else
                           pose.get("xyz", "0 0 0"), 3)
        rpy = self.numbers(where, "origin rpy", "0 0 0" if pose is None else
                           pose.get("rpy", "0 0 0"), 3)
        geometry = elem.find("geometry")
        if geometry is None or len(geometry) == 0:
            raise self.error(where, "no <geometry>")
        geo = geometry[0]
        mesh_file = None
        if geo.tag == "box":
            size = self.positive(where, "box size", geo.get("size"), 3)
        elif geo.tag == "cylinder":
            size = (self.positive(where, "cylinder radius", geo.get("radius"), 1)[0],
                    self.positive(where, "cylinder length", geo.get("length"), 1)[0])
        elif geo.tag == "sphere":
            size = self.positive(where, "sphere radius", geo.get("radius"), 1)
        elif geo.tag == "mesh":
            size = self.numbers(where, "mesh scale", geo.get("scale", "1 1 1"), 3)
            mesh_file = self.mesh_file(where, geo.get("filename"))
        else:
            raise self.error(where, f"unknown geometry <{geo.tag}>")
        rgba = self.material(where, elem.find("material")) if origin == "visual" else DEFAULT_RGBA
        return VisualSpec(
            link=link,
            kind=geo.tag,
            size=tuple(size),
            R_LV=rpy_to_matrix(rpy),
            p_LV=np.array(xyz),
            rgba=rgba,
            mesh_file=mesh_file,
            origin=origin,
        )


def link_visuals(
    description: URDFDescription,
    *,
    mesh_dirs: Sequence[str | Path] = (),
    package_paths: Mapping[str, str | Path] | None = None,
    collision_fallback: bool = True,
    max_mesh_bytes: int | None = None,
) -> dict[str, tuple[VisualSpec, ...]]:
    """The drawable geometry of every link that has some, in document order.

    Args:
        description: The validated URDF (``uvms.description``).
        mesh_dirs: Folders where relative mesh paths and ``package://`` URIs of
            packages not in ``package_paths`` are looked up (after the URDF file's
            own folder).
        package_paths: Package name -> its root folder: ``package://NAME/REST`` is
            ``package_paths[NAME]/REST`` and may be read from inside that folder only.
        collision_fallback: Draw a link that has no ``<visual>`` from its
            ``<collision>`` shapes.
        max_mesh_bytes: Largest mesh file read [bytes]; default
            :data:`uvms_pin.limits.MAX_MESH_BYTES` (``UVMS_MAX_MESH_BYTES``).

    Returns:
        Link name -> its geometries; links with nothing to draw are left out.

    Raises:
        ExportError: for a mesh whose real path lies outside the URDF's folder,
            ``mesh_dirs`` and ``package_paths`` (module docstring).
        VisualizationError: for a malformed ``<visual>``, an unknown geometry, or a
            mesh file that is missing, too large or in a format the viewer cannot read.
    """
    reader = _Reader(description, [Path(d) for d in mesh_dirs], dict(package_paths or {}),
                     MAX_MESH_BYTES.value(max_mesh_bytes))
    out: dict[str, tuple[VisualSpec, ...]] = {}
    for elem in description.source.root.findall("link"):
        name = elem.get("name", "")
        specs = [reader.geometry(name, i, v, "visual")
                 for i, v in enumerate(elem.findall("visual"))]
        if not specs and collision_fallback:
            specs = [reader.geometry(name, i, c, "collision")
                     for i, c in enumerate(elem.findall("collision"))]
        if specs:
            out[name] = tuple(specs)
    return out
