"""A compact meshcat animation: one position and one quaternion track per body.

meshcat's own :class:`meshcat.animation.Animation` writes every key as a
``{"time": ..., "value": [...]}`` map of float64 numbers (about 107 bytes per body
and frame). The viewer hands each clip to three.js's ``AnimationClip.parse``,
which also accepts a track as flat ``times`` and ``values`` arrays; packed as
``Float32Array`` (msgpack extension 0x17, as meshcat packs geometry buffers) a
body costs 36 bytes per frame: 4 for each of the two time stamps, 12 for the
position, 16 for the quaternion. Times are given in frames and the clip carries
the frame rate, as in meshcat (three.js divides the times by ``fps``).

:class:`TransformAnimation` lowers to the list that ``meshcat.commands.SetAnimation``
expects, so it is sent with ``Visualizer.set_animation``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import umsgpack
from numpy.typing import NDArray

from uvms_pin.viz.errors import VisualizationError

__all__ = ["FLOAT32_ARRAY_EXT", "TransformAnimation", "float32_ext"]

FloatArray = NDArray[np.float64]

FLOAT32_ARRAY_EXT = 0x17
"""msgpack extension type the viewer's decoder (msgpack-lite) turns into a Float32Array."""


def float32_ext(values: FloatArray) -> umsgpack.Ext:
    """``values`` flattened (C order) as a msgpack Float32Array extension."""
    return umsgpack.Ext(FLOAT32_ARRAY_EXT,
                        np.ascontiguousarray(values, dtype="<f4").reshape(-1).tobytes())


class TransformAnimation:
    """Position and orientation tracks of scene nodes, one clip per node.

    Args:
        frames: Key times in frames (``(t - t0) * fps``), (F,), increasing.
        fps: Frame rate [1/s] the key times are counted in.
        name: Clip name shown in the viewer's "Animations" folder.
    """

    def __init__(self, frames: FloatArray, fps: float, name: str = "default"):
        frames = np.asarray(frames, dtype=np.float64).reshape(-1)
        if frames.size == 0 or np.any(np.diff(frames) <= 0.0):
            raise VisualizationError("animation key times must be increasing")
        self.frames = frames
        self.fps = float(fps)
        self.name = name
        self.tracks: dict[str, tuple[FloatArray, FloatArray]] = {}
        self.scales: dict[str, FloatArray] = {}

    def set_track(self, path: str, position: FloatArray, quaternion_xyzw: FloatArray,
                  scale: FloatArray | None = None) -> None:
        """Animate the node at ``path`` (a meshcat path such as ``/meshcat/world/x``).

        Args:
            path: Scene path of the node.
            position: Node origin in its parent frame [m], (F, 3).
            quaternion_xyzw: Node orientation in its parent frame, (F, 4) (x, y, z, w).
            scale: Node scale along its axes, (F, 3) (a ``.scale`` track), or None.
        """
        position = np.asarray(position, dtype=np.float64)
        quaternion_xyzw = np.asarray(quaternion_xyzw, dtype=np.float64)
        count = self.frames.size
        if position.shape != (count, 3) or quaternion_xyzw.shape != (count, 4):
            raise VisualizationError(
                f"track '{path}' needs positions ({count}, 3) and quaternions ({count}, 4), "
                f"got {position.shape} and {quaternion_xyzw.shape}")
        self.tracks[path] = (position, quaternion_xyzw)
        if scale is not None:
            scale = np.asarray(scale, dtype=np.float64)
            if scale.shape != (count, 3):
                raise VisualizationError(f"track '{path}' needs scales ({count}, 3), got "
                                         f"{scale.shape}")
            self.scales[path] = scale

    @property
    def duration(self) -> float:
        """Length of the clip [s]."""
        return float(self.frames[-1] / self.fps)

    def lower(self) -> list[dict[str, Any]]:
        """The clips in meshcat's ``set_animation`` format."""
        out = []
        for path, (position, quaternion) in self.tracks.items():
            tracks = [
                {"name": ".position", "type": "vector3",
                 "times": float32_ext(self.frames), "values": float32_ext(position)},
                {"name": ".quaternion", "type": "quaternion",
                 "times": float32_ext(self.frames), "values": float32_ext(quaternion)},
            ]
            if path in self.scales:
                tracks.append({"name": ".scale", "type": "vector3",
                               "times": float32_ext(self.frames),
                               "values": float32_ext(self.scales[path])})
            out.append({"path": path,
                        "clip": {"fps": self.fps, "name": self.name, "tracks": tracks}})
        return out
