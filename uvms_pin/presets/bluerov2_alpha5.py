"""Preset and URDF of a BlueROV2 Heavy carrying a Reach Alpha 5 arm (Hinsdale 2023 setup).

The system Kolano et al. recorded in a pool (hkolano/UVMS-SysID-with-EAs, MIT licence,
arXiv 2209.13577): a BlueROV2 Heavy with ballast, two foam blocks and a DVL, and a
Reach Alpha 5 manipulator on its front right. Every number below carries its source;
docs/models.md lists them with what had to be assumed. Units SI ([m], [kg], [kg m^2],
[m^3], [rad]); frames: the vehicle frame {0} is FLU (x forward, y to port, z up), the
frame of Kolano's ``vehicle_frame`` link; the arm frames are those of their URDF
``blue_rov_hardware_fixedjaw.urdf`` (Reach Robotics' kinematics).

Their model differs from this one in two documented ways:

* their URDF ``<inertial>`` masses are "actual + added" (their comments say so); here
  the rigid masses are the actual ones (``MagicNumAlpha.jl``'s ``link_masses``, the
  vehicle's ``grav_mag_dict``) and the added mass enters separately (the vehicle's
  6x6 diagonal of Wu 2018; the links' from their cylinders by strip theory);
* their vehicle drag (``HydroCalc.jl``) multiplies RigidBodyDynamics.jl's
  angular-first twist by the linear-first coefficient list, so their surge damping
  acts on roll rate; here D_L and D_Q act on the linear-first twist as in Wu 2018.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from typing import Any

from uvms_pin.presets.preset import JointRange, PresetError
from uvms_pin.presets.thruster_layouts import bluerov2_heavy_thrusters
from uvms_pin.readers.thrusters import ThrusterSpec, thruster_xml

__all__ = [
    "ArmLinkSpec",
    "PointLoad",
    "BlueROV2Alpha5Preset",
    "BLUEROV2_HEAVY_ALPHA5",
    "BLUEROV2_PRESET_NAME",
    "HINSDALE_JOINT_MAP",
    "bluerov2_alpha5_to_urdf",
]

BLUEROV2_PRESET_NAME = "bluerov2-heavy-alpha5"

FRESH_WATER_DENSITY = 997.0
"""[kg/m^3], Kolano's ``ConstMagicNums.jl`` (``rho = 997``): the Hinsdale pool is fresh."""

G = 9.81
"""[m/s^2], the value Kolano's files multiply their masses with."""

HINSDALE_JOINT_MAP: dict[str, tuple[str, float]] = {
    "alpha_axis_e": ("axis_e_pos", -3.07),
    "alpha_axis_d": ("axis_d_pos", 0.0),
    "alpha_axis_c": ("axis_c_pos", 0.0),
    "alpha_axis_b": ("axis_b_pos", -2.879),
}
"""Joint name -> (column of ``*_joint_states.csv``, offset [rad]) with
``q_joint = column + offset``: the offsets of ``MainPitchValidation.jl``
(``axis_e_pos - 3.07``, ``axis_b_pos - 2.879``). The jaw (``axis_a``) is fixed."""


def _finite(owner: str, name: str, value: Any, size: int | None = None) -> Any:
    try:
        vals = tuple(float(x) for x in value) if size is not None else (float(value),)
    except (TypeError, ValueError) as exc:
        raise PresetError(f"{owner}.{name} must be numbers, got {value!r}") from exc
    if (size is not None and len(vals) != size) or not all(math.isfinite(x) for x in vals):
        raise PresetError(f"{owner}.{name} must be {size or 1} finite numbers, got {value!r}")
    return vals if size is not None else vals[0]


@dataclass(frozen=True)
class PointLoad:
    """A lumped load on the vehicle: a point mass and/or a displaced volume.

    Attributes:
        name: Name (``<lumped name>``).
        mass: Mass [kg], >= 0.
        volume: Displaced volume [m^3], >= 0.
        xyz: Position in {0} [m], shape (3,).
    """

    name: str
    mass: float
    volume: float
    xyz: tuple[float, float, float]

    def __post_init__(self) -> None:
        owner = f"PointLoad '{self.name}'"
        for attr in ("mass", "volume"):
            x = _finite(owner, attr, getattr(self, attr))
            if x < 0.0:
                raise PresetError(f"{owner}.{attr} must be >= 0, got {x!r}")
            object.__setattr__(self, attr, x)
        object.__setattr__(self, "xyz", _finite(owner, "xyz", self.xyz, 3))

    @staticmethod
    def water_weight(name: str, weight: float, xyz: tuple[float, float, float],
                     rho: float = FRESH_WATER_DENSITY, g: float = G) -> PointLoad:
        """A load given by its weight in water [N]: > 0 sinks (mass), < 0 floats (volume)."""
        if weight >= 0.0:
            return PointLoad(name, weight / g, 0.0, xyz)
        return PointLoad(name, 0.0, -weight / (rho * g), xyz)


@dataclass(frozen=True)
class ArmLinkSpec:
    """One Alpha 5 link: rigid inertia, buoyancy and its hydrodynamic cylinders.

    Attributes:
        name: Link name.
        mass: Actual (dry) mass [kg] (MagicNumAlpha.jl ``link_masses``).
        com: Center of mass in the link frame [m] (Reach / Kolano URDF ``<inertial>``).
        inertia: (ixx, ixy, ixz, iyy, iyz, izz) about the com [kg m^2] (Reach / Kolano URDF).
        volume: Displaced volume [m^3] (MagicNumAlpha.jl ``link_volumes``, given in L).
        cob: Center of buoyancy in the link frame [m] (MagicNumAlpha.jl ``cob_vec_dict``).
        cylinders: ((length, radius, xyz, rpy), ...) collision cylinders of the Kolano
            URDF [m, rad]: the shapes that give added mass and strip drag.
    """

    name: str
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]
    volume: float
    cob: tuple[float, float, float]
    cylinders: tuple[tuple[float, float, tuple[float, float, float],
                           tuple[float, float, float]], ...]

    def __post_init__(self) -> None:
        owner = f"ArmLinkSpec '{self.name}'"
        for attr in ("mass", "volume"):
            x = _finite(owner, attr, getattr(self, attr))
            if x <= 0.0:
                raise PresetError(f"{owner}.{attr} must be > 0, got {x!r}")
            object.__setattr__(self, attr, x)
        object.__setattr__(self, "com", _finite(owner, "com", self.com, 3))
        object.__setattr__(self, "cob", _finite(owner, "cob", self.cob, 3))
        object.__setattr__(self, "inertia", _finite(owner, "inertia", self.inertia, 6))


def _arm_links() -> tuple[ArmLinkSpec, ...]:
    half_pi = math.pi / 2.0
    return (
        ArmLinkSpec("alpha_base_link", 0.341, (-0.075, -0.006, -0.003),
                    (0.000099, 0.000139, 0.000115, 0.004334, 0.000003, 0.004348),
                    0.202e-3, (-0.075, -0.006, -0.003),
                    ((0.150, 0.020, (-0.075, 0.0, 0.0), (0.0, half_pi, 0.0)),)),
        ArmLinkSpec("alpha_shoulder_link", 0.194, (0.005, -0.001, 0.016),
                    (0.000196, 0.000005, 0.000054, 0.000220, 0.000003, 0.000067),
                    0.018e-3, (-0.001, -0.003, 0.032),
                    ((0.066, 0.020, (0.0, 0.0, 0.010), (0.0, 0.0, 0.0)),)),
        ArmLinkSpec("alpha_upper_arm_link", 0.429, (0.073, 0.0, 0.0),
                    (0.000087, -0.000076, -0.000010, 0.004906, 0.0, 0.004929),
                    0.203e-3, (0.073, 0.0, -0.002),
                    ((0.145, 0.020, (0.075, 0.0, 0.0), (0.0, half_pi, -0.27075)),
                     (0.040, 0.020, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))),
        ArmLinkSpec("alpha_forearm_link", 0.115, (0.017, -0.026, -0.002),
                    (0.000127, -0.000061, -0.000001, 0.000062, 0.0, 0.000163),
                    0.025e-3, (0.003, 0.001, -0.017),
                    ((0.040, 0.020, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),)),
        ArmLinkSpec("alpha_wrist_link", 0.333, (0.0, 0.003, -0.098),
                    (0.006152, -0.000002, -0.000004, 0.006177, 0.0, 0.000079),
                    0.155e-3, (0.0, 0.0, -0.098),
                    ((0.140, 0.020, (0.0, 0.0, -0.070), (0.0, 0.0, 0.0)),)),
    )


def _arm_joints() -> tuple[tuple[str, str, str, tuple[float, float, float],
                                 tuple[float, float, float], JointRange], ...]:
    """(name, parent, child, xyz, rpy, limits): Kolano URDF origins, MagicNumAlpha limits."""
    half_pi, deg = math.pi / 2.0, math.pi / 180.0
    return (
        ("alpha_axis_e", "alpha_base_link", "alpha_shoulder_link", (0.0, 0.0, 0.0),
         (0.0, 0.0, 0.0), JointRange(-175 * deg, 175 * deg)),
        ("alpha_axis_d", "alpha_shoulder_link", "alpha_upper_arm_link", (0.020, 0.0, 0.046),
         (half_pi, 1.3, 0.0), JointRange(0.0, 200 * deg)),
        ("alpha_axis_c", "alpha_upper_arm_link", "alpha_forearm_link", (0.15, 0.0, 0.0),
         (math.pi, 0.0, 1.3), JointRange(0.0, 200 * deg)),
        ("alpha_axis_b", "alpha_forearm_link", "alpha_wrist_link", (0.020, 0.0, 0.0),
         (-half_pi, 0.0, 0.0), JointRange(-165 * deg, 165 * deg)),
    )


def _vehicle_loads() -> tuple[PointLoad, ...]:
    """MagicNumBlueROVHardware.jl: water weights [N] (> 0 sink) and foam buoyancy [N]."""
    w = PointLoad.water_weight
    return (
        w("weight_counter_arm", 3.24, (-0.20, 0.165, -0.075)),
        w("weight_bottom_left", 1.62, (-0.0975, 0.1275, -0.1325)),
        w("weight_bottom_right", 1.62, (-0.0975, -0.1275, -0.1325)),
        w("dvl", 0.69, (-0.1887, 0.0439, -0.1095 + 0.05)),
        w("dvl_bracket", 1.01, (-0.1887 + 0.0345, 0.0439, -0.1295 + 0.05)),
        w("foam_left", -8.46, (0.0, 0.11, 0.027)),
        w("foam_right", -(8.66 + 0.2), (0.0, -0.11, 0.027)),
    )


@dataclass(frozen=True)
class BlueROV2Alpha5Preset:
    """BlueROV2 Heavy + Reach Alpha 5 (see the module docstring and docs/models.md).

    Attributes:
        name: Preset name.
        vehicle_mass: Vehicle rigid mass [kg] (Kolano: ``grav_mag_dict["vehicle"] =
            13.17*9.81``).
        vehicle_com: Vehicle center of gravity in {0} [m] (Kolano ``com_vec_dict``).
        vehicle_inertia: Principal rigid inertia about the com [kg m^2]: Kolano's URDF
            "actual + added" (0.228, 0.381, 0.4185) minus Wu 2018's 0.12 added inertia.
        vehicle_displaced_mass: rho V of the vehicle hull [kg] (Kolano
            ``buoyancy_mag_dict["vehicle"] = 13.082*9.81``).
        vehicle_cob: Vehicle center of buoyancy in {0} [m] (Kolano, tuned by them to the
            mean resting IMU pitch).
        vehicle_size: Bounding box (x, y, z) [m] for display (Kolano's comments:
            0.4571, 0.3381, 2 x 0.127).
        added_mass: Diagonal of the vehicle's M_A, linear first [kg, kg m^2]
            (Wu 2018: -X_udot .. -N_rdot = 5.5, 12.7, 14.57, 0.12, 0.12, 0.12).
        linear_damping: Diagonal of D_L, linear first [N s/m, N m s] (Wu 2018).
        quadratic_damping: Diagonal of D_Q's coefficients [N s^2/m^2, N m s^2]
            (Wu 2018).
        loads: Ballast, DVL and foam as lumped loads on the vehicle.
        arm_mount: Origin of the Alpha 5 base in {0} [m] (Kolano URDF
            ``arm_to_vehicle``).
        arm_links: The five Alpha 5 bodies (base fixed to the vehicle).
        jaw_mass: Jaw mass [kg] (Kolano ``link_masses["jaw"]``), a lumped load on the
            wrist at ``jaw_xyz``.
        jaw_volume: Jaw volume [m^3] (Kolano ``link_volumes["jaw"]``, "reasonable
            estimate").
        jaw_xyz: Jaw position in the wrist frame [m] (Kolano ``jaw_wrt_wrist``).
        link_drag_coefficient: C_D of the arm cylinders in cross-flow (DNV-RP-C205
            smooth cylinder; Kolano's per-axis link drags are not used).
        joint_effort: URDF effort limit [N m] (Reach Alpha 5 URDF: 9).
        joint_velocity: URDF velocity limit [rad/s] (Reach Alpha 5 URDF: 0.5, raised
            to 1.0 as the wrist's).
        thrusters: The 8 T200s at 16 V (4 vectored horizontal, 4 vertical) on the
            vehicle link (:func:`~uvms_pin.presets.thruster_layouts.bluerov2_heavy_thrusters`:
            the gz-sim bluerov2_heavy model's poses, an approximate T200 curve).
        fluid_density: Fresh water [kg/m^3].
        gravity: [m/s^2].
    """

    name: str = BLUEROV2_PRESET_NAME
    vehicle_mass: float = 13.17
    vehicle_com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vehicle_inertia: tuple[float, float, float] = (0.228 - 0.12, 0.381 - 0.12, 0.4185 - 0.12)
    vehicle_displaced_mass: float = 13.082
    vehicle_cob: tuple[float, float, float] = (0.0074, 0.0, 0.02)
    vehicle_size: tuple[float, float, float] = (0.4571, 0.3381, 0.254)
    added_mass: tuple[float, ...] = (5.5, 12.7, 14.57, 0.12, 0.12, 0.12)
    linear_damping: tuple[float, ...] = (4.03, 6.22, 5.18, 0.07, 0.07, 0.07)
    quadratic_damping: tuple[float, ...] = (18.18, 21.66, 36.99, 1.55, 1.55, 1.55)
    loads: tuple[PointLoad, ...] = field(default_factory=_vehicle_loads)
    arm_mount: tuple[float, float, float] = (0.25, -0.10965, 0.005)
    arm_links: tuple[ArmLinkSpec, ...] = field(default_factory=_arm_links)
    jaw_mass: float = 0.05
    jaw_volume: float = 0.02e-3
    jaw_xyz: tuple[float, float, float] = (0.0, 0.0, -0.190)
    link_drag_coefficient: float = 1.1
    joint_effort: float = 9.0
    joint_velocity: float = 1.0
    thrusters: tuple[ThrusterSpec, ...] = field(default_factory=bluerov2_heavy_thrusters)
    fluid_density: float = FRESH_WATER_DENSITY
    gravity: float = G

    def __post_init__(self) -> None:
        owner = f"BlueROV2Alpha5Preset '{self.name}'"
        for attr in ("vehicle_mass", "vehicle_displaced_mass", "jaw_mass", "jaw_volume",
                     "link_drag_coefficient", "joint_effort", "joint_velocity",
                     "fluid_density", "gravity"):
            x = _finite(owner, attr, getattr(self, attr))
            if x <= 0.0:
                raise PresetError(f"{owner}.{attr} must be > 0, got {x!r}")
            object.__setattr__(self, attr, x)
        for attr, size in (("vehicle_com", 3), ("vehicle_cob", 3), ("arm_mount", 3),
                           ("jaw_xyz", 3), ("vehicle_inertia", 3), ("vehicle_size", 3),
                           ("added_mass", 6), ("linear_damping", 6),
                           ("quadratic_damping", 6)):
            vec = _finite(owner, attr, getattr(self, attr), size)
            object.__setattr__(self, attr, vec)
        for attr in ("vehicle_inertia", "vehicle_size"):
            if min(getattr(self, attr)) <= 0.0:
                raise PresetError(f"{owner}.{attr} must be > 0, got {getattr(self, attr)!r}")
        for attr in ("added_mass", "linear_damping", "quadratic_damping"):
            if min(getattr(self, attr)) < 0.0:
                raise PresetError(f"{owner}.{attr} must be >= 0, got {getattr(self, attr)!r}")
        if len(self.arm_links) != 5:
            raise PresetError(f"{owner}.arm_links must hold the 5 Alpha 5 bodies")
        object.__setattr__(self, "thrusters", tuple(self.thrusters))
        links = {"vehicle", *(spec.name for spec in self.arm_links)}
        for spec in self.thrusters:
            if not isinstance(spec, ThrusterSpec):
                raise PresetError(f"{owner}.thrusters must hold ThrusterSpec, got {spec!r}")
            if spec.link not in links:
                raise PresetError(f"{owner}: thruster '{spec.name}' is on link "
                                  f"'{spec.link}', not a link of the model")

    @property
    def vehicle_volume(self) -> float:
        """Vehicle hull displaced volume [m^3]: ``vehicle_displaced_mass / fluid_density``."""
        return self.vehicle_displaced_mass / self.fluid_density

    def replace(self, **changes: Any) -> BlueROV2Alpha5Preset:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_urdf(self) -> str:
        """URDF text of this preset (see :func:`bluerov2_alpha5_to_urdf`)."""
        return bluerov2_alpha5_to_urdf(self)


BLUEROV2_HEAVY_ALPHA5 = BlueROV2Alpha5Preset()
"""The bundled ``urdf/bluerov2_heavy_alpha5.urdf``."""


def _f(x: float) -> str:
    x = float(x)
    return "0" if x == 0.0 else repr(round(x, 12))


def _vec(values: Any) -> str:
    return " ".join(_f(v) for v in values)


def _inertial(link: ET.Element, mass: float, com: tuple[float, ...],
              inertia: tuple[float, ...]) -> None:
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(com), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_f(mass))
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    ET.SubElement(inertial, "inertia", ixx=_f(ixx), ixy=_f(ixy), ixz=_f(ixz), iyy=_f(iyy),
                  iyz=_f(iyz), izz=_f(izz))


def _shape(link: ET.Element, tag: str, xyz: tuple[float, ...], rpy: tuple[float, ...],
           kind: str, material: str | None, **attrs: str) -> None:
    elem = ET.SubElement(link, tag)
    ET.SubElement(elem, "origin", xyz=_vec(xyz), rpy=_vec(rpy))
    ET.SubElement(ET.SubElement(elem, "geometry"), kind, **attrs)
    if material is not None:
        ET.SubElement(elem, "material", name=material)


def bluerov2_alpha5_to_urdf(preset: BlueROV2Alpha5Preset = BLUEROV2_HEAVY_ALPHA5) -> str:
    """URDF text of the BlueROV2 Heavy + Alpha 5 (deterministic: same preset, same text).

    The tree: ``vehicle`` (free flyer) -fixed- ``alpha_base_link`` -axis_e-
    ``alpha_shoulder_link`` -axis_d- ``alpha_upper_arm_link`` -axis_c-
    ``alpha_forearm_link`` -axis_b- ``alpha_wrist_link`` (jaw as a lumped load).
    """
    p = preset
    robot = ET.Element("robot", name="bluerov2_heavy_alpha5")
    robot.append(ET.Comment(
        f" Generated by uvms-pin from the preset '{p.name}'\n"
        f"     (command: uvms urdf, preset {p.name}).\n"
        "     Do not edit by hand: tests/presets/test_bluerov2_alpha5.py compares it\n"
        "     with the generator. Sources of every number: docs/models.md. SI units. "))
    for name, rgba in (("rov_blue", "0.25 0.5 0.62 1"), ("arm_black", "0.15 0.15 0.15 1")):
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=rgba)

    vehicle = ET.SubElement(robot, "link", name="vehicle")
    ixx, iyy, izz = p.vehicle_inertia
    _inertial(vehicle, p.vehicle_mass, p.vehicle_com, (ixx, 0.0, 0.0, iyy, 0.0, izz))
    _shape(vehicle, "visual", (0, 0, 0), (0, 0, 0), "box", "rov_blue",
           size=_vec(p.vehicle_size))
    _shape(vehicle, "collision", (0, 0, 0), (0, 0, 0), "box", None, size=_vec(p.vehicle_size))
    hydro = ET.SubElement(vehicle, "hydrodynamics")
    ET.SubElement(hydro, "volume", value=_f(p.vehicle_volume))
    ET.SubElement(hydro, "center_of_buoyancy", xyz=_vec(p.vehicle_cob))
    added = ET.SubElement(hydro, "added_mass")
    rows = [[p.added_mass[i] if i == j else 0.0 for j in range(6)] for i in range(6)]
    added.text = "\n" + "\n".join("        " + _vec(r) for r in rows) + "\n      "
    ET.SubElement(hydro, "linear_damping", value=_vec(p.linear_damping))
    ET.SubElement(hydro, "quadratic_damping", value=_vec(p.quadratic_damping))
    for load in p.loads:
        ET.SubElement(hydro, "lumped", name=load.name, mass=_f(load.mass),
                      volume=_f(load.volume), xyz=_vec(load.xyz))

    for spec in p.arm_links:
        link = ET.SubElement(robot, "link", name=spec.name)
        _inertial(link, spec.mass, spec.com, spec.inertia)
        for length, radius, xyz, rpy in spec.cylinders:
            for tag, material in (("visual", "arm_black"), ("collision", None)):
                _shape(link, tag, xyz, rpy, "cylinder", material, radius=_f(radius),
                       length=_f(length))
        hydro = ET.SubElement(link, "hydrodynamics")
        ET.SubElement(hydro, "drag", coefficient=_f(p.link_drag_coefficient))
        ET.SubElement(hydro, "volume", value=_f(spec.volume))
        ET.SubElement(hydro, "center_of_buoyancy", xyz=_vec(spec.cob))
        if spec.name == "alpha_wrist_link":
            ET.SubElement(hydro, "lumped", name="jaw", mass=_f(p.jaw_mass),
                          volume=_f(p.jaw_volume), xyz=_vec(p.jaw_xyz))

    # the water: a UUV Simulator plugin block holding only the fluid density (docs/urdf.md),
    # which every loader uses unless the user gives a fluid
    gazebo = ET.SubElement(robot, "gazebo")
    plugin = ET.SubElement(gazebo, "plugin", name="uuv_fluid",
                           filename="libuuv_underwater_object_ros_plugin.so")
    ET.SubElement(plugin, "fluid_density").text = _f(p.fluid_density)
    joint = ET.SubElement(robot, "joint", name="arm_mount", type="fixed")
    ET.SubElement(joint, "origin", xyz=_vec(p.arm_mount), rpy="0 0 0")
    ET.SubElement(joint, "parent", link="vehicle")
    ET.SubElement(joint, "child", link="alpha_base_link")
    for name, parent, child, xyz, rpy, limits in _arm_joints():
        joint = ET.SubElement(robot, "joint", name=name, type="revolute")
        ET.SubElement(joint, "origin", xyz=_vec(xyz), rpy=_vec(rpy))
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        ET.SubElement(joint, "axis", xyz="0 0 1")
        ET.SubElement(joint, "limit", lower=_f(limits.lower), upper=_f(limits.upper),
                      effort=_f(p.joint_effort), velocity=_f(p.joint_velocity))
    for spec in p.thrusters:  # the <thruster> extension (uvms_pin/readers/thrusters.py)
        robot.append(thruster_xml(spec))
    ET.indent(robot, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
