"""MuJoCo's ellipsoid fluid coefficients fitted to the project's drag, link by link.

MuJoCo's ellipsoid model (``fluidshape="ellipsoid"``) gives each geom a wrench linear in its
five coefficients c = (blunt drag, slender drag, angular drag, Kutta lift, Magnus lift),
plus its added-mass velocity terms, which no coefficient scales:
``F(nu) = F_0(nu) + sum_k c_k B_k(nu)``. For each link, a free body with the link's geoms
alone (identity pose, no gravity) gives ``B_k`` from MuJoCo itself (``qfrc_fluid`` with
c = e_k, minus c = 0: for a free joint at the identity, the wrench about the body origin
in its frame). The coefficients minimize ``sum ||sum_k c_k B_k(nu) - F_drag(nu)||^2`` over
the fit's samples (the single-axis speeds of :class:`~uvms_pin.export.fit.FitRange` and as
many seeded random twists in the same box), c >= 0 (``scipy.optimize.nnls``);
F_drag is the link's whole drag (strips, lines, damping law). The residual is
``||B c - F|| / ||F||`` over the samples.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from uvms_pin.export.bodies import _member_drag
from uvms_pin.export.fit import FitRange
from uvms_pin.export.mjcf import geom_attributes
from uvms_pin.system import UVMS

__all__ = ["LinkFluidFit", "fit_fluid_coefficients", "FLUIDCOEF_NAMES"]

FloatArray = NDArray[np.float64]

FLUIDCOEF_NAMES = ("blunt drag", "slender drag", "angular drag", "Kutta lift", "Magnus lift")


@dataclass(frozen=True)
class LinkFluidFit:
    """One link's fitted coefficients.

    Attributes:
        link: The link.
        coefficients: One 5-tuple per geom (document order), >= 0.
        residual: ||B c - F|| / ||F|| over the samples (0 where F is 0).
        drag_rms: rms of ||F|| over the samples [N, N m].
    """

    link: str
    coefficients: tuple[tuple[float, ...], ...]
    residual: float
    drag_rms: float


def _samples(fit_range: FitRange) -> FloatArray:
    rows = [s * np.eye(6)[i] for i in range(6) for s in fit_range.speeds(i)]
    scale = np.array([fit_range.linear] * 3 + [fit_range.angular] * 3)
    random = np.random.default_rng(32).uniform(-1.0, 1.0, (len(rows), 6)) * scale
    return np.vstack([np.array(rows), random])


def _single_body(rho: float, geoms: list[dict[str, str]]):  # noqa: ANN202
    import mujoco

    root = ET.Element("mujoco")
    ET.SubElement(root, "option", density=repr(rho), viscosity="0", gravity="0 0 0")
    body = ET.SubElement(ET.SubElement(root, "worldbody"), "body", name="b")
    ET.SubElement(body, "freejoint")
    ET.SubElement(body, "inertial", pos="0 0 0", mass="1", diaginertia="1 1 1")
    for attrs in geoms:
        ET.SubElement(body, "geom", **attrs)
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    return model, mujoco.MjData(model)


def _wrenches(model, data, nus: FloatArray, coefs: FloatArray) -> FloatArray:  # noqa: ANN001
    import mujoco

    model.geom_fluid[:, 1:6] = coefs
    out = np.empty_like(nus)
    for k, nu in enumerate(nus):
        data.qvel[:] = nu  # identity pose: world = body axes, origin = body origin
        mujoco.mj_forward(model, data)
        out[k] = data.qfrc_fluid
    return out


def _nonnegative_fit(B: FloatArray, F: FloatArray) -> FloatArray:
    """``min ||B c - F||`` with c >= 0, on the normalized columns.

    A column below 1e-8 of the largest (a coefficient with no effect on these geoms,
    round-off only) gets c = 0.
    """
    norms = np.linalg.norm(B, axis=0)
    keep = norms > 1e-8 * max(float(norms.max()), 1e-300)
    c = np.zeros(B.shape[1])
    if np.any(keep):
        x, _ = nnls(B[:, keep] / norms[keep], F)
        c[keep] = x / norms[keep]
    return c


def fit_fluid_coefficients(uvms: UVMS, fit_range: FitRange) -> tuple[LinkFluidFit, ...]:
    """The fitted coefficients of every link with drag and primitive collision geoms."""
    fits = []
    nus = _samples(fit_range)
    for row in uvms.bodies:
        h = row.hydro
        link = uvms.description.links[row.name]
        geoms = [a for a in map(geom_attributes, link.collisions) if a is not None]
        if not geoms or not (len(h.strips) or len(h.segments) or h.has_damping_law):
            continue
        F = np.array([_member_drag(h, nu) for nu in nus]).ravel()
        model, data = _single_body(uvms.fluid.rho, geoms)
        n = len(geoms)
        base = _wrenches(model, data, nus, np.zeros((n, 5)))
        columns = []
        for k in range(5 * n):
            coefs = np.zeros(5 * n)
            coefs[k] = 1.0
            columns.append((_wrenches(model, data, nus, coefs.reshape(n, 5)) - base).ravel())
        B = np.column_stack(columns)
        c = _nonnegative_fit(B, F)
        norm = float(np.linalg.norm(F))
        residual = float(np.linalg.norm(B @ c - F)) / norm if norm > 0 else 0.0
        coefficients = tuple(tuple(float(x) for x in c[5 * g:5 * g + 5]) for g in range(n))
        fits.append(LinkFluidFit(row.name, coefficients, residual,
                                 float(np.sqrt(np.mean(F.reshape(-1, 6) ** 2) * 6))))
    return tuple(fits)
