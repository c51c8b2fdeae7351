"""Switches and numerical settings of the hydrodynamic terms."""

from __future__ import annotations

from dataclasses import dataclass, replace

from hydrodynamics import CUBOID_DRAG_METHODS, DEFAULT_DRAG_ORDER, Fluid
from uvms_pin.errors import UVMSError

__all__ = ["HydroOptions", "TERMS", "OptionsError", "resolve_environment"]

TERMS: tuple[str, ...] = ("added_mass", "drag", "buoyancy", "gravity")
"""Names of the environment's generalized-force terms, in the order they are reported."""


class OptionsError(UVMSError, ValueError):
    """An invalid :class:`HydroOptions` value."""


@dataclass(frozen=True)
class HydroOptions:
    """Which environment terms act, and how drag is integrated.

    Attributes:
        added_mass: Added mass in the mass matrix and its velocity terms (eq. 40.2).
        drag: Strip-theory drag (eqs. 40.3-40.8) and the per-body damping law
            (:mod:`hydrodynamics.damping`).
        buoyancy: Buoyancy at the center of buoyancy (eq. 40.9).
        gravity: Gravity on the rigid mass (eq. 40.9).
        current: Use the fluid's current (otherwise the water is still).
        cuboid_drag: ``"two_axis"`` (paper, eqs. 40.5-40.7) or ``"face_integral"``.
        drag_order: Gauss-Legendre points per strip direction (>= 1) of the strips
            that are integrated numerically: cylinders (eq. 40.8), the face integral,
            and the two-axis lines when ``exact_line_drag`` is off.
        exact_line_drag: Integrate the straight strip lines of the two-axis cuboid
            scheme in closed form (:mod:`hydrodynamics.line_drag`: exact, and
            cheaper than the strips); False uses ``drag_order`` Gauss-Legendre points.
    """

    added_mass: bool = True
    drag: bool = True
    buoyancy: bool = True
    gravity: bool = True
    current: bool = True
    cuboid_drag: str = "two_axis"
    drag_order: int = DEFAULT_DRAG_ORDER
    exact_line_drag: bool = True

    def __post_init__(self) -> None:
        for name in ("added_mass", "drag", "buoyancy", "gravity", "current", "exact_line_drag"):
            if not isinstance(getattr(self, name), bool):
                raise OptionsError(f"HydroOptions.{name} must be True or False, got "
                                   f"{getattr(self, name)!r}")
        if self.cuboid_drag not in CUBOID_DRAG_METHODS:
            raise OptionsError(
                f"HydroOptions.cuboid_drag must be one of {CUBOID_DRAG_METHODS}, "
                f"got {self.cuboid_drag!r}"
            )
        if isinstance(self.drag_order, bool) or not isinstance(self.drag_order, int) or (
            self.drag_order < 1
        ):
            raise OptionsError(f"HydroOptions.drag_order must be an integer >= 1, got "
                               f"{self.drag_order!r}")

    @staticmethod
    def rigid() -> HydroOptions:
        """No environment at all: the rigid multibody in vacuum without gravity."""
        return HydroOptions(added_mass=False, drag=False, buoyancy=False, gravity=False)

    @staticmethod
    def only(*terms: str, current: bool = True) -> HydroOptions:
        """Options with just the given terms on (names from :data:`TERMS`)."""
        bad = [t for t in terms if t not in TERMS]
        if bad:
            raise OptionsError(f"unknown terms {bad}; known: {TERMS}")
        return HydroOptions(**{t: (t in terms) for t in TERMS}, current=current)

    def replace(self, **changes: object) -> HydroOptions:
        """A copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]

    @property
    def enabled_terms(self) -> tuple[str, ...]:
        """Names of the terms that are on."""
        return tuple(t for t in TERMS if getattr(self, t))


def resolve_environment(
    fluid: Fluid | None, hydro: HydroOptions | None
) -> tuple[Fluid, HydroOptions]:
    """The defaults (``Fluid()``, ``HydroOptions()``) for None, and type checks.

    Raises:
        OptionsError: when ``fluid`` is not a Fluid or ``hydro`` not a HydroOptions.
    """
    fluid = Fluid() if fluid is None else fluid
    hydro = HydroOptions() if hydro is None else hydro
    if not isinstance(fluid, Fluid):
        raise OptionsError(f"fluid must be a hydrodynamics.Fluid, got {fluid!r}")
    if not isinstance(hydro, HydroOptions):
        raise OptionsError(f"hydro must be a HydroOptions, got {hydro!r}")
    return fluid, hydro
