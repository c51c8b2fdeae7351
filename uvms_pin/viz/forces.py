"""The constraint forces of a trajectory as arrows in the HTML export.

A trajectory of a run with contacts (:mod:`uvms_pin.sim.constrained`) holds one force
array per constraint and, in ``meta["constraints"]``, each one's kind, frame and points.
Each force is drawn as an arrow from its point of application along the force on the
robot: a plane contact's at each of its points, an anchor's at its point, a weld's
linear part at its frame's origin (rotated to the world). The forces are interpolated
linearly at the frame times; every arrow's length is its force over the largest force
of the run times a drawn length, so the longest is that length (the caption gives its
value in newtons); a zero force is drawn as a point.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.sim.trajectory import Trajectory
from uvms_pin.viz._meshcat import Visualizer
from uvms_pin.viz.animation import TransformAnimation
from uvms_pin.viz.errors import VisualizationError
from uvms_pin.viz.scene import WORLD_PATH, _uuid

__all__ = ["FORCES_PATH", "ForceArrow", "constraint_arrows", "add_constraint_arrows"]

FloatArray = NDArray[np.float64]

FORCES_PATH = f"{WORLD_PATH}/constraint_forces"
"""Scene node of the constraint force arrows."""

FORCE_COLOR = 0xFF8C3F
_KINDS = ("Weld", "Grasp", "PointAnchor", "PlaneContact")
_WRENCHES = ("Weld", "Grasp")  # a LOCAL wrench at the frame (a grasp: the handle's)


@dataclass(frozen=True)
class ForceArrow:
    """One arrow over the frames: its name, points (F, 3) [m] and forces (F, 3) [N], W."""

    name: str
    points: FloatArray
    forces: FloatArray


def _entry(entry: Any, k: int) -> tuple[str, str, FloatArray]:
    """``(kind, frame, points (n, 3))`` of a ``meta["constraints"]`` entry, checked."""
    ok = isinstance(entry, dict) and entry.get("kind") in _KINDS \
        and isinstance(entry.get("frame"), str) and entry.get("index") == k
    points = np.zeros((1, 3))
    if ok and entry["kind"] not in _WRENCHES:
        try:
            points = np.array(entry["points"] if entry["kind"] == "PlaneContact"
                              else [entry["point"]], dtype=np.float64)
        except (KeyError, TypeError, ValueError):
            ok = False
        ok = ok and points.ndim == 2 and points.shape[1:] == (3,) and len(points) > 0 \
            and bool(np.all(np.isfinite(points)))
    if not ok:
        raise VisualizationError(f"trajectory meta constraints[{k}] is not a constraint "
                                 f"description (index, kind, frame, points): {entry!r:.80}")
    return entry["kind"], entry["frame"], points


def constraint_arrows(model: pin.Model, trajectory: Trajectory, times: FloatArray,
                      q_frames: FloatArray) -> list[ForceArrow]:
    """The arrows of ``trajectory``'s constraint forces at the frame ``times``."""
    entries = trajectory.meta.get("constraints", [])
    if not trajectory.constraint_forces:
        return []
    if not isinstance(entries, list) or len(entries) != len(trajectory.constraint_forces):
        raise VisualizationError("trajectory meta constraints do not describe its "
                                 f"{len(trajectory.constraint_forces)} constraint arrays")
    data = model.createData()
    arrows = []
    for k, entry in enumerate(entries):
        kind, frame, points = _entry(entry, k)
        values = trajectory.constraint_forces.get(str(k))
        n = len(points)
        want = {"Weld": (6,), "Grasp": (6,), "PointAnchor": (3,), "PlaneContact": (n, 3)}[kind]
        if values is None or values.shape[1:] != want or not model.existFrame(frame):
            raise VisualizationError(f"trajectory constraint {k} ({kind} on '{frame}') does "
                                     f"not fit the model or its description")
        flat = values.reshape(len(values), -1)
        at = np.column_stack([np.interp(times, trajectory.t, c) for c in flat.T])
        fid = model.getFrameId(frame)
        p = np.zeros((len(times), n, 3))
        f = at[:, :3].reshape(-1, 1, 3) if kind != "PlaneContact" else at.reshape(-1, n, 3)
        f = f.copy()
        for i, q in enumerate(q_frames):
            pin.framesForwardKinematics(model, data, q)
            oMf = data.oMf[fid]
            p[i] = points @ oMf.rotation.T + oMf.translation
            if kind in _WRENCHES:  # LOCAL wrench: its force in the world
                f[i, 0] = oMf.rotation @ f[i, 0]
        arrows += [ForceArrow(f"{k}_{j}", p[:, j], f[:, j]) for j in range(n)]
    return arrows


def add_constraint_arrows(vis: Visualizer, animation: TransformAnimation,
                          arrows: list[ForceArrow], length: float) -> float:
    """Draw and animate ``arrows`` (module docstring); the largest force [N] (0: none)."""
    largest = max((float(np.linalg.norm(a.forces, axis=1).max()) for a in arrows),
                  default=0.0)
    if not largest > 0.0:
        return 0.0
    y = np.array([0.0, 1.0, 0.0])
    for arrow in arrows:
        node = f"{FORCES_PATH}/{arrow.name}"
        parts = {"shaft": (mg.Cylinder(0.75, 0.02 * length), 0.375),
                 "head": (mg.Cylinder(0.25, radiusTop=0.0, radiusBottom=0.05 * length),
                          0.875)}
        for name, (geometry, y_mid) in parts.items():
            material = mg.MeshPhongMaterial(color=FORCE_COLOR, opacity=0.9, transparent=True)
            obj = mg.Mesh(geometry, material)
            part = f"{node}/{name}"
            geometry.uuid, material.uuid, obj.uuid = (_uuid(part, k) for k in ("g", "m", "o"))
            vis[part].set_object(obj)
            T = np.eye(4)
            T[1, 3] = y_mid
            vis[part].set_transform(T)
        magnitude = np.linalg.norm(arrow.forces, axis=1)
        quaternions = np.array([
            pin.Quaternion.FromTwoVectors(y, f / m).coeffs() if m > 0 else [0, 0, 0, 1.0]
            for f, m in zip(arrow.forces, magnitude, strict=True)])
        scale = np.ones((len(magnitude), 3))
        scale[:, 1] = np.maximum(magnitude / largest * length, 1e-6)  # the length along y
        animation.set_track(node, arrow.points, quaternions, scale)
    return largest
