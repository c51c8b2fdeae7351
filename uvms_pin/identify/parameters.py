"""The named physical parameters an identification can fit (:func:`parameter_catalog`).

Each :class:`ParameterSpec` is one number of the model or of its measurement, with
its unit, meaning, prior (the model's value), physical bounds and the coordinate the
fit moves:

* ``"log"``: a positive quantity (a volume, a damping or added-inertia coefficient, a
  drag coefficient, a volume scale) is ``p = prior * exp(x)``, so that every ``x``
  gives a positive value (masses and volumes positive, damping dissipative, added
  inertia positive: by parametrization, not by rejection);
* ``"linear"``: a position or an angle is ``p = prior + typical * x``.

The vehicle is the root link (``URDFDescription.root_link``); the arm's links are the
other links with hydrodynamics. Where each value goes in the model is its
:class:`Target`: an edit of the description (:mod:`uvms_pin.identify.model_at`), or
the measurement (the IMU's mounting, the clock shift; :mod:`uvms_pin.identify.measurement`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from uvms_pin.errors import UVMSError

__all__ = ["IdentifyError", "Target", "ParameterSpec", "parameter_catalog", "select",
           "with_bounds", "AXES", "arm_links", "own_volume"]

AXES = ("x", "y", "z")
_ROTATIONS = ("roll", "pitch", "yaw")


class IdentifyError(UVMSError, ValueError):
    """An identification cannot run (unknown parameter, bad bounds, a trial too short...)."""


@dataclass(frozen=True)
class Target:
    """Where a parameter's value goes.

    Attributes:
        quantity: ``center_of_buoyancy``, ``center_of_mass``, ``volume``,
            ``linear_damping``, ``quadratic_damping``, ``added_mass`` (a diagonal
            entry), ``drag_coefficient``, ``arm_volume_scale`` (every arm link's
            volume times the value), ``imu_rotation`` (roll, pitch, yaw of the IMU
            in the vehicle frame, URDF rpy) or ``clock_shift``.
        link: The link edited (None for the arm scale and the measurement).
        index: The component (0-2 for a vector, 0-5 for a diagonal entry), or None.
    """

    quantity: str
    link: str | None = None
    index: int | None = None

    @property
    def measurement(self) -> bool:
        """The value belongs to the measurement, not to the dynamics."""
        return self.quantity in ("imu_rotation", "clock_shift")


@dataclass(frozen=True)
class ParameterSpec:
    """One identifiable parameter (module docstring).

    Attributes:
        name: Its name (``cob_z``, ``drag_alpha_wrist_link``, ``clock_shift``...).
        unit: SI unit of :attr:`prior` and the bounds.
        meaning: What it is, in a sentence.
        prior: The model's value.
        lower: Smallest accepted value (same unit).
        upper: Largest accepted value.
        scale: ``"log"`` or ``"linear"`` (module docstring).
        typical: The unit step of ``x`` for a linear parameter (its size of interest).
        target: Where the value goes.
    """

    name: str
    unit: str
    meaning: str
    prior: float
    lower: float
    upper: float
    scale: str
    typical: float
    target: Target

    def value(self, x: float) -> float:
        """The physical value at the fit coordinate ``x``."""
        return self.prior * math.exp(x) if self.scale == "log" else self.prior + self.typical * x

    def slope(self, x: float) -> float:
        """``d value / d x``."""
        return self.prior * math.exp(x) if self.scale == "log" else self.typical

    def coordinate(self, value: float) -> float:
        """The fit coordinate of a physical value (inverse of :meth:`value`)."""
        if self.scale == "log":
            return math.log(value / self.prior)
        return (value - self.prior) / self.typical

    @property
    def bounds(self) -> tuple[float, float]:
        """(lower, upper) in the fit coordinate."""
        return self.coordinate(self.lower), self.coordinate(self.upper)


def _positive(name: str, unit: str, meaning: str, prior: float, target: Target,
              factor: float = 10.0) -> ParameterSpec | None:
    """A log-scaled positive parameter within ``[prior / factor, prior * factor]``.

    None when the model's value is 0 (no prior to scale; the model has no such term).
    """
    if not (prior > 0.0 and math.isfinite(prior)):
        return None
    return ParameterSpec(name, unit, meaning, float(prior), prior / factor, prior * factor,
                         "log", 1.0, target)


def _offset(name: str, unit: str, meaning: str, prior: float, half_range: float,
            typical: float, target: Target) -> ParameterSpec:
    return ParameterSpec(name, unit, meaning, float(prior), prior - half_range,
                         prior + half_range, "linear", typical, target)


def _diagonal(matrix: Any) -> np.ndarray | None:
    if matrix is None:
        return None
    m = np.asarray(matrix, dtype=np.float64)
    return np.diag(m) if m.ndim == 2 else m


def _vehicle_parameters(uvms: Any, own_com: np.ndarray) -> list[ParameterSpec | None]:
    desc = uvms.description
    vehicle = desc.root_link
    override = desc.links[vehicle].override
    cob = (np.asarray(override.center_of_buoyancy, dtype=np.float64)
           if override is not None and override.center_of_buoyancy is not None
           else uvms.bodies[vehicle].center_of_buoyancy_L)
    out: list[ParameterSpec | None] = []
    for i, axis in enumerate(AXES):
        out.append(_offset(f"cob_{axis}", "m", f"vehicle centre of buoyancy, {axis} in the "
                           "vehicle frame", cob[i], 0.05, 0.001,
                           Target("center_of_buoyancy", vehicle, i)))
    for i, axis in enumerate(AXES):
        out.append(_offset(f"com_{axis}", "m", f"vehicle link's centre of mass "
                           f"(<inertial><origin>), {axis} in the vehicle frame", own_com[i],
                           0.05, 0.001, Target("center_of_mass", vehicle, i)))
    volume = own_volume(uvms, vehicle)
    out.append(_positive("volume", "m^3", "vehicle link's displaced volume (sets the net "
                         "buoyancy)", volume if volume is not None else 0.0,
                         Target("volume", vehicle), factor=1.5))
    lin = _diagonal(override.linear_damping if override is not None else None)
    quad = _diagonal(override.quadratic_damping if override is not None else None)
    added = _diagonal(override.added_mass if override is not None else None)
    for i, rot in enumerate(_ROTATIONS):
        if lin is not None:
            out.append(_positive(f"linear_damping_{rot}", "N m s/rad", f"vehicle {rot} "
                                 "linear damping (diagonal of D_L)", lin[3 + i],
                                 Target("linear_damping", vehicle, 3 + i)))
    for i, rot in enumerate(_ROTATIONS):
        if quad is not None:
            out.append(_positive(f"quadratic_damping_{rot}", "N m s^2/rad^2", f"vehicle "
                                 f"{rot} quadratic damping (diagonal of Q)", quad[3 + i],
                                 Target("quadratic_damping", vehicle, 3 + i)))
    for i, rot in enumerate(_ROTATIONS):
        if added is not None:
            out.append(_positive(f"added_inertia_{rot}", "kg m^2", f"vehicle {rot} added "
                                 "inertia (diagonal of M_A)", added[3 + i],
                                 Target("added_mass", vehicle, 3 + i)))
    return out


def own_volume(uvms: Any, link: str) -> float:
    """A link's own displaced volume [m^3]: its ``<volume>`` (or plugin block's), else its shapes'.

    A link with lumped loads always has the element (the loads are its children).
    """
    override = uvms.description.links[link].override
    if override is not None and override.volume is not None:
        return float(override.volume)
    return float(uvms.bodies[link].volume) if link in uvms.bodies.names else 0.0


def arm_links(uvms: Any) -> tuple[str, ...]:
    """The links other than the vehicle that are bodies in the water (drag or volume)."""
    vehicle = uvms.description.root_link
    arrays = uvms.body_arrays
    with_strips = set(np.asarray(arrays.strip_body).tolist()) | set(
        np.asarray(arrays.segment_body).tolist())
    return tuple(row.name for i, row in enumerate(uvms.bodies)
                 if row.name != vehicle and (i in with_strips or row.volume > 0.0))


def _arm_parameters(uvms: Any) -> list[ParameterSpec | None]:
    desc = uvms.description
    out: list[ParameterSpec | None] = []
    arm = arm_links(uvms)
    for link in arm:
        override = desc.links[link].override
        cd = override.drag_coefficient if override is not None else None
        out.append(_positive(f"drag_{link}", "1", f"drag coefficient C_D of the arm link "
                             f"{link}'s strips", cd if cd is not None else 0.0,
                             Target("drag_coefficient", link)))
    if any(own_volume(uvms, link) for link in arm):
        out.append(_positive("arm_volume_scale", "1", "the arm links' volumes (their "
                             "buoyancy, e.g. foam) times this factor", 1.0,
                             Target("arm_volume_scale"), factor=3.0))
    return out


def _measurement_parameters(shift_prior: float, rpy_prior: Sequence[float]
                            ) -> list[ParameterSpec | None]:
    out: list[ParameterSpec | None] = [
        _offset(f"imu_{rot}", "rad", f"IMU mounting rotation in the vehicle frame, {rot} "
                "(URDF rpy)", rpy_prior[i], math.radians(10.0), math.radians(0.1),
                Target("imu_rotation", None, i)) for i, rot in enumerate(_ROTATIONS)]
    out.append(_offset("clock_shift", "s", "the IMU's clock runs this much behind the joint "
                       "log", shift_prior, 1.0, 0.01, Target("clock_shift")))
    return out


def parameter_catalog(uvms: Any, own_com: Sequence[float], *, clock_shift: float = 0.0,
                      imu_rpy: Sequence[float] = (0.0, 0.0, 0.0)
                      ) -> dict[str, ParameterSpec]:
    """Every parameter the model offers, by name, in a fixed order.

    Args:
        uvms: The model (its vehicle is the root link).
        own_com: The vehicle link's own ``<inertial><origin>`` [m] (lumped loads
            excluded), the prior of ``com_*``.
        clock_shift: Prior of the clock shift [s].
        imu_rpy: Prior of the IMU mounting rotation [rad].

    A term the model does not have (no damping on the vehicle, no arm) gives no
    parameter: its value 0 cannot be scaled.
    """
    specs = (_vehicle_parameters(uvms, np.asarray(own_com, dtype=np.float64))
             + _arm_parameters(uvms) + _measurement_parameters(clock_shift, imu_rpy))
    return {s.name: s for s in specs if s is not None}


def select(catalog: Mapping[str, ParameterSpec], names: Sequence[str]) -> list[ParameterSpec]:
    """The parameters named, in the catalog's order.

    Raises:
        IdentifyError: for a name the model does not offer (the offered names listed).
    """
    unknown = [n for n in names if n not in catalog]
    if unknown:
        raise IdentifyError(f"unknown parameter {unknown[0]!r} for this model; it offers: "
                            f"{', '.join(catalog)}")
    wanted = set(names)
    return [s for n, s in catalog.items() if n in wanted]


def with_bounds(catalog: Mapping[str, ParameterSpec],
                bounds: Mapping[str, tuple[float, float]]) -> dict[str, ParameterSpec]:
    """The catalog with the bounds given (physical units) replacing the defaults.

    Raises:
        IdentifyError: for an unknown name, bounds not finite or not ordered, a log
            parameter's bound <= 0, or bounds that exclude the prior.
    """
    out = dict(catalog)
    for name, (lo, hi) in bounds.items():
        if name not in catalog:
            raise IdentifyError(f"--bounds: unknown parameter {name!r}; the model offers: "
                                f"{', '.join(catalog)}")
        spec = catalog[name]
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise IdentifyError(f"--bounds {name}: need finite LOW < HIGH, got {lo!r}:{hi!r}")
        if spec.scale == "log" and lo <= 0.0:
            raise IdentifyError(f"--bounds {name}: a positive quantity's lower bound must be "
                                f"> 0, got {lo!r}")
        if not lo <= spec.prior <= hi:
            raise IdentifyError(f"--bounds {name}: [{lo!r}, {hi!r}] excludes the prior "
                                f"{spec.prior!r} {spec.unit}")
        out[name] = replace(spec, lower=float(lo), upper=float(hi))
    return out
