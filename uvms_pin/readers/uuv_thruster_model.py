"""UUV Simulator's thruster model: input -> rotor speed -> thrust, in steady state.

What ``ThrusterPlugin::Update`` (``uuv_gazebo_plugins/src/ThrusterPlugin.cc`` at commit
bfb40cb1, ``TP`` below) does with an input ``u`` each step:

    c = gain clamp(u, clampMin, clampMax)                       (TP:213-217)
    x = propeller_efficiency D(c)                                (TP:225-226)
    f = clamp(thrust_efficiency F(x), thrustMin, thrustMax)      (TP:230-236)

with ``D`` the rotor dynamics (:mod:`uvms_pin.readers.uuv_dynamics`; here its steady
state) and ``F`` the conversion function (``ThrusterConversionFcn.cc``, ``TC`` below):

* ``Basic`` (``<rotorConstant>`` k): ``F(x) = k x |x|`` (TC:87-90);
* ``Bessa`` (``<rotorConstantL>``, ``<rotorConstantR>``, ``<deltaL>``, ``<deltaR>``):
  with ``b = x |x|``, ``F = kL (b - dL)`` for ``b <= dL``, ``kR (b - dR)`` for
  ``b >= dR``, 0 between (a dead zone; TC:159-175; ``kL, kR >= 0``, ``dL <= 0 <= dR``,
  TC:187-194);
* ``LinearInterp`` (``<inputValues>``, ``<outputValues>``): a table, linear between its
  inputs and constant beyond them (TC:268-297; a repeated input keeps its last output,
  as the ``std::map`` it fills, TC:306-309).

The force ``f`` [N] pushes the thruster link along the rotor joint's axis at the link's
center of mass (``AddRelativeForce``, TP:239-241). Without ``clampMin``/``clampMax`` or
``thrustMin``/``thrustMax`` UUV Simulator uses ``-DBL_MAX``/``DBL_MAX`` (TP:44-47): no
limit. A ``clampMin >= clampMax`` (or ``thrustMin >= thrustMax``) makes it fall back to no
limit (TP:117-122, 131-136), and an efficiency outside [0, 1] to 1 (TP:142-163); this
model does the same, and the reader says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import UVMSError
from uvms_pin.readers.uuv_dynamics import UUVDynamics

__all__ = [
    "CONVERSION_PARAMETERS",
    "BasicConversion",
    "BessaConversion",
    "LinearInterpConversion",
    "UUVConversion",
    "UUVThrusterModel",
]

FloatArray = NDArray[np.float64]

CONVERSION_PARAMETERS: dict[str, tuple[str, ...]] = {
    "Basic": ("rotorConstant",),
    "Bessa": ("rotorConstantL", "rotorConstantR", "deltaL", "deltaR"),
    "LinearInterp": ("inputValues", "outputValues"),
}
"""The ``<type>`` of a ``<conversion>`` element -> the elements it reads (TC)."""


@dataclass(frozen=True)
class BasicConversion:
    """``F(x) = k x |x|`` (TC:87-90).

    Attributes:
        rotor_constant: k [N s^2 / rad^2 for x in rad/s].
    """

    rotor_constant: float

    def thrust(self, x: ArrayLike) -> FloatArray:
        """``F(x)`` [N] of rotor speeds x."""
        x = np.asarray(x, dtype=np.float64)
        return self.rotor_constant * np.abs(x) * x

    def speed(self, f: ArrayLike) -> FloatArray:
        """The rotor speed x with ``F(x) = f`` (needs k != 0)."""
        b = np.asarray(f, dtype=np.float64) / self.rotor_constant
        return np.sign(b) * np.sqrt(np.abs(b))

    def knots(self) -> tuple[float, ...]:
        """Speeds where F changes slope (none: F is monotone)."""
        return ()


@dataclass(frozen=True)
class BessaConversion:
    """Bessa's dead-zone conversion (TC:159-175).

    Attributes:
        rotor_constant_l: kL >= 0, for ``x |x| <= dL``.
        rotor_constant_r: kR >= 0, for ``x |x| >= dR``.
        delta_l: dL <= 0.
        delta_r: dR >= 0.
    """

    rotor_constant_l: float
    rotor_constant_r: float
    delta_l: float
    delta_r: float

    def thrust(self, x: ArrayLike) -> FloatArray:
        """``F(x)`` [N] of rotor speeds x."""
        x = np.asarray(x, dtype=np.float64)
        b = x * np.abs(x)
        return np.where(b <= self.delta_l, self.rotor_constant_l * (b - self.delta_l),
                        np.where(b >= self.delta_r, self.rotor_constant_r * (b - self.delta_r),
                                 0.0))

    def speed(self, f: ArrayLike) -> FloatArray:
        """A rotor speed x with ``F(x) = f`` (0 for f = 0, in the dead zone)."""
        f = np.asarray(f, dtype=np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            b = np.where(f > 0.0, f / self.rotor_constant_r + self.delta_r,
                         np.where(f < 0.0, f / self.rotor_constant_l + self.delta_l, 0.0))
        return np.sign(b) * np.sqrt(np.abs(b))

    def knots(self) -> tuple[float, ...]:
        """Speeds where F changes slope (the dead zone's ends)."""
        return (-float(np.sqrt(-self.delta_l)), float(np.sqrt(self.delta_r)))


@dataclass(frozen=True)
class LinearInterpConversion:
    """A table (TC:268-297): inputs sorted, a repeated input keeps its last output.

    Attributes:
        input_values: The table's inputs, strictly increasing (k >= 1,).
        output_values: The thrust at each [N].
    """

    input_values: tuple[float, ...]
    output_values: tuple[float, ...]

    @classmethod
    def from_lists(cls, inputs: ArrayLike, outputs: ArrayLike) -> LinearInterpConversion:
        """The table UUV Simulator builds: ``lookupTable[in[i]] = out[i]`` in order."""
        table = dict(zip(np.asarray(inputs, dtype=float).tolist(),
                         np.asarray(outputs, dtype=float).tolist()))
        keys = sorted(table)
        return cls(tuple(keys), tuple(table[k] for k in keys))

    def thrust(self, x: ArrayLike) -> FloatArray:
        """``F(x)`` [N] by TC:273-296's formula ``(o0 w0 + o1 w1) / (w0 + w1)``."""
        x = np.asarray(x, dtype=np.float64)
        keys = np.asarray(self.input_values)
        outs = np.asarray(self.output_values)
        m = keys.size
        if m == 1:
            return np.full_like(x, outs[0])
        j = np.searchsorted(keys, x, side="left")  # std::map::lower_bound
        jc = np.clip(j, 1, m - 1)
        i0, i1, o0, o1 = keys[jc - 1], keys[jc], outs[jc - 1], outs[jc]
        with np.errstate(invalid="ignore"):  # masked below: x beyond the table
            w1, w0 = x - i0, i1 - x
            mid = (o0 * w0 + o1 * w1) / (w0 + w1)
        return np.where(j == 0, outs[0], np.where(j >= m, outs[-1], mid))

    def speed(self, f: ArrayLike) -> FloatArray:
        """The input with ``F(x) = f`` (needs strictly increasing outputs)."""
        outs = np.asarray(self.output_values)
        if outs.size < 2 or np.any(np.diff(outs) <= 0.0):
            raise UVMSError(f"LinearInterp conversion: outputs {outs.tolist()} are not "
                            "strictly increasing, so a thrust does not give one input")
        return np.interp(f, outs, np.asarray(self.input_values))

    def knots(self) -> tuple[float, ...]:
        """Speeds where F changes slope (the table's inputs)."""
        return self.input_values


UUVConversion = BasicConversion | BessaConversion | LinearInterpConversion
"""One ``<conversion>``: rotor speed -> thrust."""


@dataclass(frozen=True)
class UUVThrusterModel:
    """One UUV Simulator thruster plugin, as read (module docstring).

    The provenance of a :class:`~uvms_pin.readers.thrusters.ThrusterSpec` read from
    the plugin.

    Attributes:
        plugin: The ``<plugin filename=... name=...>`` label.
        thruster_id: ``<thrusterID>`` (UUV's topics ``/<model>/thrusters/<id>/``).
        link_name: ``<linkName>``, the rotor link the force pushes.
        joint_name: ``<jointName>``, the rotor joint (its axis is the thrust direction).
        dynamics: The rotor dynamics (not simulated: its steady state is used).
        conversion: Rotor speed -> thrust.
        gain: ``<gain>`` (default 1).
        clamp_min: Input clamp after UUV's fallback [input unit] (-inf: none).
        clamp_max: Input clamp after UUV's fallback (+inf: none).
        thrust_min: Thrust clamp after UUV's fallback [N] (-inf: none).
        thrust_max: Thrust clamp after UUV's fallback [N] (+inf: none).
        thrust_efficiency: ``<thrust_efficiency>`` in [0, 1] after UUV's fallback.
        propeller_efficiency: ``<propeller_efficiency>`` in [0, 1] after UUV's fallback.
        notes: What was read and corrected as UUV Simulator corrects it, for reports.
    """

    plugin: str
    thruster_id: int
    link_name: str
    joint_name: str
    dynamics: UUVDynamics
    conversion: UUVConversion
    gain: float = 1.0
    clamp_min: float = -np.inf
    clamp_max: float = np.inf
    thrust_min: float = -np.inf
    thrust_max: float = np.inf
    thrust_efficiency: float = 1.0
    propeller_efficiency: float = 1.0
    notes: tuple[str, ...] = ()

    def rotor_speed(self, u: ArrayLike) -> FloatArray:
        """Steady-state rotor speed ``x = eff_p D(gain clamp(u))`` of inputs u (TP:213-226)."""
        c = np.clip(np.asarray(u, dtype=np.float64), self.clamp_min, self.clamp_max)
        x = self.dynamics.steady_state(self.gain * c)
        return self.propeller_efficiency * x

    def thrust_of_speed(self, x: ArrayLike) -> FloatArray:
        """Thrust [N] ``clamp(eff_t F(x), thrustMin, thrustMax)`` of rotor speeds x (TP:230-236)."""
        f = self.thrust_efficiency * self.conversion.thrust(x)
        return np.clip(f, self.thrust_min, self.thrust_max)

    def thrust(self, u: ArrayLike) -> FloatArray:
        """Steady-state thrust [N] of UUV inputs u (the chain of the module docstring)."""
        return self.thrust_of_speed(self.rotor_speed(u))

    def speed_for_thrust(self, f: ArrayLike) -> FloatArray:
        """A rotor speed giving thrust f [N] (within the thrust limits; needs eff_t > 0).

        Raises:
            UVMSError: when no speed gives a thrust other than 0 (thrust efficiency 0,
                or a conversion of constant 0), or the result is not finite.
        """
        if self.thrust_efficiency == 0.0:
            raise UVMSError(f"{self.plugin}: thrust_efficiency is 0, so every rotor speed "
                            "gives 0 N; no speed gives another thrust")
        f = np.clip(np.asarray(f, dtype=np.float64), self.thrust_min, self.thrust_max)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = self.conversion.speed(f / self.thrust_efficiency)
        return self._finite("rotor speed", x, f)

    def input_for_thrust(self, f: ArrayLike) -> FloatArray:
        """A UUV input giving the steady-state thrust f [N] (needs gain, eff_p, eff_t != 0).

        The inverse of :meth:`thrust` where it is one-to-one; the result is clipped to
        the input clamp.

        Raises:
            UVMSError: when the chain cannot be inverted (a gain or an efficiency of 0,
                a conversion of constant 0) or the result is not finite.
        """
        for name in ("gain", "propeller_efficiency"):
            if getattr(self, name) == 0.0:
                raise UVMSError(f"{self.plugin}: {name} is 0, so every input gives the "
                                "same rotor speed; no input gives another thrust")
        x = self.speed_for_thrust(f) / self.propeller_efficiency
        u = np.clip(self.dynamics.input_for(x) / self.gain, self.clamp_min, self.clamp_max)
        return self._finite("input", u, f)

    def _finite(self, what: str, value: FloatArray, f: FloatArray) -> FloatArray:
        """``value``, or a UVMSError naming the thrusts it is not finite for."""
        bad = ~np.isfinite(value)
        if np.any(bad):
            raise UVMSError(f"{self.plugin}: no finite {what} gives the thrust "
                            f"{np.atleast_1d(f)[np.atleast_1d(bad)].tolist()} N (the "
                            "conversion cannot reach it)")
        return value

    def force_limits(self) -> tuple[float, float]:
        """The least and greatest steady-state thrust [N] over all inputs (±inf: none).

        The chain is continuous, so over the input clamp interval its values form an
        interval; its ends are among the values at the clamp's ends and at the
        conversion's knots between them (the dynamics and ``x |x|`` are monotone).
        """
        clamp = np.array([self.clamp_min, self.clamp_max])
        inputs = _times(self.gain, clamp)
        ends = _times(self.propeller_efficiency, self.dynamics.steady_state(inputs))
        lo, hi = float(np.min(ends)), float(np.max(ends))
        speeds = np.array([lo, hi, *(k for k in self.conversion.knots() if lo <= k <= hi)])
        with np.errstate(invalid="ignore"):  # 0 * inf: a zero constant at an infinite speed
            raw = self.conversion.thrust(speeds)
        forces = _times(self.thrust_efficiency, np.where(np.isnan(raw), 0.0, raw))
        forces = np.clip(forces, self.thrust_min, self.thrust_max)
        return float(forces.min()), float(forces.max())


def _times(a: float, x: FloatArray) -> FloatArray:
    """``a x`` with ``0 * inf = 0`` (a zero gain or efficiency holds an unbounded input)."""
    return np.zeros_like(x) if a == 0.0 else a * x
