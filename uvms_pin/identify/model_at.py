"""The model at a set of parameter values, and the parameters' directions there.

:class:`ParametrizedModel` holds the model's description text; the model at values
``p`` is that text with the values written where they came from
(:func:`uvms_pin.readers.write_back.write_back`), read again by the project's own
reader: so ``identified.urdf`` is, by construction, the model the fit used.

A parameter's *direction* is the derivative of the compiled core's constants with
respect to its fit coordinate (:class:`uvms_pin.sim.sensitivities.ParameterDirection`).
The packing of a link's values into the core's rows (:mod:`uvms_pin.native.packing`)
is affine in each of the values identified here: ``rho g V`` and ``rho g V c_B``
in the volume and the centre of buoyancy, ``g m c_G`` in the centre of mass, ``M_A,J
= X^T M_A X`` in the added mass, the damping rows in the damping, the strips' and
lines' coefficients in C_D. The derivative of an affine map is exactly its difference
quotient at any step (up to the rounding of the two packings, relative 1e-16 of the
values):

    d c / d p = (c(p + h) - c(p)) / h,

and ``tests/identify/test_identify_derivatives.py`` checks that the second differences vanish.
Only the fields the strip, line and damping laws are linear in move (the
coefficients, the matrices); their geometry stays the model's, which is checked.
The centre of mass also moves the vehicle's rigid inertia, quadratically (the
parallel-axis term): its direction carries ``dI/dc`` of the root's spatial inertia
in closed form (:func:`com_inertia_direction`).
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from uvms_pin.identify.parameters import IdentifyError, ParameterSpec, arm_links, own_volume
from uvms_pin.native.packing import LAYOUT, FluidArrays

__all__ = ["ParametrizedModel", "com_inertia_direction", "constants_direction"]

FloatArray = np.ndarray


def com_inertia_direction(mass: float, com: FloatArray, axis: int) -> FloatArray:
    """``dI/dc_axis`` of a body's spatial inertia about its frame origin, linear first.

    ``I = [[m 1, -m [c]x], [m [c]x, I_c - m [c]x [c]x]]`` with the rotational inertia
    about the centre of mass ``I_c`` and the mass fixed: for ``dc = e_axis``,
    ``dI = [[0, -m [dc]x], [m [dc]x, -m ([dc]x [c]x + [c]x [dc]x)]]`` (6, 6).
    """
    dc = np.zeros(3)
    dc[axis] = 1.0
    C, D = pin.skew(np.asarray(com, dtype=np.float64)), pin.skew(dc)
    out = np.zeros((6, 6))
    out[:3, 3:] = -mass * D
    out[3:, :3] = mass * D
    out[3:, 3:] = -mass * (D @ C + C @ D)
    return out


def _field(kind: str, name: str) -> slice:
    offset, width = LAYOUT[kind]["fields"][name]
    return slice(offset, offset + width)


_LINEAR_FIELDS = {"strip": ("coef",), "line": ("coef",),
                  "damping": ("linear", "quadratic", "forward")}


def _direction_rows(kind: str, nominal: FloatArray, moved: FloatArray, h: float,
                    name: str) -> FloatArray:
    """Rows of ``kind``: the linear fields' slope, zero geometry.

    The direction's core takes the model's geometry (``ParameterDirection.from_constants``).
    """
    if nominal.shape != moved.shape:
        raise IdentifyError(f"internal: parameter {name} changes the number of {kind} rows")
    out = np.zeros_like(nominal)
    linear = [_field(kind, f) for f in _LINEAR_FIELDS[kind]]
    mask = np.ones(nominal.shape[1], dtype=bool)
    for s in linear:
        out[:, s] = (moved[:, s] - nominal[:, s]) / h
        mask[s] = False
    if not np.allclose(moved[:, mask], nominal[:, mask], rtol=1e-12, atol=1e-15):
        raise IdentifyError(f"internal: parameter {name} moves the geometry of {kind} rows")
    return out


def constants_direction(nominal: FluidArrays, moved: FluidArrays, h: float,
                        name: str) -> FluidArrays:
    """``d(constants)/dp = (moved - nominal) / h``, zero outside the laws' linear fields.

    The module docstring says why the difference is exact; the geometry must not have moved.
    """
    return replace(
        nominal,
        joint_fluid=(moved.joint_fluid - nominal.joint_fluid) / h,
        strips=_direction_rows("strip", nominal.strips, moved.strips, h, name),
        lines=_direction_rows("line", nominal.lines, moved.lines, h, name),
        damping=_direction_rows("damping", nominal.damping, moved.damping, h, name),
    )


class ParametrizedModel:
    """A model whose named parameters can be set (module docstring).

    Args:
        uvms: The model as loaded (its description's text, fluid, options and locks
            are kept).
        specs: The parameters the fit moves (the others stay at the model's values).
        load: Keyword arguments of :meth:`uvms_pin.UVMS.from_urdf_text` besides the
            text (package paths, mesh folders...).
    """

    def __init__(self, uvms: Any, specs: Sequence[ParameterSpec],
                 load: Mapping[str, Any] | None = None):
        from uvms_pin.readers.rpy import matrix_to_rpy
        from uvms_pin.studies.replay.setup import imu_rotation_in_body

        self.base = uvms
        self.specs = tuple(specs)
        self.source = uvms.description.source
        self.text = self.source.text
        path = uvms.description.source.path
        self._load = {"hydro": uvms.hydro, "locked_joints": tuple(uvms.locked_joints),
                      "lock_positions": dict(uvms.locked_joints),
                      "mesh_dirs": (str(Path(path).parent),) if path is not None else (),
                      **dict(load or {})}
        self._lock = threading.Lock()
        self._cache: dict[tuple[float, ...], Any] = {}
        self._cache_size = len(self.specs) + 4  # the nominal and each direction's model
        measurement = uvms.measurement  # what a replay of the model uses today
        self._base_shift = float(measurement.clock_shift or 0.0)
        self._base_rpy = np.asarray(matrix_to_rpy(imu_rotation_in_body(uvms, measurement)),
                                    dtype=np.float64)
        self._arm = arm_links(uvms)
        self._arm_volumes = {link: own_volume(uvms, link) for link in self._arm
                             if own_volume(uvms, link) > 0.0}

    # ----------------------------------------------------------------- edits
    def _base_value(self, link: str, quantity: str) -> Any:
        override = self.base.description.links[link].override
        if quantity == "center_of_mass":
            return np.array(own_center_of_mass(self.text, link))
        value = getattr(override, quantity, None) if override is not None else None
        if value is None and quantity == "center_of_buoyancy":  # from the shapes (catalog)
            value = self.base.bodies[link].center_of_buoyancy_L
        if value is None and quantity == "volume":
            value = own_volume(self.base, link) or None
        if value is None:
            raise IdentifyError(f"the model has no {quantity} on the link {link!r}")
        return np.array(value, dtype=np.float64) if not np.isscalar(value) else float(value)

    def edits(self, values: Mapping[str, float]) -> list[Any]:
        """The description edits that give the model at ``values`` (physical units)."""
        by_key: dict[tuple[str | None, str], Any] = {}
        measured: dict[str, Any] = {}
        for spec in self.specs:
            if spec.name not in values:
                continue
            x, t = float(values[spec.name]), spec.target
            if t.quantity == "arm_volume_scale":
                for link, v0 in self._arm_volumes.items():
                    by_key[(link, "volume")] = v0 * x
                continue
            if t.measurement:  # written when it differs from what the model says today
                if t.quantity == "imu_rotation":
                    rpy = measured.setdefault("imu_rotation", self._base_rpy.copy())
                    rpy[t.index] = x
                else:
                    measured["clock_shift"] = x
                continue
            key = (t.link, t.quantity)
            if key not in by_key:
                by_key[key] = self._base_value(t.link, t.quantity)  # type: ignore[arg-type]
            current = by_key[key]
            if t.index is None:
                by_key[key] = x
            elif np.ndim(current) == 2 and t.quantity == "added_mass":
                current[t.index, t.index] = x
            else:
                if np.ndim(current) == 2:  # a damping matrix: its diagonal is written
                    current = by_key[key] = np.diag(current).copy()
                current[t.index] = x
        from uvms_pin.readers.write_back import ModelEdit

        if "imu_rotation" in measured and np.any(measured["imu_rotation"] != self._base_rpy):
            by_key[(None, "imu_rotation")] = measured["imu_rotation"]
        if "clock_shift" in measured and measured["clock_shift"] != self._base_shift:
            by_key[(None, "clock_shift")] = measured["clock_shift"]
        changed = {key: value for key, value in by_key.items()
                   if key[0] is None or not _same(value, self._base_value(*key))}
        return [ModelEdit(q, v, link) for (link, q), v in changed.items()]

    def writable(self, spec: ParameterSpec) -> bool:
        """Whether the description has a place for the parameter's value.

        A gz-sim link takes its volume and centre of buoyancy from its shapes: no place.
        """
        if spec.target.measurement:
            return True
        if spec.target.quantity == "arm_volume_scale":
            return bool(self._arm_volumes) and all(
                self._writable(link, "volume") for link in self._arm_volumes)
        return self._writable(spec.target.link, spec.target.quantity)  # type: ignore[arg-type]

    def _writable(self, link: str, quantity: str) -> bool:
        """The link's ``quantity``, written back unchanged, reads back (write_back's check)."""
        from uvms_pin.errors import WriteBackError
        from uvms_pin.readers.write_back import ModelEdit, write_back

        try:
            edit = ModelEdit(quantity, _as_edit_value(quantity, self._base_value(link, quantity)),
                             link)
            write_back(self.source, [edit], mesh_dirs=self._load["mesh_dirs"],
                       package_paths=self._load.get("package_paths"))
        except (WriteBackError, IdentifyError):
            return False
        return True

    def text_at(self, values: Mapping[str, float]) -> str:
        """The description text at ``values`` (the identified file's text)."""
        from uvms_pin.readers.write_back import write_back

        return write_back(self.source, self.edits(values), mesh_dirs=self._load["mesh_dirs"],
                          package_paths=self._load.get("package_paths"))

    def write(self, path: Path, values: Mapping[str, float]) -> Path:
        """Write the description at ``values`` to ``path`` (``identified.urdf``), atomically.

        Its relative mesh paths are rewritten for its folder (``write_back_file``).
        """
        from uvms_pin.readers.write_back import write_back_file

        return write_back_file(path, self.source, self.edits(values),
                               mesh_dirs=self._load["mesh_dirs"],
                               package_paths=self._load.get("package_paths"))

    def model_at(self, values: Mapping[str, float]) -> Any:
        """The UVMS at ``values`` (cached: the last few sets)."""
        from uvms_pin.system import UVMS

        dynamic = {s.name: float(values[s.name]) for s in self.specs
                   if not s.target.measurement and s.name in values}
        key = tuple(sorted(dynamic.items()))  # type: ignore[arg-type]
        with self._lock:
            if key in self._cache:
                return self._cache[key]
        model = UVMS.from_urdf_text(self.text_at(dynamic), fluid=self.base.fluid, **self._load)
        with self._lock:
            if len(self._cache) >= self._cache_size:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = model
        return model

    # ------------------------------------------------------------ directions
    def directions(self, values: Mapping[str, float], x: Mapping[str, float]) -> list[Any]:
        """One :class:`ParameterDirection` per dynamic parameter named in ``x``, at ``values``.

        ``x`` holds the fitted parameters' fit coordinates; each direction is per unit of
        its parameter's coordinate.
        """
        from uvms_pin.sim.sensitivities import ParameterDirection

        model = self.model_at(values)
        out = []
        for spec in self.specs:
            if spec.target.measurement or spec.name not in x:
                continue
            v = float(values[spec.name])
            h = max(0.25 * abs(v), spec.typical)
            moved = self.model_at({**values, spec.name: v + h})
            slope = spec.slope(float(x[spec.name]))
            d = constants_direction(model.core.constants, moved.core.constants, h / slope,
                                    spec.name)
            root = None
            if spec.target.quantity == "center_of_mass":
                root = self._com_direction(model, spec, values) * slope
            out.append(ParameterDirection.from_constants(spec.name, model, d, root))
        return out

    def _com_direction(self, model: Any, spec: ParameterSpec, values: Mapping[str, float]
                       ) -> FloatArray:
        """``dI_root/dc`` in the root joint's frame for the vehicle link's own CoM at ``values``."""
        link = spec.target.link
        com = np.array(own_center_of_mass(self.text, link))  # type: ignore[arg-type]
        for other in self.specs:  # the centre of mass at values (the others' components)
            if other.target.quantity == "center_of_mass" and other.name in values:
                com[other.target.index] = float(values[other.name])  # type: ignore[index]
        mass = own_mass(self.text, link)  # type: ignore[arg-type]
        dI_L = com_inertia_direction(mass, np.asarray(com), int(spec.target.index))  # type: ignore[arg-type]
        frame = model.model.frames[model.model.getFrameId(link, pin.FrameType.BODY)]
        X = frame.placement.inverse().action  # motion: joint coordinates -> link coordinates
        return X.T @ dI_L @ X


def _same(a: Any, b: Any) -> bool:
    """Two values of a description quantity are equal (arrays entry by entry)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:  # a damping matrix against its diagonal
        b = np.diag(b) if b.ndim == 2 and a.ndim == 1 else b
    return a.shape == b.shape and bool(np.all(a == b))


def _as_edit_value(quantity: str, value: Any) -> Any:
    """A base value as an edit takes it (a damping matrix's diagonal)."""
    if quantity in ("linear_damping", "quadratic_damping") and np.ndim(value) == 2:
        return np.diag(value).copy()
    return value


def _link_inertial(text: str, link: str) -> Any:
    import xml.etree.ElementTree as ET

    root = ET.fromstring(text)
    for elem in root.findall("link"):
        if elem.get("name") == link:
            return elem.find("inertial")
    raise IdentifyError(f"no link {link!r} in the description")


def own_center_of_mass(text: str, link: str) -> tuple[float, float, float]:
    """A link's own ``<inertial><origin xyz>`` [m] (0 without one)."""
    inertial = _link_inertial(text, link)
    origin = inertial.find("origin") if inertial is not None else None
    xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
    a, b, c = (float(s) for s in xyz.split())
    return a, b, c


def own_mass(text: str, link: str) -> float:
    """A link's own ``<inertial><mass value>`` [kg]."""
    inertial = _link_inertial(text, link)
    mass = inertial.find("mass") if inertial is not None else None
    if mass is None:
        raise IdentifyError(f"the link {link!r} has no <inertial><mass>: no centre of mass "
                            "to identify")
    return float(mass.get("value", "0"))
