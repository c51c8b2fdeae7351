"""The meshcat scene of a UVMS motion: geometry, look, camera, path and current.

Scene tree (meshcat paths)::

    /meshcat/world                      W, shifted by -c so that the point of interest
                                        c sits at the viewer's orbit center (c moves
                                        with the vehicle when the camera follows it)
    /meshcat/world/links/<link>         link frame L: animated pose in W
    /meshcat/world/links/<link>/visual_<i>            T_LV (static; collision_<i>
                                                      when drawn from collisions)
    /meshcat/world/links/<link>/visual_<i>/<object>   the geometry
    /meshcat/world/path                 the vehicle's path (line through its origin)
    /meshcat/current                    the current as an arrow (when non-zero), near
                                        the orbit center: W's directions, not W's origin
    /meshcat/world/axes                 W's axes (x red, y green, z blue)

Underwater look: a dark blue gradient background, no ground grid, no viewer axes.
The camera is set through the viewer's ``/Cameras/default/rotated/<object>`` node
(meshcat's camera is a child of a frame turned so that three.js's y-up camera
sees W's z up); Pinocchio's MeshcatVisualizer camera helpers are not used.
"""

from __future__ import annotations

import math
import re
import uuid
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import defusedxml.ElementTree as SafeET
import numpy as np
import umsgpack
from defusedxml import DefusedXmlException
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import URDFError
from uvms_pin.readers.xml_text import check_nesting_depth, decode_xml
from uvms_pin.viz._meshcat import Visualizer
from uvms_pin.viz._meshcat import geometry as mg
from uvms_pin.viz.errors import VisualizationError
from uvms_pin.viz.visuals import MESH_FORMATS, VisualSpec

__all__ = [
    "BACKGROUND_TOP",
    "BACKGROUND_BOTTOM",
    "CameraView",
    "CURRENT_PATH",
    "WORLD_PATH",
    "MeshFileGeometry",
    "collada_without_images",
    "link_path",
    "add_underwater_look",
    "add_link_geometry",
    "add_vehicle_path",
    "add_current_arrow",
    "add_world_axes",
    "CAMERA_MODES",
    "frame_camera",
    "set_camera",
    "world_track",
]

FloatArray = NDArray[np.float64]

WORLD_PATH = "/meshcat/world"
"""Scene node of the world frame W."""

CURRENT_PATH = "/meshcat/current"
"""Scene node of the current arrow."""

BACKGROUND_TOP: tuple[int, int, int] = (16, 62, 104)
"""Background color at the top of the view (red, green, blue in 0..255)."""

BACKGROUND_BOTTOM: tuple[int, int, int] = (2, 12, 30)
"""Background color at the bottom of the view (red, green, blue in 0..255)."""

PATH_COLOR = 0x8FD8FF
CURRENT_COLOR = 0x3FE0C8
FIELD_OF_VIEW_DEG = 45.0
VIEW_DIRECTION_W = (1.3, -1.2, 0.55)
"""Direction from the scene's middle to the camera, in W: front-left, slightly above."""

_CAMERA_PATH = "/Cameras/default/rotated/<object>"
_PATH_POINTS = 2000
"""At most this many points on the vehicle's path line (it is decimated beyond)."""

_NAMESPACE = uuid.UUID("5d6b1f5e-3c1a-4f7e-9a51-75766d732d70")
_STL_EXT = 0x12  # msgpack-lite extension type of a Uint8Array
_DAE_IMAGES = re.compile(r"<library_images\b(?:[^>]*?/>|.*?</library_images\s*>)", re.DOTALL)


def _uuid(*parts: str) -> str:
    """A deterministic three.js uuid, so that the same export gives the same file."""
    return str(uuid.uuid5(_NAMESPACE, "/".join(parts)))


def link_path(link: str) -> str:
    """Scene path of a link's frame (``/`` in names would split the path: replaced)."""
    return f"{WORLD_PATH}/links/{link.replace('/', '_')}"


def _rgb_int(rgba: Sequence[float]) -> int:
    r, g, b = (max(0, min(255, round(255 * c))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def _rotation_x(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def _translation(p: ArrayLike) -> FloatArray:
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=np.float64)
    return T


class MeshFileGeometry(mg.Geometry):
    """A mesh file's content for the viewer's loaders (STL, OBJ or COLLADA)."""

    def __init__(self, data: bytes | str, mesh_format: str):
        super().__init__()
        self.data = data
        self.mesh_format = mesh_format

    def lower(self, object_data: Any) -> dict[str, Any]:
        """The geometry as three.js JSON with meshcat's ``_meshfile_geometry`` type."""
        data = umsgpack.Ext(_STL_EXT, self.data) if isinstance(self.data, bytes) else self.data
        return {"uuid": self.uuid, "type": "_meshfile_geometry", "format": self.mesh_format,
                "data": data}


def _geometry(spec: VisualSpec) -> tuple[mg.Geometry, FloatArray]:
    """The meshcat geometry of a visual and the transform of its node in L."""
    if spec.kind == "box":
        return mg.Box(list(spec.size)), spec.T_LV
    if spec.kind == "sphere":
        return mg.Sphere(spec.size[0]), spec.T_LV
    if spec.kind == "cylinder":
        radius, length = spec.size
        # three.js cylinders lie along y, URDF cylinders along z: turn y onto z.
        return mg.Cylinder(length, radius), spec.T_LV @ _rotation_x(math.pi / 2)
    if spec.kind == "mesh" and spec.mesh_file is not None:
        fmt = MESH_FORMATS[spec.mesh_file.suffix.lower()]
        where = f"link '{spec.link}': mesh '{spec.mesh_file}'"
        try:
            raw = spec.mesh_file.read_bytes()
            data: bytes | str = raw if fmt != "obj" else raw.decode("utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise VisualizationError(f"{where}: cannot read it: {exc}") from exc
        if fmt == "dae":
            data = collada_without_images(raw, where)
        return MeshFileGeometry(data, fmt), spec.T_LV
    raise VisualizationError(f"link '{spec.link}': cannot draw a '{spec.kind}'")


def collada_without_images(raw: bytes, where: str) -> str:
    """A COLLADA file's text with its texture images removed, for the offline page.

    Texture images would be fetched by the viewer at view time: they are dropped (the
    URDF's color is used; OBJ material libraries are never loaded). The file is
    decoded and checked as every XML document (:mod:`uvms_pin.readers.xml_text`) and a
    DTD is refused, so that no entity can hide an image from the stripping (the
    browser's parser would expand it); the stripped text is parsed again and must
    hold no ``<library_images>``.

    Raises:
        VisualizationError: naming ``where`` for a file that declares a DTD or
            entities, is malformed, or still names an image after stripping.
    """
    try:
        text = decode_xml(raw, None)
        check_nesting_depth(text)
        stripped = _DAE_IMAGES.sub("", text)
        root = SafeET.fromstring(stripped, forbid_dtd=True, forbid_entities=True,
                                 forbid_external=True)
    except URDFError as exc:
        raise VisualizationError(f"{where}: {exc}") from None
    except DefusedXmlException:
        raise VisualizationError(f"{where}: the COLLADA file declares a DTD or entities, "
                                 "which are refused (an entity could fetch a texture "
                                 "from the network)") from None
    except SafeET.ParseError as exc:
        raise VisualizationError(f"{where}: malformed COLLADA XML: {exc}") from None
    if any(elem.tag.rsplit("}", 1)[-1] == "library_images" for elem in root.iter()):
        raise VisualizationError(f"{where}: the COLLADA file still has <library_images> "
                                 "after they were removed; refused, the page would fetch "
                                 "their images")
    return stripped


def add_underwater_look(vis: Visualizer) -> None:
    """Dark blue gradient background; hide the viewer's ground grid and axes."""
    # The bundled viewer (main.min.js) takes these colors in [0, 1].
    vis["/Background"].set_property("top_color", [c / 255.0 for c in BACKGROUND_TOP])
    vis["/Background"].set_property("bottom_color", [c / 255.0 for c in BACKGROUND_BOTTOM])
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)


def add_link_geometry(vis: Visualizer, visuals: Mapping[str, Sequence[VisualSpec]]
                      ) -> dict[str, int]:
    """Put every link's geometry under its link node.

    Args:
        vis: The visualizer (recording).
        visuals: Link name -> its geometries (:func:`uvms_pin.viz.visuals.link_visuals`).

    Returns:
        Link name -> number of geometry objects added.
    """
    counts = {}
    for link, specs in visuals.items():
        for i, spec in enumerate(specs):
            node = f"{link_path(link)}/{spec.origin}_{i}"
            geometry, T_LV = _geometry(spec)
            material = mg.MeshPhongMaterial(color=_rgb_int(spec.rgba), opacity=spec.rgba[3],
                                            transparent=spec.rgba[3] < 1.0)
            obj = mg.Mesh(geometry, material)
            geometry.uuid = _uuid(node, "geometry")
            material.uuid = _uuid(node, "material")
            obj.uuid = _uuid(node, "object")
            vis[node].set_object(obj)
            vis[node].set_transform(T_LV)
        counts[link] = len(specs)
    return counts


def add_vehicle_path(vis: Visualizer, p_WB: FloatArray) -> None:
    """The vehicle's path: a line through its origin's positions p_WB [m], (F, 3), in W."""
    p_WB = np.asarray(p_WB, dtype=np.float64)
    if len(p_WB) > _PATH_POINTS:
        keep = np.unique(np.linspace(0, len(p_WB) - 1, _PATH_POINTS).round().astype(int))
        p_WB = p_WB[keep]
    geometry = mg.PointsGeometry(p_WB.T.astype(np.float32))
    material = mg.LineBasicMaterial(color=PATH_COLOR, opacity=0.8, transparent=True)
    line = mg.Line(geometry, material)
    node = f"{WORLD_PATH}/path"
    geometry.uuid, material.uuid, line.uuid = (_uuid(node, k) for k in ("g", "m", "o"))
    vis[node].set_object(line)


def add_current_arrow(vis: Visualizer, v_c_W: ArrayLike, anchor: ArrayLike,
                      length: float) -> bool:
    """The ocean current as an arrow along v_c_W, drawn only when the current is non-zero.

    The arrow is not in the W node (which the camera may shift frame by frame) but
    beside it, in axes parallel to W's, so that it stays in view.

    Args:
        vis: The visualizer (recording).
        v_c_W: Current velocity in W [m/s], (3,).
        anchor: Where the arrow's middle is, relative to the orbit center, along
            W's axes [m], (3,).
        length: Drawn length of the arrow [m] (its direction is the information;
            the speed goes into the page's caption).

    Returns:
        True when an arrow was added.
    """
    v_c_W = np.asarray(v_c_W, dtype=np.float64)
    speed = float(np.linalg.norm(v_c_W))
    if not speed > 0.0:
        return False
    y = v_c_W / speed
    helper = np.eye(3)[int(np.argmin(np.abs(y)))]
    x = np.cross(y, helper)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, y, np.cross(x, y)])  # the arrow's y axis along v_c
    T[:3, 3] = np.asarray(anchor, dtype=np.float64) - 0.5 * length * y
    node = CURRENT_PATH
    vis[node].set_transform(T)
    parts = {
        "shaft": (mg.Cylinder(0.75 * length, 0.025 * length), 0.375 * length),
        "head": (mg.Cylinder(0.25 * length, radiusTop=0.0, radiusBottom=0.07 * length),
                 0.875 * length),
    }
    for name, (geometry, y_mid) in parts.items():
        material = mg.MeshPhongMaterial(color=CURRENT_COLOR, opacity=0.9, transparent=True)
        obj = mg.Mesh(geometry, material)
        part = f"{node}/{name}"
        geometry.uuid, material.uuid, obj.uuid = (_uuid(part, k) for k in ("g", "m", "o"))
        vis[part].set_object(obj)
        vis[part].set_transform(_translation([0.0, y_mid, 0.0]))
    return True


def add_world_axes(vis: Visualizer, scale: float,
                   origin_W: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
    """W's axes (parallel to W), ``scale`` [m] long, drawn at ``origin_W`` [m] (meshcat's triad).

    The vehicle starts at W's origin, where the triad would sit inside it: the
    export draws it beside the robot instead (:func:`axes_origin`).
    """
    triad = mg.triad(scale)
    node = f"{WORLD_PATH}/axes"
    triad.geometry.uuid, triad.material.uuid, triad.uuid = (
        _uuid(node, k) for k in ("g", "m", "o"))
    vis[node].set_object(triad)
    vis[node].set_transform(_translation(origin_W))


def axes_origin(p_WL: FloatArray, radii: Sequence[float]) -> FloatArray:
    """Where W's axes are drawn: beside the robot's start pose, on the camera's side [m], (3,).

    On the vertical edge ``(x_max, y_min)`` of the box that holds every link's
    sphere at the first frame (the front-left edge, which the camera looks at),
    at mid-height, moved out by a twentieth of the box's diagonal: outside the
    vehicle and inside the view.

    Args:
        p_WL: Link origins in W [m], (F, L, 3).
        radii: Per link, the radius [m] of a sphere about its origin that holds
            its geometry, (L,).
    """
    p0 = np.asarray(p_WL, dtype=np.float64)[0]
    reach = np.asarray(radii, dtype=np.float64)[:, None]
    lo, hi = np.min(p0 - reach, axis=0), np.max(p0 + reach, axis=0)
    margin = 0.05 * float(np.linalg.norm(hi - lo))
    return np.array([hi[0] + margin, lo[1] - margin, 0.5 * (lo[2] + hi[2])])


@dataclass(frozen=True)
class CameraView:
    """Where the viewer looks.

    The viewer orbits about its origin; the world node W is shifted by
    ``-center_W`` (per frame when the camera follows the vehicle) so that the
    point of interest sits there.

    Attributes:
        mode: 'fixed' (one view holds the whole motion), 'follow' (the view
            moves with the vehicle) or 'arm' (it moves with the vehicle, framing
            the manipulator).
        center_W: The point at the orbit center at each frame, in W [m], (F, 3);
            the same row repeated for 'fixed'.
        radius: Radius [m] of a sphere about the center that holds what is shown.
        distance: Camera distance from the center [m].
    """

    mode: str
    center_W: FloatArray
    radius: float
    distance: float


CAMERA_MODES = ("auto", "fixed", "follow", "arm")
"""``auto`` follows the vehicle when its path is longer than the robot is wide;
``arm`` follows the manipulator, close enough that it fills the view."""


def _bounds(points: FloatArray, reach: FloatArray) -> tuple[FloatArray, FloatArray]:
    return np.min(points - reach, axis=(0, 1)), np.max(points + reach, axis=(0, 1))


def frame_camera(p_WL: FloatArray, radii: Sequence[float], mode: str = "auto") -> CameraView:
    """A view of the motion: the whole of it ('fixed') or the robot around the vehicle.

    Args:
        p_WL: Link origins in W [m], (F, L, 3); link 0 is the vehicle (root link).
        radii: Per link, the radius [m] of a sphere about its origin that holds
            its geometry, (L,).
        mode: One of :data:`CAMERA_MODES`.

    Raises:
        VisualizationError: for an unknown mode.
    """
    if mode not in CAMERA_MODES:
        raise VisualizationError(f"camera must be one of {CAMERA_MODES}, got {mode!r}")
    p_WL = np.asarray(p_WL, dtype=np.float64)
    reach = np.asarray(radii, dtype=np.float64)[None, :, None]
    lo, hi = _bounds(p_WL, reach)
    p_WB = p_WL[:, :1, :]
    rel_lo, rel_hi = _bounds(p_WL - p_WB, reach)
    robot_radius = max(0.5 * float(np.linalg.norm(rel_hi - rel_lo)), 0.25)
    path_length = float(np.linalg.norm(np.ptp(p_WB[:, 0], axis=0)))
    if mode == "auto":
        mode = "follow" if path_length > 2.0 * robot_radius else "fixed"
    if mode == "fixed":
        center = np.repeat((0.5 * (lo + hi))[None, :], len(p_WL), axis=0)
        radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.25)
    elif mode == "arm" and p_WL.shape[1] > 1:  # the links after the vehicle, all frames
        arm_lo, arm_hi = _bounds(p_WL[:, 1:] - p_WB, reach[:, 1:])
        center = p_WB[:, 0] + 0.5 * (arm_lo + arm_hi)
        radius = max(0.5 * float(np.linalg.norm(arm_hi - arm_lo)), 0.05)
    else:
        center = p_WB[:, 0] + 0.5 * (rel_lo + rel_hi)
        radius = robot_radius
    distance = radius / math.sin(math.radians(FIELD_OF_VIEW_DEG) / 2.0)
    return CameraView(mode=mode, center_W=center, radius=radius, distance=distance)


def set_camera(vis: Visualizer, view: CameraView) -> None:
    """Shift W so that ``view.center_W[0]`` is the orbit center and place the camera.

    For a 'follow' view the shift is animated too (see :func:`world_track`).
    """
    vis[WORLD_PATH].set_transform(_translation(-view.center_W[0]))
    direction = np.asarray(VIEW_DIRECTION_W, dtype=np.float64)
    d_W = view.distance * direction / np.linalg.norm(direction)
    camera = vis[_CAMERA_PATH]
    camera.set_property("fov", FIELD_OF_VIEW_DEG)
    camera.set_property("near", max(1.0e-3, 0.01 * view.distance))
    camera.set_property("far", 10.0 * (view.distance + view.radius) + 100.0)
    # The camera's parent is turned by +90 deg about x: W (x, y, z) is (x, -z, y) there.
    camera.set_property("position", [float(d_W[0]), float(d_W[2]), float(-d_W[1])])


def world_track(view: CameraView) -> tuple[FloatArray, FloatArray]:
    """Position (F, 3) [m] and quaternion (F, 4) tracks of the W node for ``view``."""
    position = -view.center_W
    quaternion = np.zeros((len(position), 4))
    quaternion[:, 3] = 1.0
    return position, quaternion
