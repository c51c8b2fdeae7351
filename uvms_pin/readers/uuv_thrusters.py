"""UUV Simulator's thruster plugin block, read and mapped to this project's thruster.

A URDF written for UUV Simulator declares each thruster as

.. code-block:: xml

    <gazebo>
      <plugin name="rexrov_0_thruster_model" filename="libuuv_thruster_ros_plugin.so">
        <linkName>rexrov/thruster_0</linkName> <jointName>rexrov/thruster_0_joint</jointName>
        <thrusterID>0</thrusterID>
        <dynamics><type>FirstOrder</type><timeConstant>0.05</timeConstant></dynamics>
        <conversion><type>Basic</type><rotorConstant>0.00031</rotorConstant></conversion>
      </plugin>
    </gazebo>

Every child is read (``ThrusterPlugin::Load``, ``ThrusterPlugin.cc``:70-189 at commit
bfb40cb1, ``TP`` below): ``linkName``, ``thrusterID``, ``dynamics``, ``conversion``
(required, TP:84-103), ``jointName`` (optional in UUV Simulator's code but dereferenced
for the thrust axis at TP:185-188, so required here), ``gain``, ``clampMin``,
``clampMax``, ``thrustMin``, ``thrustMax``, ``thrust_efficiency``,
``propeller_efficiency`` (TP:110-163); any other child is refused by name.

The mapping to a :class:`~uvms_pin.readers.thrusters.ThrusterSpec`:

* **link**: the rotor joint's parent P, the body the rotor link is lumped into (the
  rotor joint is locked at 0: :attr:`UUVThrusters.implied_locks`);
* **point**: the rotor link's center of mass, in P: ``p_PJ + R_PJ c_L``. UUV Simulator
  pushes with ``AddRelativeForce`` (TP:241), which Gazebo applies at the link's center
  of mass (ODE's ``dBodyAddRelForce``);
* **direction**: the rotor joint's axis, in P: ``R_PJ a_J``. TP:185-188 turns the joint's
  world axis into the joint frame, which is the rotor link's frame (URDF), and
  applies the force along it in that link's frame;
* **limits**: the project's command is the thrust force [N] (gz-sim's default mode); its
  limits are the least and greatest steady-state thrust over all inputs
  (:meth:`~uvms_pin.readers.uuv_thruster_model.UUVThrusterModel.force_limits`): from
  ``thrustMin``/``thrustMax``, or from the input clamp through the conversion; with
  neither (UUV's ``±DBL_MAX``, TP:44-47), the limits are ±inf: an unbounded thruster;
* **provenance**: the :class:`~uvms_pin.readers.uuv_thruster_model.UUVThrusterModel`
  with UUV's input -> rotor speed -> thrust chain, to convert UUV commands.

The rotor dynamics (``FirstOrder`` time constant, ...) is not simulated: the thrust is
its steady state; the notes say so (``uvms info``).
"""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from uvms_pin.readers._actuator_xml import TURNING_JOINT_TYPES, ActuatorContext
from uvms_pin.readers.thrusters import ThrusterSpec
from uvms_pin.readers.uuv_dynamics import read_uuv_dynamics
from uvms_pin.readers.uuv_thruster_model import (
    CONVERSION_PARAMETERS,
    BasicConversion,
    BessaConversion,
    LinearInterpConversion,
    UUVConversion,
    UUVThrusterModel,
)

if TYPE_CHECKING:
    from uvms_pin.readers.description import JointSpec, LinkSpec

__all__ = ["THRUSTER_CHILDREN", "read_uuv_thruster"]

FloatArray = NDArray[np.float64]

THRUSTER_CHILDREN = ("linkName", "jointName", "thrusterID", "gain", "clampMin", "clampMax",
                     "thrustMin", "thrustMax", "thrust_efficiency", "propeller_efficiency",
                     "dynamics", "conversion")
"""Every element ``ThrusterPlugin::Load`` reads (TP:84-163)."""



def _conversion(elem: ET.Element, ctx: ActuatorContext) -> UUVConversion:
    """A ``<conversion>`` (``ConversionFunctionFactory``, ThrusterConversionFcn.cc:23-42)."""
    kind, found = ctx.typed(elem, CONVERSION_PARAMETERS, "conversion",
                            "ThrusterConversionFcn.cc:23-42", "ThrusterConversionFcn.cc")
    names = CONVERSION_PARAMETERS[kind]
    if kind == "Basic":
        return BasicConversion(ctx.number(found["rotorConstant"]))
    if kind == "Bessa":
        values = [ctx.number(found[n]) for n in names]
        kl, kr, dl, dr = values
        if not (kl >= 0.0 and kr >= 0.0 and dl <= 0.0 and dr >= 0.0):
            raise ctx.error(f"Bessa conversion: rotorConstantL {kl:g}, rotorConstantR {kr:g}, "
                            f"deltaL {dl:g}, deltaR {dr:g}; UUV Simulator asserts "
                            "rotorConstantL, rotorConstantR, deltaR >= 0 and deltaL <= 0 "
                            "(ThrusterConversionFcn.cc:187-194)")
        return BessaConversion(kl, kr, dl, dr)
    inputs = ctx.number_list(found["inputValues"])
    outputs = ctx.number_list(found["outputValues"])
    if inputs.size != outputs.size:
        raise ctx.error(f"LinearInterp conversion: {inputs.size} inputValues and "
                        f"{outputs.size} outputValues; UUV Simulator needs as many "
                        "(ThrusterConversionFcn.cc:256-262)")
    return LinearInterpConversion.from_lists(inputs, outputs)


def _limit_pair(found: dict[str, ET.Element], ctx: ActuatorContext, low: str, high: str,
                notes: list[str], where: str) -> tuple[float, float]:
    """A ``(min, max)`` pair, ±inf when absent; an inverted pair falls back to ±inf as UUV's."""
    lo = ctx.number(found[low]) if low in found else -math.inf
    hi = ctx.number(found[high]) if high in found else math.inf
    if lo >= hi:
        notes.append(f"{low} {lo:g} >= {high} {hi:g}: UUV Simulator falls back to no "
                     f"limit ({where}), and so does this model")
        return -math.inf, math.inf
    return lo, hi


def _efficiency(found: dict[str, ET.Element], ctx: ActuatorContext, tag: str,
                notes: list[str], where: str) -> float:
    """An efficiency in [0, 1]; outside, 1 as UUV's fallback."""
    if tag not in found:
        return 1.0
    value = ctx.number(found[tag])
    if not 0.0 <= value <= 1.0:
        notes.append(f"{tag} {value:g} is outside [0, 1]: UUV Simulator uses 1 ({where}), "
                     "and so does this model")
        return 1.0
    return value


def _rotor_joint(found: dict[str, ET.Element], ctx: ActuatorContext, link: str,
                 links: Mapping[str, LinkSpec], joints: Mapping[str, JointSpec]) -> JointSpec:
    """The rotor joint, checked against the rotor link."""
    return ctx.driven_joint(found, ("linkName", "jointName"), link,
                            "UUV Simulator takes the thrust direction from the rotor joint's "
                            "axis (ThrusterPlugin.cc:185-188)", (links, joints),
                            TURNING_JOINT_TYPES, "rotor")


def read_uuv_thruster(plugin: ET.Element, label: str, links: Mapping[str, LinkSpec],
                      joints: Mapping[str, JointSpec], R_PJ: Mapping[str, FloatArray]
                      ) -> tuple[ThrusterSpec, UUVThrusterModel]:
    """One thruster plugin as a :class:`ThrusterSpec` and its UUV model (module docstring).

    Args:
        plugin: The ``<plugin>`` element
            (:func:`~uvms_pin.readers._actuator_xml.is_uuv_thruster_plugin`).
        label: File name, for messages.
        links: The model's links by name.
        joints: The model's joints by name.
        R_PJ: Each joint's origin rotation in its parent's frame, (3, 3), by joint name.

    Returns:
        The spec (its :attr:`~ThrusterSpec.provenance` is the model) and the model.

    Raises:
        URDFStructureError: naming the file, the plugin, the element and the value:
            an unknown, repeated or missing element, a value that is not a number,
            an unknown link or joint, a rotor joint that is not rotational or does not
            move the thruster link, an unknown dynamics or conversion type.
    """
    ctx = ActuatorContext.of(plugin, label)
    found = ctx.children(plugin, THRUSTER_CHILDREN)
    link = ctx.text(ctx.required(found, "linkName", "it names the link "
                                                      "the thrust pushes (TP:84-87)"))
    thruster_id = ctx.integer(
        ctx.required(found, "thrusterID", "UUV Simulator asserts it (TP:90-91)"))
    dynamics = read_uuv_dynamics(
        ctx.required(found, "dynamics", "UUV Simulator asserts it (TP:94-97)"),
        ctx.inside("<dynamics>"))
    conversion = _conversion(
        ctx.required(found, "conversion", "UUV Simulator asserts it (TP:100-103)"),
        ctx.inside("<conversion>"))
    joint = _rotor_joint(found, ctx, link, links, joints)
    notes = [f"rotor dynamics {dynamics.describe()}"]
    clamp = _limit_pair(found, ctx, "clampMin", "clampMax", notes, "ThrusterPlugin.cc:117-122")
    limits = _limit_pair(found, ctx, "thrustMin", "thrustMax", notes,
                         "ThrusterPlugin.cc:131-136")
    gain = ctx.number(found["gain"]) if "gain" in found else 1.0
    eff_t = _efficiency(found, ctx, "thrust_efficiency", notes, "ThrusterPlugin.cc:142-151")
    eff_p = _efficiency(found, ctx, "propeller_efficiency", notes,
                        "ThrusterPlugin.cc:153-163")
    model = UUVThrusterModel(ctx.where, thruster_id, link, joint.name, dynamics, conversion,
                             gain, *clamp, *limits, eff_t, eff_p, tuple(notes))
    lo, hi = model.force_limits()
    model = dataclasses.replace(model, notes=(*model.notes, _limits_note(model, lo, hi)))
    R = R_PJ[joint.name]
    point = joint.xyz + R @ links[link].com_L
    axis = R @ joint.axis
    return ThrusterSpec(link, joint.parent, tuple(point), tuple(axis), lo, hi,
                        provenance=model), model


def _limits_note(model: UUVThrusterModel, lo: float, hi: float) -> str:
    """Where the force limits come from, for reports."""
    if lo == -math.inf and hi == math.inf:
        return ("force unbounded: no input clamp and no thrust limit (UUV Simulator's "
                "-DBL_MAX..DBL_MAX, ThrusterPlugin.cc:44-47)")
    return (f"force limits [{lo:g}, {hi:g}] N: the steady-state thrust over all inputs "
            f"(input clamp [{model.clamp_min:g}, {model.clamp_max:g}], thrust limits "
            f"[{model.thrust_min:g}, {model.thrust_max:g}] N)")
