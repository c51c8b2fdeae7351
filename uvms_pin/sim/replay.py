"""Rebuild the model a trajectory was computed with, from the trajectory's metadata."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from hydrodynamics import Fluid, HydrodynamicsError
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.sim.trajectory import Trajectory, TrajectoryFileError
from uvms_pin.system import UVMS

__all__ = ["model_for_trajectory"]


def model_for_trajectory(
    trajectory: Trajectory,
    *,
    package_paths: Mapping[str, str | Path] | None = None,
    mesh_dirs: Sequence[str | Path] = (),
) -> UVMS:
    """The UVMS described by ``trajectory.meta`` (URDF text, fluid, options, locks).

    Args:
        trajectory: The trajectory.
        package_paths: Package roots for the URDF's ``package://`` meshes, name -> folder
            (the metadata name no folder: a trajectory never decides what is read).
        mesh_dirs: Folders for the URDF's relative mesh paths.

    Raises:
        TrajectoryFileError: when the metadata lack the URDF text.
        ModelMismatchError: when the rebuilt model does not fit the arrays.
    """
    meta = trajectory.meta
    text = meta.get("urdf_text")
    if not text:
        raise TrajectoryFileError("the trajectory does not carry its URDF (meta['urdf_text'])")
    try:
        fluid = Fluid(**meta["fluid"]) if "fluid" in meta else None
    except (HydrodynamicsError, TypeError) as exc:
        raise TrajectoryFileError(f"the trajectory's meta['fluid'] = {meta['fluid']!r} is not "
                                  f"a fluid: {exc}") from exc
    # files written before the closed-form lines existed used Gauss-Legendre strips
    try:
        hydro = (HydroOptions(**{"exact_line_drag": False, **meta["hydro"]}) if "hydro" in meta
                 else None)
    except TypeError as exc:
        raise TrajectoryFileError(f"the trajectory's meta['hydro'] = {meta['hydro']!r} are "
                                  f"not hydrodynamic options: {exc}") from exc
    locked = meta.get("locked_joints", {})
    how = meta.get("description", {})
    if not isinstance(how, dict) or how.get("mesh_volume", "mesh") not in ("mesh", "hull") or (
            not isinstance(how.get("continuous_unlimited", False), bool)):
        raise TrajectoryFileError(f"the trajectory's meta['description'] = {how!r} is not "
                                  "{'mesh_volume': 'mesh' or 'hull', 'continuous_unlimited': "
                                  "bool}")
    uvms = UVMS.from_urdf_text(text, fluid=fluid, hydro=hydro, locked_joints=tuple(locked),
                               lock_positions=locked, package_paths=package_paths,
                               mesh_dirs=mesh_dirs,
                               mesh_volume=how.get("mesh_volume", "mesh"),
                               continuous_unlimited=how.get("continuous_unlimited", False))
    trajectory.check_model(uvms.nq, uvms.nv, uvms.joint_names)
    return uvms
