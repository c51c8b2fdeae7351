"""Refuse a body that is in the water but has no mass.

A *body* is a link that moves on its own (the root, on the free flyer, or the child
of a movable joint that is not locked) together with every link attached to it by
fixed or locked joints, which the model lumps into it. A body whose links have
collision geometry or hydrodynamic values (a volume, added mass, damping) but whose
rigid mass is 0 would get buoyancy and added mass and no weight: a link without
``<inertial>`` (a common mistake) reads as mass 0, and the model would be silently
wrong. :func:`check_massless_bodies` refuses it, naming the link and what to add;
``allow_massless=True`` (``--allow-massless``) accepts it as before. A massless link
without anything in the water (a frame) is fine anywhere, and so is a massless link
with geometry on a fixed joint under a body that has mass.
"""

from __future__ import annotations

from collections.abc import Collection

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers.description import JointSpec, URDFDescription

__all__ = ["check_massless_bodies"]


def _body_heads(description: URDFDescription, locked: Collection[str],
                parent_joint: dict[str, JointSpec]) -> dict[str, str]:
    """Link name -> the link that heads its body (fixed and locked joints lumped)."""

    def head(link: str) -> str:
        while link in parent_joint:
            joint = parent_joint[link]
            if joint.type != "fixed" and joint.name not in locked:
                return link
            link = joint.parent
        return link

    return {name: head(name) for name in description.links}


def check_massless_bodies(description: URDFDescription, locked: Collection[str] = (),
                          *, allow_massless: bool = False) -> None:
    """Refuse a body with something in the water and a rigid mass of 0.

    Args:
        description: The validated URDF.
        locked: Names of the locked joints (lumped like fixed ones).
        allow_massless: Accept such bodies (their links get buoyancy, added mass and
            drag, and no weight).

    Raises:
        URDFStructureError: naming the body's link, its joint and the links in the
            water, and saying what to add.
    """
    if allow_massless:
        return
    parent_joint = {j.child: j for j in description.joints.values()}
    heads = _body_heads(description, locked, parent_joint)
    mass: dict[str, float] = {}
    wet: dict[str, list[str]] = {}
    for name, link in description.links.items():
        mass[heads[name]] = mass.get(heads[name], 0.0) + link.mass
        # a <neutrally_buoyant> link without mass has its own, more precise error
        if (link.collisions or link.override is not None) and link.weight_buoyancy is None:
            wet.setdefault(heads[name], []).append(name)
    for head, links in wet.items():
        if mass[head] > 0.0:
            continue
        joint = parent_joint[head].name if head in parent_joint else None
        body = (f"the root body '{head}'" if joint is None
                else f"the body of joint '{joint}'")
        shaped = ", ".join(f"'{n}'" for n in links)
        raise URDFStructureError(
            f"mass must be > 0, got 0 for {body}, whose link(s) {shaped} have a shape in "
            "the water (collision geometry or hydrodynamic values): it would get buoyancy "
            "and added mass but no weight; add an <inertial> with <mass> and <inertia> "
            "(a link without <inertial> has mass 0), or pass allow_massless=True "
            "(--allow-massless) to keep it massless",
            path=description.source.label, element=f"link '{links[0]}'")
