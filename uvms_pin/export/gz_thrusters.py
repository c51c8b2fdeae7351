"""This project's thrusters as gz-sim Thruster systems (``gz::sim::systems::Thruster``).

What gz-sim does, read from gazebosim/gz-sim at commit 93bbf3ed
(``src/systems/thruster/Thruster.cc``, ``T``): the wrench ``a f`` goes on the joint's
child link (T:334-338) along the joint axis a (T:757-760); in its default mode
(``ForceCmd``, T:65; ``use_angvel_cmd`` false, T:264-269) the command *is* the force
f [N], clamped to ``[<min_thrust_cmd>, <max_thrust_cmd>]`` (T:520-521, 430-451); the
propeller's angular velocity is derived from it,
``omega = sign(f) sqrt(|f| / (rho C_T D^4))`` (T:562-580, Fossen 1994 p. 246), and only
turns the rotor joint. With ``use_angvel_cmd`` true the
command is omega [rad/s] and ``f = C_T rho D^4 |omega| omega`` (T:593-598): one quadratic,
odd in omega.

This project's thruster gives the force ``f = curve(c)`` of its command c (a
piecewise-linear table, :class:`uvms_pin.readers.thrusters.ThrustCurve`). Written:

* the force mode: ``<min_thrust_cmd>``/``<max_thrust_cmd>`` the curve's thrusts at the
  command limits (without a curve the force limits), so every force the project's thruster
  gives, gz-sim gives for the same force command, exactly; the curve itself (command ->
  force) has no place in this mode: the user's controller applies it;
* ``<thrust_coefficient>`` C_T and ``<propeller_diameter>`` D = 1 m (only ``C_T D^4``
  enters gz's law; this project holds no diameter): ``K = C_T rho D^4`` the least-squares
  fit of ``f_i = K |c_i| c_i`` over the curve's points (the command read as rad/s), so
  gz's rotor turns at about the command; with ``use_angvel_cmd`` true gz would give
  ``K |c| c`` for the command c, and the report gives that law's difference from the
  curve at its points (the quadratic cannot hold an asymmetric or non-quadratic curve);
* ``<velocity_control>`` true: gz sets the rotor joint's speed instead of its PID pushing
  the rotor (whose inertia is zero here, :data:`~uvms_pin.export.uuv_thrusters.ROTOR_MASS`);
  the thrust is the same either way (T:726-760).

Without a curve no coefficient is written (gz-sim's defaults, C_T = 1, D = 0.02 m).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from uvms_pin.export.elements import num, sub
from uvms_pin.export.errors import ExportModelError
from uvms_pin.readers.thrusters import ThrusterSpec
from uvms_pin.system import UVMS

__all__ = ["GZ_THRUSTER", "PROPELLER_DIAMETER", "force_limits", "quadratic_coefficient",
           "thruster_entries", "write_gz_thrusters"]

GZ_THRUSTER = ("gz-sim-thruster-system", "gz::sim::systems::Thruster")
PROPELLER_DIAMETER = 1.0
"""``<propeller_diameter>`` written [m]: only ``C_T D^4`` enters gz's law."""




def force_limits(t: ThrusterSpec) -> tuple[float, float]:
    """The force range [N] of thruster ``t``: its curve at the command limits."""
    lo, hi = t.min_thrust_cmd, t.max_thrust_cmd
    if t.curve is not None:
        lo, hi = (float(x) for x in t.curve.force([lo, hi]))
    return float(lo), float(hi)


def quadratic_coefficient(t: ThrusterSpec) -> float | None:
    """``K`` [N s^2/rad^2]: the least-squares ``f_i = K |c_i| c_i`` over the curve's points.

    ``K = sum f_i s_i / sum s_i^2``, ``s_i = |c_i| c_i``; None without a curve.
    """
    if t.curve is None:
        return None
    c, f = np.asarray(t.curve.command), np.asarray(t.curve.thrust)
    s = np.abs(c) * c
    return float(s @ f / (s @ s))


def write_gz_thrusters(model: ET.Element, uvms: UVMS, joint_of: dict[str, str]) -> None:
    """One Thruster system per thruster on its rotor joint ``joint_of[name]``."""
    rho = uvms.fluid.rho
    for t in uvms.description.thrusters:
        lo, hi = force_limits(t)
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ExportModelError(f"thruster '{t.name}': an unbounded force (no clamp, no "
                                   "thrust limit) is not written: this project reads a gz "
                                   "Thruster's <min_thrust_cmd>/<max_thrust_cmd> as its limits")
        plugin = sub(model, "plugin", filename=GZ_THRUSTER[0], name=GZ_THRUSTER[1])
        sub(plugin, "joint_name", joint_of[t.name])
        sub(plugin, "max_thrust_cmd", num(hi))
        sub(plugin, "min_thrust_cmd", num(lo))
        sub(plugin, "fluid_density", num(rho))
        K = quadratic_coefficient(t)
        if K is not None:
            sub(plugin, "thrust_coefficient", num(K / (rho * PROPELLER_DIAMETER**4)))
            sub(plugin, "propeller_diameter", num(PROPELLER_DIAMETER))
        sub(plugin, "velocity_control", "true")


def thruster_entries(uvms: UVMS) -> list[dict[str, Any]]:
    """Per thruster: what was written and what gz's rotor-speed law would lose."""
    out = []
    for t in uvms.description.thrusters:
        lo, hi = force_limits(t)
        entry: dict[str, Any] = {
            "name": t.name, "mode": "force command (use_angvel_cmd false): exact force",
            "force limits [N]": [lo, hi]}
        K = quadratic_coefficient(t)
        if K is not None and t.curve is not None:
            c, f = np.asarray(t.curve.command), np.asarray(t.curve.thrust)
            err = K * np.abs(c) * c - f
            entry.update({
                "K = C_T rho D^4 [N s^2/rad^2]": K,
                "thrust_coefficient": K / (uvms.fluid.rho * PROPELLER_DIAMETER**4),
                "propeller_diameter [m]": PROPELLER_DIAMETER,
                "use_angvel_cmd law K|c|c vs the curve: max |diff| [N]":
                    float(np.abs(err).max()),
                "use_angvel_cmd law: max |diff| / max |f|":
                    float(np.abs(err).max() / np.abs(f).max())})
        out.append(entry)
    return out
