"""``uvms info``'s thrusters and fins: what each is, its parameters and where they came from."""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

from uvms_pin._text import printable
from uvms_pin.cli.tables import print_table

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["print_actuators"]


def _vector(values: tuple[float, ...]) -> str:
    """Components to 4 digits; round-off of a rotation (|x| < 1e-12) printed as 0."""
    return " ".join(f"{(x if abs(x) >= 1e-12 else 0.0):+.4g}" for x in values)


def _range(lo: float, hi: float, unit: str) -> str:
    if lo == -math.inf and hi == math.inf:
        return "unbounded"
    return f"[{lo:g}, {hi:g}] {unit}"


def _parameters(obj: object) -> str:
    """``name value, ...`` of a frozen dataclass of numbers (a conversion, a lift model)."""
    parts = []
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        value = getattr(obj, f.name)
        if isinstance(value, tuple):
            parts.append(f"{f.name} [{' '.join(f'{x:g}' for x in value)}]")
        else:
            parts.append(f"{f.name} {value:g}")
    return ", ".join(parts)


def print_actuators(uvms: UVMS) -> None:
    """Print the thrusters and fins of a model (nothing when it has none)."""
    if uvms.thrusters:
        print("\nthrusters (command = force [N], positive along the direction; point and "
              "direction in the link's frame)")
        print_table(("name", "link", "point m", "direction", "force", "from"),
                    [(s.name, s.link, _vector(s.xyz), _vector(s.axis),
                      _range(s.min_force, s.max_force, "N"),
                      "<thruster>" if s.provenance is None else
                      f"UUV plugin, thrusterID {s.provenance.thruster_id}")
                     for s in uvms.thrusters])
        groups: dict[tuple[str, ...], list[str]] = {}
        for s in uvms.thrusters:
            model = s.provenance
            if model is None:
                continue
            conversion = type(model.conversion).__name__.removesuffix("Conversion")
            lines = (f"{model.plugin.split(' name=')[0]}>; gain {model.gain:g}, "
                     f"thrust_efficiency {model.thrust_efficiency:g}, "
                     f"propeller_efficiency {model.propeller_efficiency:g}, "
                     f"conversion {conversion} ({_parameters(model.conversion)})",
                     *model.notes)
            groups.setdefault(lines, []).append(s.name)
        _print_groups(groups)
    if uvms.fins:
        print("\nfins (UUV fin plugins; the angle [rad] is an input, simulate(fin_angles=...))")
        print_table(("name", "fin_id", "lumped into", "angle range", "lift/drag model"),
                    [(f.name, str(f.fin_id), f.parent,
                      _range(f.lower, f.upper, "rad"),
                      f"{type(f.lift_drag).__name__.removesuffix('LiftDrag')} "
                      f"({_parameters(f.lift_drag)})")
                     for f in uvms.fins])
        rho = uvms.fluid.rho
        fin_groups: dict[tuple[str, ...], list[str]] = {}
        for f in uvms.fins:
            lines = (f"{f.plugin.split(' name=')[0]}>", *f.notes)
            density = getattr(f.lift_drag, "fluid_density", None)
            if density is not None and density != rho:
                lines += (f"its fluid_density {density:g} kg/m^3 differs from the model's "
                          f"fluid, rho = {rho:g} kg/m^3; the fin's lift and drag use its own",)
            fin_groups.setdefault(lines, []).append(f.name)
        _print_groups(fin_groups)


def _print_groups(groups: dict[tuple[str, ...], list[str]]) -> None:
    """Each set of notes once, after the names of the actuators it is about."""
    for (first, *rest), names in groups.items():
        print(printable(f"  {', '.join(names)}: {first}"))
        for note in rest:
            print(printable(f"    {note}"))
