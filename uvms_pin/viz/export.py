"""Export a simulated motion as one self-contained HTML animation.

:func:`export_html` records a meshcat scene without a server (a
:class:`~uvms_pin.viz.recorder.CommandRecorder` as the Visualizer's window):

1. the trajectory is resampled at ``fps`` on the configuration manifold
   (:mod:`uvms_pin.viz.sampling`);
2. the world pose of every drawn link at every frame comes from the Pinocchio
   BODY frames (:mod:`uvms_pin.viz.poses`): fixed and locked joints included;
3. the geometry of the URDF's ``<visual>`` elements is sent once
   (:mod:`uvms_pin.viz.visuals`, :mod:`uvms_pin.viz.scene`) and only the link
   transforms are animated: one float32 position and quaternion track per link
   (:mod:`uvms_pin.viz.animation`);
4. the commands go into a page with meshcat's viewer script inlined
   (:mod:`uvms_pin.viz.page`), written atomically.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uvms_pin._files import atomic_write_text
from uvms_pin.errors import ExportError
from uvms_pin.readers import mesh_roots
from uvms_pin.sim.trajectory import Trajectory, quaternion_to_rotation
from uvms_pin.system import UVMS
from uvms_pin.viz._meshcat import Visualizer
from uvms_pin.viz.animation import TransformAnimation
from uvms_pin.viz.forces import add_constraint_arrows, constraint_arrows
from uvms_pin.viz.overlay import OverlayTable, overlay_table
from uvms_pin.viz.page import build_page
from uvms_pin.viz.poses import link_poses
from uvms_pin.viz.recorder import CommandRecorder
from uvms_pin.viz.sampling import check_fps, check_samples, frame_times, sample_configurations
from uvms_pin.viz.scene import (
    BACKGROUND_BOTTOM,
    WORLD_PATH,
    add_current_arrow,
    add_link_geometry,
    add_underwater_look,
    add_vehicle_path,
    add_world_axes,
    axes_origin,
    frame_camera,
    link_path,
    set_camera,
    world_track,
)
from uvms_pin.viz.visuals import link_visuals

__all__ = ["export_html", "record_animation", "RecordedAnimation"]


@dataclass(frozen=True)
class RecordedAnimation:
    """The recorded scene of a motion, before it becomes a page.

    Attributes:
        recorder: The meshcat commands, in order.
        links: Links that are drawn (and animated), in URDF order.
        frame_times: Times of the animation frames [s], (F,).
        duration: Length of the animation [s] (the trajectory's duration).
        caption: The line the page shows at the bottom left.
        overlay: Time, roll, pitch, depth and joint angles of every frame.
    """

    recorder: CommandRecorder
    links: tuple[str, ...]
    frame_times: np.ndarray
    duration: float
    caption: str
    overlay: OverlayTable


def _check_output(path: Path) -> None:
    if path.is_dir():
        raise ExportError(f"cannot write '{path}': it is a directory")
    folder = path.parent if str(path.parent) else Path()
    if not folder.is_dir():
        raise ExportError(f"cannot write '{path}': the folder '{folder}' does not exist")


def record_animation(
    uvms: UVMS,
    trajectory: Trajectory,
    *,
    fps: float = 30.0,
    autoplay: bool = True,
    loop: bool = False,
    show_path: bool = True,
    show_current: bool = True,
    show_axes: bool = True,
    camera: str = "auto",
    mesh_dirs: Sequence[str | Path] = (),
    package_paths: Mapping[str, str | Path] | None = None,
    collision_fallback: bool = True,
    max_frames: int | None = None,
    max_mesh_bytes: int | None = None,
    show_forces: bool = True,
) -> RecordedAnimation:
    """Record the meshcat scene and animation of ``trajectory`` (no server, no file).

    Arguments as :func:`export_html`.
    """
    fps = check_fps(fps)
    trajectory.check_model(uvms.nq, uvms.nv, uvms.joint_names)
    t, q = check_samples(trajectory.t, trajectory.q, uvms.nq)
    times = frame_times(t, fps, max_frames=max_frames)
    q_frames = sample_configurations(uvms.model, t, q, times)

    # the package roots the model was loaded with (user roots, installed example-robot-data),
    # then those given here
    desc = uvms.description
    packages = {**mesh_roots(desc.source.path, desc.package_paths)[0], **(package_paths or {})}
    visuals = link_visuals(desc, mesh_dirs=mesh_dirs, package_paths=packages,
                           collision_fallback=collision_fallback,
                           max_mesh_bytes=max_mesh_bytes)
    root = uvms.description.root_link
    links = [root] + [name for name in visuals if name != root]
    poses = link_poses(uvms.model, links, q_frames)
    radii = [max((v.radius for v in visuals.get(name, ())), default=0.0) for name in links]
    view = frame_camera(poses.p_WL, radii, camera)

    recorder = CommandRecorder()
    vis = Visualizer(window=recorder)
    add_underwater_look(vis)
    set_camera(vis, view)
    add_link_geometry(vis, visuals)
    drawn = [j for j, name in enumerate(links) if name in visuals]
    for j in drawn:
        T_WL = np.eye(4)
        T_WL[:3, :3] = quaternion_to_rotation(poses.quat_WL[0, j])
        T_WL[:3, 3] = poses.p_WL[0, j]
        vis[link_path(links[j])].set_transform(T_WL)
    if show_path and len(times) > 1:
        add_vehicle_path(vis, poses.p_WL[:, 0])
    if show_axes:
        add_world_axes(vis, 0.3 * view.radius, axes_origin(poses.p_WL, radii))
    speed = float(np.linalg.norm(uvms.fluid.current))
    current_drawn = show_current and uvms.hydro.current and add_current_arrow(
        vis, uvms.fluid.current,
        np.array([0.0, 0.0, 0.8 * view.radius]), 0.5 * view.radius)

    duration = float(times[-1] - times[0])
    animation = TransformAnimation((times - times[0]) * fps, fps)
    for j in drawn:
        animation.set_track(link_path(links[j]), poses.p_WL[:, j], poses.quat_WL[:, j])
    largest = add_constraint_arrows(
        vis, animation, constraint_arrows(uvms.model, trajectory, times, q_frames),
        0.4 * view.radius) if show_forces else 0.0
    if view.mode in ("follow", "arm"):
        animation.set_track(WORLD_PATH, *world_track(view))
    vis.set_animation(animation, play=autoplay, repetitions=math.inf if loop else 1)

    name = uvms.description.robot_name or "uvms"
    caption = f"{name}: {duration:.2f} s, {len(times)} frames at {fps:g} fps"
    if view.mode == "follow":
        caption += "; camera follows the vehicle"
    elif view.mode == "arm":
        caption += "; camera follows the arm"
    if current_drawn:
        caption += f"; current {speed:.3g} m/s (arrow)"
    if largest > 0.0:
        caption += f"; constraint forces (arrows, the longest {largest:.3g} N)"
    return RecordedAnimation(recorder=recorder, links=tuple(links[j] for j in drawn),
                             frame_times=times, duration=duration, caption=caption,
                             overlay=overlay_table(uvms, times, q_frames))


def export_html(
    uvms: UVMS,
    trajectory: Trajectory,
    path: str | Path,
    *,
    fps: float = 30.0,
    autoplay: bool = True,
    loop: bool = False,
    show_path: bool = True,
    show_current: bool = True,
    show_axes: bool = True,
    camera: str = "auto",
    show_controls: bool = True,
    show_overlay: bool = True,
    mesh_dirs: Sequence[str | Path] = (),
    package_paths: Mapping[str, str | Path] | None = None,
    collision_fallback: bool = True,
    title: str | None = None,
    max_frames: int | None = None,
    max_mesh_bytes: int | None = None,
    show_forces: bool = True,
) -> Path:
    """Write an HTML file that plays ``trajectory`` in a browser, offline.

    The file holds meshcat's viewer and the scene; it needs no Python, no server
    and no network. meshcat's control panel plays, pauses, resets and scrubs the
    animation (in real time; its ``timeScale`` slows it down or speeds it up).
    ``file.html#t=2.5`` opens it paused at 2.5 s.

    Args:
        uvms: The system the trajectory was computed with (e.g.
            ``uvms_pin.sim.model_for_trajectory(trajectory)``).
        trajectory: The motion: times [s] and configurations
            ``[p_W [m], quaternion x y z w, joints [rad or m]]``.
        path: Output file (``.html``).
        fps: Animation frame rate [1/s]; the trajectory is interpolated on the
            configuration manifold at ``t0 + k/fps`` and at its end time.
        autoplay: Start playing when the page opens.
        loop: Repeat forever (else play once).
        show_path: Draw the vehicle's path (its origin) as a line.
        show_current: Draw the ocean current ``uvms.fluid.current`` as an arrow
            when it is non-zero and acts (``uvms.hydro.current``).
        show_axes: Draw W's axes (x red, y green, z blue), beside the robot's start
            pose rather than at W's origin, inside the vehicle.
        camera: 'fixed': one view holds the whole motion; 'follow': the view
            moves with the vehicle (W's axes and the path line show its drift);
            'arm': it follows the vehicle and frames the manipulator (the 150 mm arm
            is small next to the 700 mm vehicle); 'auto': follow when the
            vehicle's path is longer than the robot is wide, else fixed. The mouse
            orbits, zooms and pans in every mode.
        show_controls: Open meshcat's control panel when the page opens.
        show_overlay: Print the time, roll, pitch, depth and joint angles of the
            frame shown, above the caption (:mod:`uvms_pin.viz.overlay`).
        mesh_dirs: Folders where mesh files named by the URDF are looked up
            (see :mod:`uvms_pin.viz.visuals`).
        package_paths: Package name -> root folder, for ``package://NAME/...``
            meshes, added to the package roots the model was loaded with
            (``UVMS.from_urdf(package_paths=...)`` and an installed
            ``example-robot-data``). A mesh is read only from inside the URDF's own
            folder, ``mesh_dirs`` or these folders (docs/robustness.md).
        collision_fallback: Draw links without ``<visual>`` from their collisions.
        title: Page title; default the model's name.
        max_frames: Most animation frames; default :data:`uvms_pin.limits.MAX_FRAMES`
            (``UVMS_MAX_FRAMES``), checked before the frames are computed.
        max_mesh_bytes: Largest mesh file embedded [bytes]; default
            :data:`uvms_pin.limits.MAX_MESH_BYTES` (``UVMS_MAX_MESH_BYTES``).
        show_forces: Draw a run's constraint forces as arrows (:mod:`uvms_pin.viz.forces`).

    Returns:
        The path written.

    Raises:
        ExportError: when the file cannot be written (nothing is left behind), or
            for a mesh outside the folders it may be read from.
        ModelMismatchError: when the trajectory does not fit the model.
        StateError: for non-finite or decreasing times or configurations.
        VisualizationError: for a bad ``fps``, more frames than ``max_frames``, a
            malformed ``<visual>`` or a missing, too large or unreadable mesh file.
    """
    path = Path(path)
    _check_output(path)
    recorded = record_animation(
        uvms, trajectory, fps=fps, autoplay=autoplay, loop=loop, show_path=show_path,
        show_current=show_current, show_axes=show_axes, camera=camera, mesh_dirs=mesh_dirs,
        package_paths=package_paths, collision_fallback=collision_fallback,
        max_frames=max_frames, max_mesh_bytes=max_mesh_bytes, show_forces=show_forces,
    )
    name = uvms.description.robot_name or "uvms"
    page = build_page(
        recorded.recorder.packets,
        title=title if title is not None else f"{name} (uvms-pin)",
        caption=recorded.caption,
        show_controls=show_controls,
        background=BACKGROUND_BOTTOM,
        overlay_json=recorded.overlay.to_json() if show_overlay else None,
    )
    return atomic_write_text(path, page)
