"""``uvms info``: a model's joints, bodies, parameters' sources and net buoyancy."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from uvms_pin._text import printable
from uvms_pin.cli.actuators_info import print_actuators
from uvms_pin.cli.args import urdf_file
from uvms_pin.cli.description import add_description_arguments, description_kwargs, model_source
from uvms_pin.cli.exits import EXIT_OK
from uvms_pin.cli.fluid import add_fluid_arguments, fluid_from_arguments
from uvms_pin.cli.model import add_model_arguments, load_model, model_from_arguments
from uvms_pin.cli.tables import print_table

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["add_command", "cmd_info"]


def _format_range(lo: float, hi: float, kind: str) -> str:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "unbounded"
    if kind == "prismatic":
        return f"[{lo:+.3f}, {hi:+.3f}] m (span {hi - lo:.3f} m)"
    lo_deg, hi_deg = math.degrees(lo), math.degrees(hi)
    return f"[{lo_deg:+.1f}, {hi_deg:+.1f}] deg (span {hi_deg - lo_deg:.1f} deg)"


def cmd_info(args: argparse.Namespace) -> int:
    """Print the model summary."""
    if args.list:
        return _print_model_list()
    args.urdf = model_source(args)
    command_fluid = fluid_from_arguments(args)
    model = model_from_arguments(args, command_fluid.fluid)
    kwargs = description_kwargs(args)
    uvms = load_model(model, fluid=command_fluid.fluid, **kwargs)
    rho = uvms.fluid.rho
    desc = uvms.description
    print(printable(f"model      {desc.robot_name}  "
                    f"({uvms.path or 'built from the bundled preset'})"))
    print(f"which      {model.label}")
    print(f"nq = {uvms.nq}, nv = {uvms.nv}   (q = [p_W(3), quat xyzw(4), joints]; "
          f"v = [u v w p q r, joint rates])")
    _print_locks(uvms, kwargs["locked_joints"])  # type: ignore[arg-type]
    source = command_fluid.sources(uvms.fluid_sources)
    print(f"fluid      rho = {rho:g} kg/m^3 ({source['rho']}), g = {uvms.fluid.g:g} m/s^2 "
          f"({source['g']}), current = {uvms.fluid.current.tolist()} m/s "
          f"({source['current']})")
    print("\njoints")
    print_table(("name", "type", "range"),
                 [(n, desc.joints[n].type, _format_range(desc.joints[n].lower,
                                                          desc.joints[n].upper,
                                                          desc.joints[n].type))
                  for n in uvms.joint_names])
    print_actuators(uvms)
    print("\nbodies")
    rows = []
    for row in uvms.bodies:
        cds = sorted(set(row.hydro.drag_coefficients))
        rows.append((row.name, row.joint_name, row.shape_summary, f"{row.mass:.4g}",
                     f"{row.volume:.4e}", f"{rho * row.volume:.4g}",
                     "/".join(f"{c:g}" for c in cds) if cds else "-"))
    print_table(("link", "joint", "shape", "mass kg", "volume m^3", "displaced kg", "C_D"),
                 rows, right=(False, False, False, True, True, True, True))
    _print_roles(uvms)
    print("\nrigid bodies as simulated (Pinocchio, fixed and locked links lumped; checked "
          "against the file)")
    inertias = [(uvms.model.names[jid], uvms.model.inertias[jid])
                for jid in range(1, uvms.model.njoints)]
    print_table(("joint", "mass kg", "center of mass in the joint frame m"),
                 [(name, f"{inertia.mass:.4g}", " ".join(f"{x:+.4g}" for x in inertia.lever))
                  for name, inertia in inertias], right=(False, True, False))
    print("\nhydrodynamic parameters from")
    for block in desc.hydro_parameters.blocks:
        print(f"  plugin block read: {block}")
    _print_parameter_sources(uvms)
    inferred = _mesh_values_used(uvms)
    if inferred:
        print("\ninferred from collision meshes (docs/urdf.md)")
        print_table(None, inferred)
    _print_unused_meshes(uvms)
    total_v = uvms.total_volume
    net = rho * total_v - uvms.total_mass
    print(f"\ntotal      mass {uvms.total_mass:.4g} kg, volume {total_v:.4e} m^3, "
          f"displaced {rho * total_v:.4g} kg, net buoyancy {net:+.4g} kg")
    root = uvms.bodies.rows[0] if len(uvms.bodies) else None
    if root is not None and root.name == desc.root_link and total_v > root.volume:
        ratio = (total_v - root.volume) / root.volume
        print(f"volume ratio V_manipulator / V_vehicle = {100 * ratio:.3f} %")
    _print_equilibrium(uvms)
    _print_measurement(uvms)
    _print_ignored(uvms)
    return 0


def _print_measurement(uvms: UVMS) -> None:
    """The file's ``<measurement>`` (what ``uvms replay`` applies), when it has one."""
    m = uvms.measurement
    if m.empty:
        return
    parts = []
    if m.imu_link is not None:
        rpy = " ".join(f"{x:g}" for x in m.imu_rpy)  # type: ignore[union-attr]
        parts.append(f"IMU on link '{m.imu_link}', rpy {rpy} rad")
    if m.clock_shift is not None:
        parts.append(f"IMU/mocap clock {m.clock_shift:g} s behind the joint log")
    print(printable(f"measurement  {'; '.join(parts)} (<measurement>: applied by uvms "
                    "replay)"))


def _print_model_list() -> int:
    """``uvms info --list``: one line per bundled model and preset."""
    from uvms_pin.readers.model_names import CATALOG

    print("bundled models and presets (--model NAME, uvms urdf --preset NAME; '-' and '_' "
          "are alike)")
    print_table(("name", "what"), [(e.name + "".join(f", {a}" for a in e.aliases), e.summary)
                                    for e in CATALOG])
    return EXIT_OK


_MESH_QUANTITY_PARAMETER = {"volume": "volume", "center of buoyancy": "center_of_buoyancy",
                            "added mass": "added_mass", "drag": "damping"}
"""The parameter of :meth:`LinkHydroParameters.parameter_sources` each mesh value is."""


def _mesh_values_used(uvms: UVMS) -> list[tuple[str, str, str]]:
    """``(link, quantity, how)`` of every value a collision mesh gives that the body uses.

    A value the file gives explicitly (a UUV block's volume, say) replaces the mesh's,
    so it is not listed as inferred.
    """
    params = uvms.description.hydro_parameters
    rows = []
    for row in uvms.bodies:
        entry = params.links.get(row.name)
        used = (entry.parameter_sources(has_shapes=True) if entry is not None else None)
        for placed in row.hydro.shapes:
            if placed.shape.kind != "mesh":
                continue
            for quantity, source in placed.shape.sources:  # type: ignore[attr-defined]
                parameter = _MESH_QUANTITY_PARAMETER.get(quantity)
                if used is None or parameter is None or used[parameter].startswith("shape"):
                    rows.append((row.name, quantity, source))
    return rows


def _print_locks(uvms: UVMS, asked: tuple[str, ...] | None) -> None:
    """The locked joints, one line per reason (:func:`uvms_pin.readers.locking.lock_reasons`)."""
    from uvms_pin.readers.locking import lock_reasons

    reasons = lock_reasons(uvms.description, uvms.locked_joints, asked)
    groups: dict[str, list[str]] = {}
    for name, value in uvms.locked_joints.items():
        groups.setdefault(reasons[name], []).append(f"{name} at {value:g}")
    for reason, joints in groups.items():
        print(printable(f"locked     {reason}: {', '.join(joints)}"))


def _print_roles(uvms: UVMS) -> None:
    """The links with mass and no hydrodynamics, one line each kind (Gazebo's semantics)."""
    from uvms_pin.readers.merged_bodies import ROLE_MASS_ONLY, ROLE_MERGED

    roles = uvms.description.hydro_roles
    mass_only = [n for n in uvms.bodies.names if roles[n].kind == ROLE_MASS_ONLY]
    if mass_only:
        print(printable("mass only, no buoyancy or added mass (no collision geometry, as in "
                        f"Gazebo): {', '.join(mass_only)}"))
    merged: dict[str, list[str]] = {}
    for name in uvms.bodies.names:
        if roles[name].kind == ROLE_MERGED:
            merged.setdefault(roles[name].body, []).append(name)
    for body, links in merged.items():
        print(printable(f"merged into the body the plugin block of '{body}' describes (fixed "
                        f"joints, as Gazebo merges links; mass and inertia only): "
                        f"{', '.join(links)}"))


def _print_ignored(uvms: UVMS) -> None:
    """What the file holds that the model does not use, grouped by reason."""
    from uvms_pin.readers.ignored import summarize_ignored

    groups = summarize_ignored(uvms.description.ignored)
    if not groups:
        return
    print("\nignored (read, no effect on this model; docs/urdf.md)")
    for reason, count, names in groups:
        print(printable(f"  {count} x {reason}: {names}"))


def _print_parameter_sources(uvms: UVMS) -> None:
    """The table of where each body's hydrodynamic parameters came from."""
    params = uvms.description.hydro_parameters
    header = ("link", "volume", "center of buoyancy", "added mass", "damping", "C_D")
    rows, hints = [], {}
    for row in uvms.bodies:
        entry = params.links.get(row.name)
        if entry is None or not uvms.description.hydro_roles[row.name].has_hydrodynamics:
            continue
        src = entry.parameter_sources(has_shapes=bool(row.hydro.shapes))
        rows.append(tuple(map(printable, (row.name, src["volume"], src["center_of_buoyancy"],
                                          src["added_mass"], src["damping"],
                                          src["drag_coefficient"]))))
        hints[rows[-1][0]] = entry.hints
    widths = [max(len(r[i]) for r in [header, *rows]) + 2 for i in range(len(header))]
    for r in [header, *rows]:
        print("  " + "".join(f"{cell:<{w}}" for cell, w in zip(r, widths)).rstrip())
        for hint in hints.get(r[0], {}).values():
            print(f"  {'':<{widths[0]}}read, no effect: {printable(hint)}")


def _print_unused_meshes(uvms: UVMS) -> None:
    """The open collision meshes accepted because their link is given every value."""
    rows = [(name, Path(c.mesh_path or "").name, f"open surface ({c.unused}): contact and "
             "visuals only; the link is given every value it would give (sources above)")
            for name, link in uvms.description.links.items() for c in link.collisions
            if c.kind == "mesh" and c.shape is None]
    if rows:
        print("\ncollision meshes not used for hydrodynamics (docs/urdf.md)")
        print_table(("link", "mesh", "why"), rows)


def _print_equilibrium(uvms: object) -> None:
    """The static attitude at the neutral joint positions (:func:`uvms_pin.trim.equilibrium`)."""
    from uvms_pin.trim import TrimError, equilibrium

    try:
        eq = equilibrium(uvms)  # type: ignore[arg-type]
    except TrimError as exc:
        print(f"equilibrium  none: {exc}")
        return
    print(f"equilibrium  (joints at zero) roll {eq.roll_deg:+.2f} deg, pitch "
          f"{eq.pitch_deg:+.2f} deg, net force {eq.net_force:+.3g} N, depth drift "
          f"{eq.depth_drift:+.3g} m/s, |c_B - c_G| = {1000 * eq.righting_arm:.1f} mm")


def add_command(sub: argparse._SubParsersAction) -> None:
    """Register ``uvms info``."""
    p = sub.add_parser(
        "info", help="print the model summary of a URDF (default: bundled UVMS)",
        description="Print a model's joints, bodies (shapes, masses, volumes, C_D), rigid "
                    "bodies as simulated, where each hydrodynamic parameter came from, and "
                    "the net buoyancy; says which model it is (literal Table 40.2, trimmed, "
                    "or a URDF file).",
        epilog="example: uvms info --trim --fresh-water")
    p.add_argument("urdf", nargs="?", type=urdf_file, default=None,
                   help="URDF file or bundled model name, as --model (default: bundled model)")
    add_model_arguments(p)
    p.add_argument("--keep-claw", action="store_true", help="do not lock the claw joint")
    p.add_argument("--list", action="store_true",
                   help="list the bundled models and presets (one line each) and exit")
    add_fluid_arguments(p)
    add_description_arguments(p)
    p.set_defaults(handler=cmd_info)
