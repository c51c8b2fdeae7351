"""The bodies a simulator sees: links merged over fixed joints, with their fluid terms.

Gazebo (and so UUV Simulator and gz-sim) merges every link on a ``fixed`` joint into its
parent (:mod:`uvms_pin.readers.merged_bodies`), and a plugin block names the merged
link. An exported body is therefore the *top* link of a chain of fixed joints with
every body of the chain moved into its frame:

* volume ``V = sum V_m`` and centre of buoyancy ``c = sum V_m c_m / V`` (eq. 40.9);
* added mass ``M_A = sum X_m^T M_A,m X_m`` (kinetic energy kept,
  :func:`hydrodynamics.spatial.transform_inertia_to`), X_m the twist map top -> m;
* linear damping ``D_L = sum X_m^T D_L,m X_m`` (power kept: exact for a linear law);
* the top link's own quadratic diagonal and forward-speed matrix, which do not move
  between frames exactly; every other drag (strips eqs. 40.3-40.8, closed-form lines,
  the quadratic and forward-speed laws of the other members, off-diagonal quadratic
  entries) is the body's *fitted* drag (:mod:`uvms_pin.export.fit`).

Every quantity is in the top link's frame about its origin (FLU), linear first, SI,
positive = dissipative (the project's convention, :mod:`hydrodynamics.damping`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import HydroBody, damping_wrench, drag_wrench
from hydrodynamics.line_drag import segment_wrenches
from hydrodynamics.spatial import transform_inertia_to, twist_transform
from uvms_pin.system import UVMS

__all__ = ["ExportBody", "export_bodies", "top_link"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class _Member:
    """One link of a merged body: its hydrodynamics and the twist map top -> member."""

    hydro: HydroBody
    X_m_top: FloatArray  # (6, 6): nu_m = X nu_top; the wrench about the top is X^T F_m
    is_top: bool


@dataclass(frozen=True)
class ExportBody:
    """One merged body of the exported model (frame: the top link's, about its origin).

    Attributes:
        link: The top link (the one Gazebo keeps).
        members: The links merged into it that have fluid terms.
        frame_id: Pinocchio frame of ``link`` in the model exported.
        volume: Displaced volume [m^3].
        center_of_buoyancy_L: [m], shape (3,).
        added_mass_L: [kg, kg m, kg m^2], shape (6, 6), positive.
        linear_damping_L: Exactly held linear damping D_L [N s/m ...], (6, 6).
        quadratic_diagonal_L: Exactly held quadratic diagonal [N s^2/m^2 ...], (6,).
        forward_speed_L: The top link's D_LFS [N s^2/m^2 ...], (6, 6).
        has_fitted_drag: Some drag is not held exactly and must be fitted.
    """

    link: str
    members: tuple[str, ...]
    frame_id: int
    volume: float
    center_of_buoyancy_L: FloatArray
    added_mass_L: FloatArray
    linear_damping_L: FloatArray
    quadratic_diagonal_L: FloatArray
    forward_speed_L: FloatArray
    has_fitted_drag: bool
    _members: tuple[_Member, ...] = ()

    def drag_wrench(self, nu_r_L: FloatArray) -> FloatArray:
        """The project's whole drag of the body ``-D(nu_r) nu_r`` [N, N m], (6,).

        Strips, closed-form lines and damping laws of every member, each at its own
        twist ``X_m nu_r``, brought to the top link's origin by ``X_m^T``.
        """
        return self._sum(nu_r_L, lambda m, nu: _member_drag(m.hydro, nu))

    def fitted_part(self, nu_r_L: FloatArray) -> FloatArray:
        """The drag not held exactly: :meth:`drag_wrench` minus :meth:`exact_wrench`."""
        return self.drag_wrench(nu_r_L) - self.exact_wrench(nu_r_L)

    def exact_wrench(self, nu_r_L: FloatArray) -> FloatArray:
        """``-(D_L nu + u D_LFS nu + diag(q) |nu| nu)`` of the exactly held matrices."""
        return damping_wrench(self.linear_damping_L, np.diag(self.quadratic_diagonal_L),
                              self.forward_speed_L, nu_r_L)

    def _sum(self, nu: FloatArray, law: Callable[[_Member, FloatArray], FloatArray]
             ) -> FloatArray:
        nu = np.asarray(nu, dtype=np.float64)
        return sum((m.X_m_top.T @ law(m, m.X_m_top @ nu) for m in self._members),
                   np.zeros(6))


def _member_drag(hydro: HydroBody, nu: FloatArray) -> FloatArray:
    wrench = drag_wrench(hydro.strips, nu) + segment_wrenches(
        hydro.segments, np.zeros(len(hydro.segments), dtype=np.intp), nu[None, :])[0]
    return wrench + damping_wrench(hydro.linear_damping_L, hydro.quadratic_damping_L,
                                   hydro.forward_speed_damping_L, nu)


def _has_fluid_terms(hydro: HydroBody) -> bool:
    return bool(hydro.volume > 0.0 or np.any(hydro.added_mass_L) or len(hydro.strips)
                or len(hydro.segments) or hydro.has_damping_law)


def top_link(uvms: UVMS, link: str) -> str:
    """The link Gazebo merges ``link`` into: up its chain of fixed joints."""
    parent_joint = {j.child: j for j in uvms.description.joints.values()}
    while link in parent_joint and parent_joint[link].type == "fixed":
        link = parent_joint[link].parent
    return link


def _placement(model: pin.Model, link: str) -> tuple[int, pin.SE3]:
    frame_id = int(model.getFrameId(link, pin.FrameType.BODY))
    return frame_id, model.frames[frame_id].placement


def _merge(uvms: UVMS, top: str, rows: list) -> ExportBody:  # noqa: ANN001 - BodyRow
    frame_id, iMtop = _placement(uvms.model, top)
    members, volume, moment = [], 0.0, np.zeros(3)
    M_A, D_L = np.zeros((6, 6)), np.zeros((6, 6))
    q_diag, D_LFS, fitted = np.zeros(6), np.zeros((6, 6)), False
    for row in rows:
        h = row.hydro
        topMm = iMtop.inverse() * uvms.model.frames[row.frame_id].placement
        R, p = topMm.rotation, topMm.translation
        X = twist_transform(R.T, -R.T @ p)  # twist in top -> twist in member
        is_top = row.name == top
        members.append(_Member(h, X, is_top))
        volume += h.volume
        moment += h.volume * (R @ h.center_of_buoyancy_L + p)
        M_A += transform_inertia_to(h.added_mass_L, R, p)
        D_L += X.T @ h.linear_damping_L @ X
        fitted |= bool(len(h.strips) or len(h.segments))
        if is_top:
            q_diag = np.diag(h.quadratic_damping_L).copy()
            D_LFS = np.array(h.forward_speed_damping_L, dtype=np.float64)
            off = h.quadratic_damping_L - np.diag(q_diag)
            fitted |= bool(np.any(off))
        else:
            fitted |= bool(np.any(h.quadratic_damping_L) or np.any(h.forward_speed_damping_L))
    cob = moment / volume if volume > 0.0 else np.zeros(3)
    return ExportBody(top, tuple(r.name for r in rows), frame_id, float(volume), cob,
                      0.5 * (M_A + M_A.T), D_L, q_diag, D_LFS, fitted, tuple(members))


def export_bodies(uvms: UVMS, *, merge_fixed: bool = True) -> tuple[ExportBody, ...]:
    """The bodies of ``uvms`` with fluid terms, in the order of its body table.

    Args:
        uvms: The model.
        merge_fixed: Merge links on fixed joints (Gazebo classic, UUV Simulator); False
            keeps every link its own body (gz-sim reading SDF keeps fixed links apart).
    """
    groups: dict[str, list] = {}
    for row in uvms.bodies:
        if _has_fluid_terms(row.hydro):
            top = top_link(uvms, row.name) if merge_fixed else row.name
            groups.setdefault(top, []).append(row)
    return tuple(_merge(uvms, top, rows) for top, rows in groups.items())
