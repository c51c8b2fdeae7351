"""An equivalent MuJoCo model of a UVMS, for the peer comparison.

Same tree, joint placements and axes, masses, centers of mass and inertias (from the
validated URDF description), the collision shapes as geoms with MuJoCo's ellipsoid
fluid model (``fluidshape="ellipsoid"``), the fluid's density (MuJoCo then applies
buoyancy and its own added-mass, drag and lift terms), no viscosity, no contacts and
no joint limits. Locked joints become rigid attachments at their lock positions
(0 for the bundled claw). Massless moving bodies (MuJoCo refuses them) get 1e-6 kg.
The physics differs (MuJoCo's fluid model is not the paper's strip theory); what is
equivalent is the work: the same bodies, degrees of freedom and shapes.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
from scipy.spatial.transform import Rotation

from uvms_pin.readers import rpy_to_matrix
from uvms_pin.system import UVMS

__all__ = ["to_mjcf", "load_mujoco"]

_TINY_MASS = 1e-6


def _vec(v) -> str:  # noqa: ANN001
    return " ".join(repr(float(x)) for x in np.ravel(v))


def _quat_wxyz(R: np.ndarray) -> str:
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return _vec([w, x, y, z])


def to_mjcf(uvms: UVMS, *, timestep: float = 0.005, integrator: str = "RK4") -> str:
    """MJCF text of a model equivalent to ``uvms`` (see the module docstring)."""
    desc = uvms.description
    locked = uvms.locked_joints
    fluid = uvms.fluid
    root = ET.Element("mujoco", model=desc.robot_name or "uvms")
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false",
                  balanceinertia="true")
    ET.SubElement(root, "option", timestep=repr(timestep), integrator=integrator,
                  density=repr(fluid.rho), viscosity="0",
                  gravity=_vec([0, 0, -fluid.g if uvms.hydro.gravity else 0.0]),
                  wind=_vec(fluid.current if uvms.hydro.current else np.zeros(3)))
    world = ET.SubElement(root, "worldbody")
    children: dict[str, list] = {}
    for joint in desc.joints.values():
        children.setdefault(joint.parent, []).append(joint)

    def add_link(parent: ET.Element, name: str, joint=None) -> None:  # noqa: ANN001
        link = desc.links[name]
        if joint is None:
            body = ET.SubElement(parent, "body", name=name)
            ET.SubElement(body, "freejoint", name="root")
        else:
            R = rpy_to_matrix(joint.rpy)
            pos, quat = joint.xyz, R
            if joint.name in locked:
                angle = locked[joint.name]
                if joint.type == "prismatic":
                    pos = pos + R @ (angle * joint.axis)
                else:
                    quat = R @ Rotation.from_rotvec(angle * joint.axis).as_matrix()
            body = ET.SubElement(parent, "body", name=name, pos=_vec(pos), quat=_quat_wxyz(quat))
            if joint.type != "fixed" and joint.name not in locked:
                kind = "slide" if joint.type == "prismatic" else "hinge"
                ET.SubElement(body, "joint", name=joint.name, type=kind, axis=_vec(joint.axis),
                              limited="false")
        mass = link.mass if link.mass > 0 else _TINY_MASS
        I = link.inertia_L if link.mass > 0 else np.eye(3) * 1e-10  # noqa: E741
        ET.SubElement(body, "inertial", pos=_vec(link.com_L), mass=repr(mass),
                      fullinertia=_vec([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]))
        for c in link.collisions:
            if c.shape is None:
                continue
            attrs = {"pos": _vec(c.p_LS), "quat": _quat_wxyz(c.R_LS), "contype": "0",
                     "conaffinity": "0", "fluidshape": "ellipsoid"}
            s = c.shape
            if c.kind == "box":
                attrs.update(type="box", size=_vec(np.array(s.size) / 2))  # type: ignore[attr-defined]
            elif c.kind == "cylinder":
                attrs.update(type="cylinder", size=_vec([s.radius, s.length / 2]))  # type: ignore[attr-defined]
            else:
                attrs.update(type="sphere", size=_vec([s.radius]))  # type: ignore[attr-defined]
            ET.SubElement(body, "geom", **attrs)
        for child in children.get(name, []):
            add_link(body, child.child, child)

    add_link(world, desc.root_link)
    return ET.tostring(root, encoding="unicode")


def load_mujoco(uvms: UVMS, **kwargs: object):  # noqa: ANN201
    """``(mujoco.MjModel, mujoco.MjData)`` of :func:`to_mjcf` (needs ``mujoco``)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(to_mjcf(uvms, **kwargs))  # type: ignore[arg-type]
    return model, mujoco.MjData(model)
