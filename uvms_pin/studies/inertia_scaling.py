"""Rigid inertia changed with the weight in water kept: a switch for the mechanism study.

The term-switching experiments of issue 20 (:mod:`uvms_pin.studies.switching`) ask whether
the arm's rigid-body reaction or the vehicle's inertia sets the critical ratio. To
change one of them alone, the URDF of a case is edited so that nothing else changes:

* arm, factor ``k``: every link but the root with mass ``m > 0`` gets mass ``k m`` and
  inertia tensor ``k I`` (about the same center of gravity), and a displaced volume
  ``V' = V + (k - 1) m / rho`` with its center of buoyancy ``c'`` such that
  ``rho V' c' = rho V c + (k - 1) m com`` (the extra mass and the extra volume sit at
  the same point). The gravity + buoyancy wrench of the link (eq. 40.9) is then the
  same at every pose, and shapes, drag strips and added mass (taken from the link's
  geometry) are untouched: only the arm's inertial reaction changes.
* vehicle, factor ``k``: the root link's inertia tensor about its center of gravity
  becomes ``k I``; its mass, centers, shape and fluid terms are unchanged.

The volume and center of buoyancy before the edit are the library's own (the body
table of :class:`uvms_pin.system.UVMS`); no physics here.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import defusedxml.ElementTree as SafeET
import numpy as np

from uvms_pin.errors import UVMSError
from uvms_pin.system import UVMS

__all__ = ["INERTIA_KEYS", "scale_rigid_inertia"]

INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
"""Attributes of a URDF ``<inertia>`` element."""


def _scale_inertia(link: ET.Element, factor: float, mass_too: bool) -> None:
    inertial = link.find("inertial")
    if inertial is None:
        raise UVMSError(f"scale_rigid_inertia: link '{link.get('name')}' has no <inertial>")
    inertia = inertial.find("inertia")
    if inertia is None:
        raise UVMSError(f"scale_rigid_inertia: link '{link.get('name')}' has no <inertia>")
    for key in INERTIA_KEYS:
        inertia.set(key, repr(factor * float(inertia.get(key, "0"))))
    if mass_too:
        mass = inertial.find("mass")
        if mass is None:
            raise UVMSError(f"scale_rigid_inertia: link '{link.get('name')}' has no <mass>")
        mass.set("value", repr(factor * float(mass.get("value", "0"))))


def scale_rigid_inertia(urdf_text: str, *, fluid_density: float, arm: float = 1.0,
                        vehicle_rotational: float = 1.0) -> str:
    """The URDF with the arm's rigid inertia and/or the vehicle's rotational inertia scaled.

    Args:
        urdf_text: A UVMS URDF (a floating root link, the vehicle, and the arm's links).
        fluid_density: Water density rho [kg/m^3] the model will be used with (the
            volume added to the arm links is ``(k - 1) m / rho``).
        arm: Factor ``k`` on the arm links' mass and inertia, weight in water kept
            (module docstring) [-].
        vehicle_rotational: Factor on the vehicle's inertia tensor about its center of
            gravity, mass kept [-].

    Returns:
        The edited URDF text (the input itself when both factors are 1).

    Raises:
        UVMSError: for a factor that is not finite and > 0, a link whose new volume
            would not be positive, or a link with lumped loads (not handled).
    """
    for name, value in (("arm", arm), ("vehicle_rotational", vehicle_rotational),
                        ("fluid_density", fluid_density)):
        if not (np.isfinite(value) and value > 0):
            raise UVMSError(f"scale_rigid_inertia: {name} must be finite and > 0, "
                            f"got {value!r}")
    if arm == 1.0 and vehicle_rotational == 1.0:
        return urdf_text
    model = UVMS.from_urdf_text(urdf_text)
    root = SafeET.fromstring(urdf_text)
    links = {link.get("name"): link for link in root.iter("link")}
    vehicle = model.description.root_link
    if vehicle_rotational != 1.0:
        _scale_inertia(links[vehicle], vehicle_rotational, mass_too=False)
    if arm != 1.0:
        for row in model.bodies:
            if row.name == vehicle or row.mass <= 0:
                continue
            link = links[row.name]
            if row.hydro.lumped:
                raise UVMSError(f"scale_rigid_inertia: link '{row.name}' has lumped loads; "
                                "scaling its inertia is not supported")
            extra_mass = (arm - 1.0) * row.mass
            volume = row.volume + extra_mass / fluid_density
            if not volume > 0:
                raise UVMSError(f"scale_rigid_inertia: arm = {arm:g} leaves link "
                                f"'{row.name}' a volume of {volume:g} m^3 (must be > 0)")
            cob = (fluid_density * row.volume * row.center_of_buoyancy_L
                   + extra_mass * row.com_L) / (fluid_density * volume)
            _scale_inertia(link, arm, mass_too=True)
            hydro = link.find("hydrodynamics")
            if hydro is None:
                hydro = ET.SubElement(link, "hydrodynamics")
            for tag in ("volume", "center_of_buoyancy"):
                for old in hydro.findall(tag):
                    hydro.remove(old)
            ET.SubElement(hydro, "volume", value=repr(float(volume)))
            ET.SubElement(hydro, "center_of_buoyancy",
                          xyz=" ".join(repr(float(x)) for x in cob))
    return ET.tostring(root, encoding="unicode")
