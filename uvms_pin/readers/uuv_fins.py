"""UUV Simulator's fin plugin block, read: a fin's lift and drag model and its joint.

A URDF written for UUV Simulator declares each fin as

.. code-block:: xml

    <gazebo>
      <plugin name="lauv_fin0_model" filename="libuuv_fin_ros_plugin.so">
        <dynamics><type>FirstOrder</type><timeConstant>0.2</timeConstant></dynamics>
        <liftdrag><type>Quadratic</type><lift_constant>9.8688</lift_constant>
          <drag_constant>6.513408</drag_constant></liftdrag>
        <current_velocity_topic>current_velocity</current_velocity_topic>
        <fin_id>0</fin_id> <link_name>lauv/fin0</link_name> <joint_name>lauv/fin0_joint</joint_name>
      </plugin>
    </gazebo>

Every child is read (``FinPlugin::Load``, ``uuv_gazebo_plugins/src/FinPlugin.cc``:48-129
at commit bfb40cb1, ``FP`` below; the ROS plugin adds ``wrench_topic``,
``FinROSPlugin.cc``:119-120): ``fin_id`` (>= 0), ``link_name``, ``joint_name``,
``dynamics``, ``liftdrag``, ``current_velocity_topic`` (required, FP:59-108),
``input_topic``, ``output_topic``, ``wrench_topic`` (optional; topics have no effect
here, and FP:70-71 declares a new local ``inputTopic``, so UUV Simulator never uses
``input_topic``); any other child is refused by name. The lift and drag models
(``LiftDragModel.cc``, ``LD``):

* ``Quadratic`` (``lift_constant``, ``drag_constant``; LD:86-107);
* ``TwoLines`` (``area``, ``fluid_density``, ``a0``, ``alpha_stall``, ``cla``,
  ``cla_stall``, ``cda``, ``cda_stall``; all required, LD:172-194). Its
  ``fluid_density`` is the fin's own coefficient, not the vehicle's fluid: it never
  changes the fluid of the model (``uvms info`` reports when the two differ). An empty
  coefficient element (ECA A9's ``<cda_stall />``) reads as 0, as sdformat's
  ``Get<double>`` leaves an unconvertible value at ``double()``; the note says so.

How this project uses a fin (:mod:`uvms_pin.dynamics.fins`): the plugin drives the fin
joint's position (``SetPosition``, FP:183), so the joint is locked at 0 in the rigid
model (the fin link, 0.1 g in the fleet's files, is lumped into its parent) and the
fin angle is an input, clipped into the joint's limits as FP:143-152 clip the command;
the fin dynamics (a ``FirstOrder`` time constant) is not simulated: the angle is its
steady state (:mod:`uvms_pin.readers.uuv_dynamics`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.readers._actuator_xml import TURNING_JOINT_TYPES, ActuatorContext
from uvms_pin.readers.uuv_dynamics import UUVDynamics, read_uuv_dynamics

if TYPE_CHECKING:
    from uvms_pin.readers.description import JointSpec, LinkSpec

__all__ = ["FIN_CHILDREN", "LIFT_DRAG_PARAMETERS", "FinSpec", "QuadraticLiftDrag",
           "TwoLinesLiftDrag", "read_uuv_fin"]

FloatArray = NDArray[np.float64]

FIN_CHILDREN = ("fin_id", "input_topic", "output_topic", "link_name", "joint_name",
                "dynamics", "liftdrag", "current_velocity_topic", "wrench_topic")
"""Every element the fin plugins read (FP:59-108, FinROSPlugin.cc:119-120)."""

_TOPICS = ("current_velocity_topic", "input_topic", "output_topic", "wrench_topic")

LIFT_DRAG_PARAMETERS: dict[str, tuple[str, ...]] = {
    "Quadratic": ("lift_constant", "drag_constant"),
    "TwoLines": ("area", "fluid_density", "a0", "alpha_stall", "cla", "cla_stall", "cda",
                 "cda_stall"),
}
"""The ``<type>`` of a ``<liftdrag>`` element -> the elements it reads (LD)."""



@dataclass(frozen=True)
class QuadraticLiftDrag:
    """UUV's quadratic (Hugin) model, Engelhardtsen 2007 p. 18 (LiftDragModel.hh:98-99).

    Attributes:
        lift_constant: Lift ``C_L alpha u^2`` coefficient [N s^2 / (m^2 rad)].
        drag_constant: Drag ``C_D alpha^2 u^2`` coefficient [N s^2 / (m^2 rad^2)].
    """

    lift_constant: float
    drag_constant: float


@dataclass(frozen=True)
class TwoLinesLiftDrag:
    """UUV's two-line model, after Gazebo's LiftDragPlugin (LD:197-267).

    Attributes:
        area: Fin area [m^2].
        fluid_density: The fin's own density [kg/m^3] (not the vehicle's fluid).
        a0: Zero-lift angle of attack [rad].
        alpha_stall: Stall angle [rad].
        cla: Lift slope before stall [1/rad].
        cla_stall: Lift slope after stall [1/rad].
        cda: Drag slope before stall [1/rad].
        cda_stall: Drag slope after stall [1/rad].
    """

    area: float
    fluid_density: float
    a0: float
    alpha_stall: float
    cla: float
    cla_stall: float
    cda: float
    cda_stall: float


LiftDragModel = QuadraticLiftDrag | TwoLinesLiftDrag
"""One ``<liftdrag>``: the fin force from its in-plane velocity."""


@dataclass(frozen=True)
class FinSpec:
    """One fin plugin, as read (module docstring).

    Attributes:
        name: The fin's name: its link name.
        fin_id: ``<fin_id>`` (UUV's topics ``/<model>/fins/<id>/``).
        link: ``<link_name>``, the fin link.
        joint: ``<joint_name>``, the fin joint (locked at 0; the angle is an input).
        parent: The joint's parent link, which the fin link is lumped into.
        lift_drag: The lift and drag model.
        dynamics: The fin angle's dynamics (not simulated: the steady state is used).
        axis_L: The joint axis in the fin link's frame, (3,), unit.
        com_L: The fin link's center of mass in its frame [m], (3,): where the force acts.
        lower: Lower fin angle [rad] (the joint's limit; -inf for a continuous joint).
        upper: Upper fin angle [rad].
        topics: The topic elements read, ``(tag, text)``; they have no effect here.
        plugin: The ``<plugin ...>`` label.
        notes: What was read and how it is used, for reports.
    """

    name: str
    fin_id: int
    link: str
    joint: str
    parent: str
    lift_drag: LiftDragModel
    dynamics: UUVDynamics
    axis_L: tuple[float, float, float]
    com_L: tuple[float, float, float]
    lower: float
    upper: float
    topics: tuple[tuple[str, str], ...]
    plugin: str
    notes: tuple[str, ...] = ()

    def angle(self, command: ArrayLike) -> FloatArray:
        """Steady-state fin angle [rad] of commands.

        The command clipped into the joint limits (FP:143-152), then the dynamics'
        steady state (FP:155-156).
        """
        clipped = np.clip(np.asarray(command, dtype=np.float64), self.lower, self.upper)
        return self.dynamics.steady_state(clipped)


def _lift_drag(elem: ET.Element, ctx: ActuatorContext, notes: list[str]) -> LiftDragModel:
    """A ``<liftdrag>`` (``LiftDragFactory::CreateLiftDrag``, LD:37-56)."""
    kind, found = ctx.typed(elem, LIFT_DRAG_PARAMETERS, "model", "LiftDragModel.cc:37-56",
                            "LiftDragModel.cc")
    names = LIFT_DRAG_PARAMETERS[kind]
    values = []
    for name in names:
        child = found[name]
        if not (child.text or "").strip():
            notes.append(f"<liftdrag><{name}> is empty: read as 0, as sdformat's Get<double> "
                         "leaves an unconvertible value at double() = 0")
            values.append(0.0)
        else:
            values.append(ctx.number(child))
    if kind == "Quadratic":
        return QuadraticLiftDrag(*values)
    model = TwoLinesLiftDrag(*values)
    for name in ("area", "fluid_density"):
        if not getattr(model, name) > 0.0:
            raise ctx.error(f"TwoLines {name} must be > 0, got {getattr(model, name):g}")
    if model.alpha_stall < 0.0:
        raise ctx.error(f"TwoLines alpha_stall must be >= 0, got {model.alpha_stall:g} rad")
    return model


def _fin_joint(found: dict[str, ET.Element], ctx: ActuatorContext, link: str,
               links: Mapping[str, LinkSpec], joints: Mapping[str, JointSpec]) -> JointSpec:
    """The fin joint, checked against the fin link."""
    return ctx.driven_joint(found, ("link_name", "joint_name"), link,
                            "UUV Simulator asserts it (FP:85-88)", (links, joints),
                            TURNING_JOINT_TYPES, "fin")


def read_uuv_fin(plugin: ET.Element, label: str, links: Mapping[str, LinkSpec],
                 joints: Mapping[str, JointSpec]) -> FinSpec:
    """One fin plugin as a :class:`FinSpec` (module docstring).

    Args:
        plugin: The ``<plugin>`` element
            (:func:`~uvms_pin.readers._actuator_xml.is_uuv_fin_plugin`).
        label: File name, for messages.
        links: The model's links by name.
        joints: The model's joints by name.

    Raises:
        URDFStructureError: naming the file, the plugin, the element and the value:
            an unknown, repeated or missing element, a value that is not a number, a
            negative ``fin_id``, an unknown link or joint, a fin joint that is not
            rotational or does not move the fin link, an unknown dynamics or lift and
            drag type, a non-positive TwoLines area or density.
    """
    ctx = ActuatorContext.of(plugin, label)
    found = ctx.children(plugin, FIN_CHILDREN)
    fin_id = ctx.integer(
        ctx.required(found, "fin_id", "UUV Simulator asserts it (FP:59-61)"))
    if fin_id < 0:
        raise ctx.error(f"<fin_id> must be >= 0, got {fin_id} (FP:61)")
    link = ctx.text(
        ctx.required(found, "link_name", "UUV Simulator asserts it (FP:80-83)"))
    joint = _fin_joint(found, ctx, link, links, joints)
    dynamics = read_uuv_dynamics(
        ctx.required(found, "dynamics", "UUV Simulator asserts it (FP:91-93)"),
        ctx.inside("<dynamics>"))
    notes = [f"fin dynamics {dynamics.describe()}"]
    lift_drag = _lift_drag(
        ctx.required(found, "liftdrag", "UUV Simulator asserts it (FP:96-99)"),
        ctx.inside("<liftdrag>"), notes)
    ctx.required(found, "current_velocity_topic", "UUV Simulator asserts it (FP:102-108)")
    topics = tuple((tag, ctx.text(found[tag])) for tag in _TOPICS
                   if tag in found)
    notes.append("topics read, no effect here: " + ", ".join(f"{t} {v!r}" for t, v in topics)
                 + "; the fin sees the model's current (Fluid.current)")
    if links[link].collisions:
        notes.append(f"link '{link}' has collision geometry: its strip drag and added mass "
                     "act too, on top of the fin's lift and drag")
    return FinSpec(link, fin_id, link, joint.name, joint.parent, lift_drag, dynamics,
                   tuple(float(x) for x in joint.axis), tuple(float(x) for x in
                                                              links[link].com_L),
                   joint.lower, joint.upper, topics, ctx.where, tuple(notes))
