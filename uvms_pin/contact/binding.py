"""Binding the constraint specifications to a model: frames checked, targets frozen.

:func:`bind_constraints` checks every specification against the model (the frame
exists; welds are neither redundant nor inconsistent) and gives them back with their
targets fixed: a :class:`~uvms_pin.contact.specs.Weld` without a placement gets the
frame's placement in ``q``, a :class:`~uvms_pin.contact.specs.PointAnchor` without an
anchor the point's world position in ``q``. A simulator binds once, at its initial
state, and passes the bound constraints at every step, so that drift is corrected.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pinocchio as pin

from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld

__all__ = ["bind_constraints", "frame_id"]

#: Two welds of one rigid body whose relative placements differ by more than this
#: (``|log6|``, [m] and [rad]) are inconsistent, else redundant.
CONSISTENCY_TOLERANCE = 1e-9


def frame_id(model: pin.Model, name: str) -> int:
    """The index of the frame ``name`` of ``model``, or a ContactError listing known ones."""
    if model.existFrame(name):
        return int(model.getFrameId(name))
    known = [f.name for f in model.frames if f.type == pin.FrameType.BODY][:6]
    raise ContactError(f"constraint frame '{name}' is not a frame of the model "
                       f"(known: {', '.join(known)}, ...)")


def _checked_spec(model: pin.Model, spec: object) -> Constraint:
    if type(spec).__name__ == "Grasp":
        raise ContactError(f"a Grasp (of frame '{spec.frame}') holds an environment body: "
                           f"give its valve in environment=[...]")
    if not isinstance(spec, (Weld, PointAnchor, PlaneContact)):
        raise ContactError(f"constraints must be Weld, PointAnchor or PlaneContact, "
                           f"got {type(spec).__name__}")
    fid = frame_id(model, spec.frame)
    if model.frames[fid].parentJoint == 0:
        raise ContactError(f"constraint frame '{spec.frame}' is fixed to the world: "
                           f"it cannot be constrained")
    return spec


def _frozen(data: pin.Data, model: pin.Model, spec: Constraint) -> Constraint:
    oMf = data.oMf[model.getFrameId(spec.frame)]
    if isinstance(spec, Weld) and spec.placement is None:
        return replace(spec, placement=pin.SE3(oMf))
    if isinstance(spec, PointAnchor) and spec.anchor is None:
        return replace(spec, anchor=np.array(oMf.act(spec.point)))
    return spec


def _check_welds(model: pin.Model, data: pin.Data, welds: list[Weld]) -> None:
    """Refuse two welds of one frame or of one rigid body (redundant or inconsistent)."""
    by_joint: dict[int, Weld] = {}
    for weld in welds:
        frame = model.frames[model.getFrameId(weld.frame)]
        other = by_joint.get(frame.parentJoint)
        if other is None:
            by_joint[frame.parentJoint] = weld
            continue
        if other.frame == weld.frame:
            raise ContactError(f"redundant welds: frame '{weld.frame}' is welded twice")
        # both frames move with one joint: their world placements must keep the relative
        # placement the model gives them, else no configuration satisfies both
        f_other = model.frames[model.getFrameId(other.frame)]
        relative_model = f_other.placement.actInv(frame.placement)
        relative_target = other.placement.actInv(weld.placement)
        error = float(np.linalg.norm(pin.log6(relative_model.actInv(relative_target)).vector))
        kind = "inconsistent" if error > CONSISTENCY_TOLERANCE else "redundant"
        raise ContactError(f"{kind} welds: frames '{other.frame}' and '{weld.frame}' move "
                           f"with one joint (relative placement error {error:.3g})")


def bind_constraints(uvms: object, constraints: Sequence[Constraint],
                     q: np.ndarray) -> tuple[Constraint, ...]:
    """Check ``constraints`` against ``uvms``'s model and fix their targets at ``q``.

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        constraints: Weld, PointAnchor and PlaneContact specifications.
        q: The configuration (nq,) the targets left None are taken at.

    Returns:
        The specifications, in order, every weld with a placement and every anchor with
        an anchor point (the world points they are held at).
    """
    if isinstance(constraints, (Weld, PointAnchor, PlaneContact)) \
            or not isinstance(constraints, Sequence):
        raise ContactError(f"constraints must be a sequence of constraints, got "
                           f"{type(constraints).__name__}")
    model = uvms.model  # type: ignore[attr-defined]
    specs = [_checked_spec(model, spec) for spec in constraints]
    data = uvms.data  # type: ignore[attr-defined]
    pin.framesForwardKinematics(model, data, q)
    bound = tuple(_frozen(data, model, spec) for spec in specs)
    _check_welds(model, data, [spec for spec in bound if isinstance(spec, Weld)])
    return bound
