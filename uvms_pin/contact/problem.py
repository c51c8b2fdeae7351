"""The constraint problem at a state, on Pinocchio's constraint models.

Each bound specification becomes Pinocchio constraint models between the world
(``joint1 = 0``, the target frame ``c1``) and the robot's frame (``joint2``, ``c2``):
a weld a ``pin.FrameAnchorConstraintModel`` (rows: the twist of ``c2`` relative to
``c1``, expressed in ``c1``), an anchor a ``pin.PointAnchorConstraintModel`` (``c1``
world-aligned), each active contact point a ``pin.PointContactConstraintModel`` with a
``pin.CoulombFrictionCone`` (``c1`` on the plane, its z axis the plane's normal; the
normal row last). Pinocchio gives the Jacobian ``J`` (``pin.getConstraintsJacobian``),
the drift ``J_dot v`` (the constraint acceleration at ``a = 0``) and the errors; the
force ``lambda`` of the rows acts on the robot, ``tau + J^T lambda``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld

__all__ = ["ConstraintProblem", "build_problem"]

FloatArray = NDArray[np.float64]


@dataclass
class ConstraintProblem:
    """The constraint rows at one state.

    Attributes:
        models: The Pinocchio constraint models (``pin.StdVec_ConstraintModel``).
        datas: Their data, evaluated at the state.
        J: Constraint Jacobian (m, nv).
        drift: ``J_dot v``, the rows' acceleration at ``a = 0`` (m,).
        position_error: The Baumgarte position error of each row (m,) (0 for the
            tangential rows of a contact and for a contact not penetrating).
        unilateral: Whether any row is a contact.
        slices: Per specification, the slice of its rows (empty for a contact whose
            points are all inactive).
        active: Per specification, the indices of its active contact points.
    """

    models: pin.StdVec_ConstraintModel
    datas: pin.StdVec_ConstraintData
    J: FloatArray
    drift: FloatArray
    position_error: FloatArray
    unilateral: bool
    slices: list[slice]
    active: list[FloatArray]


def _weld(model: pin.Model, spec: Weld) -> tuple[list, FloatArray]:
    frame = model.frames[model.getFrameId(spec.frame)]
    c = pin.FrameAnchorConstraintModel(model, 0, spec.placement, frame.parentJoint,
                                       frame.placement)
    return [c], np.array([])


def _anchor(model: pin.Model, spec: PointAnchor) -> tuple[list, FloatArray]:
    frame = model.frames[model.getFrameId(spec.frame)]
    c2 = frame.placement * pin.SE3(np.eye(3), spec.point)
    c = pin.PointAnchorConstraintModel(model, 0, pin.SE3(np.eye(3), spec.anchor),
                                       frame.parentJoint, c2)
    return [c], np.array([])


def _contact(model: pin.Model, data: pin.Data, spec: PlaneContact) -> tuple[list, FloatArray]:
    frame = model.frames[model.getFrameId(spec.frame)]
    oMf = data.oMf[model.getFrameId(spec.frame)]
    rotation = spec.rotation
    built, gaps = [], []
    for point in spec.points:
        p_W = oMf.act(point)
        gap = float(spec.normal @ p_W - spec.offset)
        if gap > spec.margin:
            continue
        on_plane = pin.SE3(rotation, p_W - gap * spec.normal)
        c = pin.PointContactConstraintModel(model, 0, on_plane, frame.parentJoint,
                                            frame.placement * pin.SE3(np.eye(3), point))
        c.setFriction(spec.mu)
        built.append(c)
        gaps.append(gap)
    return built, np.array(gaps)


def _rows(model: pin.Model, data: pin.Data, spec: Constraint) -> tuple[list, FloatArray]:
    if isinstance(spec, Weld):
        return _weld(model, spec)
    if isinstance(spec, PointAnchor):
        return _anchor(model, spec)
    return _contact(model, data, spec)


def _cat(parts: list[FloatArray]) -> FloatArray:
    return np.concatenate(parts) if parts else np.zeros(0)


def build_problem(model: pin.Model, data: pin.Data, bound: tuple[Constraint, ...],
                  q: FloatArray, v: FloatArray) -> ConstraintProblem:
    """The constraint rows of ``bound`` at ``(q, v)`` (``data`` is written)."""
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    models, datas = pin.StdVec_ConstraintModel(), pin.StdVec_ConstraintData()
    slices, active, errors, drifts = [], [], [], []
    row = 0
    for spec in bound:
        built, gaps = _rows(model, data, spec)
        start = row
        for i, constraint in enumerate(built):
            generic = pin.ConstraintModel(constraint)
            cdata = constraint.createData()
            constraint.calc(model, data, cdata)
            drifts.append(np.array(cdata.constraint_acceleration_error))
            if isinstance(spec, PlaneContact):
                errors.append(np.array([0.0, 0.0, min(gaps[i], 0.0)]))
            else:
                errors.append(np.array(cdata.constraint_position_error))
            models.append(generic)
            datas.append(generic.createData())
            row += constraint.residualSize()
        slices.append(slice(start, row))
        if isinstance(spec, PlaneContact):
            p_W = np.array([data.oMf[model.getFrameId(spec.frame)].act(p) for p in spec.points])
            active.append(np.flatnonzero(p_W @ spec.normal - spec.offset <= spec.margin))
        else:
            active.append(np.array([], dtype=int))
    for generic, cdata in zip(models, datas, strict=True):
        generic.calc(model, data, cdata)
    J = pin.getConstraintsJacobian(model, data, models, datas) if row else np.zeros((0, model.nv))
    return ConstraintProblem(models, datas, np.array(J), _cat(drifts), _cat(errors),
                             any(isinstance(s, PlaneContact) for s in bound), slices, active)
