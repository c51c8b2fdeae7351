"""MuJoCo MJCF of a UVMS: bodies, joints, rigid inertials, geoms with the ellipsoid fluid model.

Same tree, joint placements and axes, masses, centres of mass and inertias (from the
validated URDF description; no ``balanceinertia``, so MuJoCo's rigid mass matrix is the
project's), the collision shapes as geoms with ``fluidshape="ellipsoid"`` and, per geom,
``fluidcoef`` = (blunt drag, slender drag, angular drag, Kutta lift, Magnus lift) given by
the caller (:mod:`uvms_pin.export.mjcf_fit`) or MuJoCo's defaults; the fluid's density, no
viscosity, no contacts, no joint limits. Locked joints become rigid attachments at their
lock positions. A massless link moved by a joint (MuJoCo refuses it) with one child and no
geometry is folded into its child: the child's body carries both joints, the parent's
expressed in the child's frame (axis ``R_PC^T a``, point ``-R_PC^T p_PC``), which gives the
same kinematics ``P_B R_j(θ) P_PC R_k(φ)``; any other massless moving link is refused.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from uvms_pin.export.errors import ExportModelError
from uvms_pin.readers import rpy_to_matrix
from uvms_pin.system import UVMS

__all__ = ["to_mjcf", "load_mujoco", "geom_attributes"]


def _vec(v) -> str:  # noqa: ANN001
    return " ".join(repr(float(x)) for x in np.ravel(v))


def _quat_wxyz(R: np.ndarray) -> str:
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return _vec([w, x, y, z])


def geom_attributes(collision) -> dict[str, str] | None:  # noqa: ANN001 - CollisionSpec
    """A collision shape's MJCF geom attributes (no contact, ellipsoid fluid), or None."""
    s = collision.shape
    if s is None or collision.kind not in ("box", "cylinder", "sphere"):
        return None
    attrs = {"pos": _vec(collision.p_LS), "quat": _quat_wxyz(collision.R_LS), "contype": "0",
             "conaffinity": "0", "fluidshape": "ellipsoid"}
    if collision.kind == "box":
        attrs.update(type="box", size=_vec(np.array(s.size) / 2))
    elif collision.kind == "cylinder":
        attrs.update(type="cylinder", size=_vec([s.radius, s.length / 2]))
    else:
        attrs.update(type="sphere", size=_vec([s.radius]))
    return attrs


def _placement(joint, locked: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN001
    R = rpy_to_matrix(joint.rpy)
    pos = np.asarray(joint.xyz, dtype=np.float64)
    if joint.name in locked:
        angle = locked[joint.name]
        if joint.type == "prismatic":
            pos = pos + R @ (angle * joint.axis)
        else:
            R = R @ Rotation.from_rotvec(angle * joint.axis).as_matrix()
    return pos, R


class _Writer:
    def __init__(self, uvms: UVMS, fluidcoef: Mapping[str, Sequence[Sequence[float]]]):
        self.desc, self.locked, self.fluidcoef = uvms.description, uvms.locked_joints, fluidcoef
        self.children: dict[str, list] = {}
        for joint in self.desc.joints.values():
            self.children.setdefault(joint.parent, []).append(joint)

    def _moves(self, joint) -> bool:  # noqa: ANN001
        return joint.type != "fixed" and joint.name not in self.locked

    def _foldable(self, name: str, joint) -> bool:  # noqa: ANN001
        link = self.desc.links[name]
        kids = self.children.get(name, [])
        return (link.mass == 0.0 and joint is not None and self._moves(joint)
                and not any(c.shape is not None for c in link.collisions) and len(kids) == 1)

    def add(self, parent: ET.Element, name: str, joint=None, folded=()) -> None:  # noqa: ANN001
        link = self.desc.links[name]
        if self._foldable(name, joint):
            self.add(parent, self.children[name][0].child, self.children[name][0],
                     (*folded, joint))
            return
        if joint is None:
            body = ET.SubElement(parent, "body", name=name)
            ET.SubElement(body, "freejoint", name="root")
        else:
            pos, R = _placement(joint, self.locked)
            for outer in reversed(folded):  # compose the folded placements, outermost first
                p0, R0 = _placement(outer, self.locked)
                pos, R = p0 + R0 @ pos, R0 @ R
            body = ET.SubElement(parent, "body", name=name, pos=_vec(pos), quat=_quat_wxyz(R))
            self._joints(body, joint, folded)
        if link.mass > 0.0:
            I = link.inertia_L  # noqa: E741
            ET.SubElement(body, "inertial", pos=_vec(link.com_L), mass=repr(link.mass),
                          fullinertia=_vec([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2],
                                            I[1, 2]]))
        elif joint is None or self._moves(joint) or folded:
            raise ExportModelError(f"link '{name}' has no mass and is moved by a joint: "
                                   "MuJoCo refuses a massless moving body; give it a mass")
        coefs = list(self.fluidcoef.get(name, ()))
        k = 0
        for c in link.collisions:
            attrs = geom_attributes(c)
            if attrs is None:
                continue
            if k < len(coefs):
                attrs["fluidcoef"] = _vec(coefs[k])
            k += 1
            ET.SubElement(body, "geom", **attrs)
        for child in self.children.get(name, []):
            self.add(body, child.child, child)

    def _joints(self, body: ET.Element, joint, folded) -> None:  # noqa: ANN001
        # joint j of a folded link, in this body's frame: P_jc = (placements after j)
        chain = [*folded, joint]
        for k, jt in enumerate(chain):
            if not self._moves(jt):
                continue
            pos, R = np.zeros(3), np.eye(3)
            for after in chain[k + 1:]:  # P_after accumulated: frame of jt's child -> body
                p1, R1 = _placement(after, self.locked)
                pos, R = pos + R @ p1, R @ R1
            axis, point = R.T @ jt.axis, -R.T @ pos
            kind = "slide" if jt.type == "prismatic" else "hinge"
            ET.SubElement(body, "joint", name=jt.name, type=kind, axis=_vec(axis),
                          pos=_vec(point), limited="false")


def to_mjcf(uvms: UVMS, *, timestep: float = 0.005, integrator: str = "RK4",
            fluidcoef: Mapping[str, Sequence[Sequence[float]]] | None = None,
            gravity: bool | None = None) -> str:
    """MJCF text of ``uvms`` (see the module docstring).

    Args:
        uvms: The model.
        timestep: MuJoCo's step [s].
        integrator: MuJoCo's integrator.
        fluidcoef: Link -> one 5-tuple per primitive collision geom, in document order.
        gravity: Gravity on (default: the model's gravity option).
    """
    fluid = uvms.fluid
    on = uvms.hydro.gravity if gravity is None else gravity
    root = ET.Element("mujoco", model=uvms.description.robot_name or "uvms")
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false")
    ET.SubElement(root, "option", timestep=repr(timestep), integrator=integrator,
                  density=repr(fluid.rho), viscosity="0",
                  gravity=_vec([0, 0, -fluid.g if on else 0.0]),
                  wind=_vec(fluid.current if uvms.hydro.current else np.zeros(3)))
    world = ET.SubElement(root, "worldbody")
    _Writer(uvms, fluidcoef or {}).add(world, uvms.description.root_link)
    return ET.tostring(root, encoding="unicode")


def load_mujoco(uvms: UVMS, **kwargs: object):  # noqa: ANN201
    """``(mujoco.MjModel, mujoco.MjData)`` of :func:`to_mjcf` (needs ``mujoco``)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(to_mjcf(uvms, **kwargs))  # type: ignore[arg-type]
    return model, mujoco.MjData(model)
