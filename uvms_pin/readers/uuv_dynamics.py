"""UUV Simulator's ``<dynamics>`` of a thruster rotor or a fin, and its steady state.

UUV Simulator's thruster and fin plugins pass their input through a first-order
system before using it (``uuv_gazebo_plugins/src/Dynamics.cc`` at commit bfb40cb1;
``D`` below): the rotor's angular velocity for a thruster (``ThrusterPlugin.cc``:225-226),
the fin angle for a fin (``FinPlugin.cc``:155-156). The types and their equations:

* ``ZeroOrder``: ``x = u`` (D:85-88);
* ``FirstOrder`` (``<timeConstant>`` T [s]): ``x_k = x_{k-1} a + (1 - a) u`` with
  ``a = exp(-dt / T)`` (D:109-125), the exact step of ``T x' = u - x``;
* ``Yoerger`` (``<alpha>``, ``<beta>``): ``x' = beta u - alpha x |x|`` (D:160-173,
  Yoerger, Cooke and Slotine 1990);
* ``Bessa`` (``<Jmsp>``, ``<Kv1>``, ``<Kv2>``, ``<Kt>``, ``<Rm>``):
  ``Jmsp x' = u Kt / Rm - Kv1 x - Kv2 x |x|`` (D:232-246, Bessa, Dutra and Kreuzer 2006).

This project does not simulate these states: the rotor joint and the fin joint are
locked, and the rotor speed and fin angle are their **steady state** under a held
input, :meth:`UUVDynamics.steady_state` (``x = u`` for the first two types,
``alpha x |x| = beta u`` and ``Kv1 x + Kv2 x |x| = u Kt / Rm`` for the others). The
time constant or coefficients are kept and reported (``uvms info``), not dropped.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.readers._actuator_xml import ActuatorContext

__all__ = ["DYNAMICS_PARAMETERS", "UUVDynamics", "read_uuv_dynamics"]

FloatArray = NDArray[np.float64]

DYNAMICS_PARAMETERS: dict[str, tuple[str, ...]] = {
    "ZeroOrder": (),
    "FirstOrder": ("timeConstant",),
    "Yoerger": ("alpha", "beta"),
    "Bessa": ("Jmsp", "Kv1", "Kv2", "Kt", "Rm"),
}
"""The ``<type>`` of a ``<dynamics>`` element -> the elements it reads (Dynamics.cc)."""


@dataclass(frozen=True)
class UUVDynamics:
    """One ``<dynamics>`` element: its type and parameters.

    Attributes:
        type: A key of :data:`DYNAMICS_PARAMETERS`.
        parameters: Its parameters by element name (e.g. ``timeConstant`` [s]).
    """

    type: str
    parameters: tuple[tuple[str, float], ...] = ()

    def value(self, name: str) -> float:
        """One parameter by its element name."""
        return dict(self.parameters)[name]

    def steady_state(self, u: ArrayLike) -> FloatArray:
        """The state reached under a held input u (module docstring), same shape as u.

        ``ZeroOrder``/``FirstOrder``: ``u``; ``Yoerger``: ``sign(u) sqrt(|beta u| / alpha)``;
        ``Bessa``: ``sign(c) 2 |c| / (Kv1 + sqrt(Kv1^2 + 4 Kv2 |c|))`` with
        ``c = u Kt / Rm`` (the root of ``Kv1 x + Kv2 x |x| = c``, written without
        cancellation).
        """
        u = np.asarray(u, dtype=np.float64)
        if self.type in ("ZeroOrder", "FirstOrder"):
            return u.copy()
        if self.type == "Yoerger":
            c = self.value("beta") * u / self.value("alpha")
            return np.sign(c) * np.sqrt(np.abs(c))
        c = u * self.value("Kt") / self.value("Rm")
        kv1, kv2 = self.value("Kv1"), self.value("Kv2")
        with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 at c = 0, inf/inf
            x = 2.0 * np.abs(c) / (kv1 + np.sqrt(kv1 * kv1 + 4.0 * kv2 * np.abs(c)))
        x = np.where(c == 0.0, 0.0, np.where(np.isinf(c), np.inf, x))
        return np.sign(c) * x

    def input_for(self, x: ArrayLike) -> FloatArray:
        """The held input whose steady state is x (the inverse of :meth:`steady_state`)."""
        x = np.asarray(x, dtype=np.float64)
        if self.type in ("ZeroOrder", "FirstOrder"):
            return x.copy()
        if self.type == "Yoerger":
            return self.value("alpha") * x * np.abs(x) / self.value("beta")
        return ((self.value("Kv1") * x + self.value("Kv2") * x * np.abs(x))
                * self.value("Rm") / self.value("Kt"))

    def describe(self) -> str:
        """One line for reports: the type and parameters, and that it is not simulated."""
        values = ", ".join(f"{k} {v:g}" + (" s" if k == "timeConstant" else "")
                           for k, v in self.parameters)
        return (f"{self.type}{' (' + values + ')' if values else ''}: not simulated, "
                "the steady state is used")


def read_uuv_dynamics(elem: ET.Element, ctx: ActuatorContext) -> UUVDynamics:
    """A ``<dynamics>`` element, checked (``DynamicsFactory::CreateDynamics``, D:30-49).

    Args:
        elem: The ``<dynamics>`` element.
        ctx: Its context (the plugin's, inside ``<dynamics>``).

    Raises:
        URDFStructureError: for a missing or unknown ``<type>``, an unknown or missing
            parameter, a value that is not a finite number, and values with no steady
            state (a negative time constant, ``alpha <= 0``, ``beta = 0``, ``Jmsp <= 0``,
            negative ``Kv1``/``Kv2`` or both 0, ``Kt = 0``, ``Rm = 0``): UUV Simulator
            would return no dynamics (a crash) or an unstable one.
    """
    kind, found = ctx.typed(elem, DYNAMICS_PARAMETERS, "dynamics", "Dynamics.cc:33-46",
                            "Dynamics.cc")
    values = {name: ctx.number(found[name]) for name in DYNAMICS_PARAMETERS[kind]}
    _check_steady_state(kind, values, ctx)
    return UUVDynamics(kind, tuple(values.items()))


def _check_steady_state(kind: str, values: dict[str, float], ctx: ActuatorContext) -> None:
    """Refuse parameters with no stable steady state (see :func:`read_uuv_dynamics`)."""
    bad = None
    if kind == "FirstOrder" and values["timeConstant"] < 0.0:
        bad = f"timeConstant {values['timeConstant']:g} s < 0 makes the state diverge"
    elif kind == "Yoerger" and not (values["alpha"] > 0.0 and values["beta"] != 0.0):
        bad = (f"alpha {values['alpha']:g} and beta {values['beta']:g}: the steady state "
               "alpha x|x| = beta u needs alpha > 0 and beta != 0")
    elif kind == "Bessa":
        kv1, kv2 = values["Kv1"], values["Kv2"]
        if not (values["Jmsp"] > 0.0 and kv1 >= 0.0 and kv2 >= 0.0 and kv1 + kv2 > 0.0
                and values["Kt"] != 0.0 and values["Rm"] != 0.0):
            bad = (f"Jmsp {values['Jmsp']:g}, Kv1 {kv1:g}, Kv2 {kv2:g}, Kt {values['Kt']:g}, "
                   f"Rm {values['Rm']:g}: the steady state Kv1 x + Kv2 x|x| = u Kt/Rm needs "
                   "Jmsp > 0, Kv1 >= 0, Kv2 >= 0 (not both 0), Kt != 0 and Rm != 0")
    if bad is not None:
        raise ctx.error(f"{kind} dynamics: {bad}")
