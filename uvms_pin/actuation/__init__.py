"""Hydraulic actuation of the five-function arm: from joint torques to cylinder forces.

Each joint of the dynamics model is driven by a hydraulic cylinder through a
mechanism (a :class:`JointDrive`) that maps the joint angle to the cylinder's
stroke and, by virtual work, the joint torque to the cylinder's force
(``F = tau / (ds/dtheta)``):

* :class:`PivotCylinderDrive`: a cylinder between two pivots (law of cosines),
  shoulder and elbow;
* :class:`RackPinionDrive`: a cylinder-driven rack on a pinion, the upper-arm
  lift's 190 deg;
* :class:`GrooveCamDrive`: cylinder-1 and the wrist's helical groove cam (Fig. 40.2);
* :class:`ClawDrive`: cylinder-2, push rod and link opening the claw.

:data:`PAPER_ACTUATION` holds the chosen geometry (docs/actuation.md);
:func:`requirements_from_trajectory` and :func:`static_payload_torques` with
:func:`requirements_for_static_load` give forces, strokes, rates, pressures and
hydraulic power; ``uvms actuation`` (:mod:`uvms_pin.cli.actuation`) reports them.
"""

from uvms_pin.actuation.claw import ClawDrive
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.design_arm import design_arm_preset
from uvms_pin.actuation.drive import ANGLE_TOLERANCE, JointDrive
from uvms_pin.actuation.errors import ActuationError
from uvms_pin.actuation.groove_cam import GrooveCamDrive, helical_groove_efficiency, lead_for_range
from uvms_pin.actuation.payload import (
    PayloadSpec,
    StaticLoad,
    full_reach_configuration,
    static_payload_torques,
)
from uvms_pin.actuation.pivot import PivotCylinderDrive
from uvms_pin.actuation.preset import PAPER_ACTUATION, SUPPLY_PRESSURE, ActuationPreset
from uvms_pin.actuation.rack import RackPinionDrive
from uvms_pin.actuation.requirements import (
    ActuationRequirements,
    CylinderHistory,
    cylinder_history,
    requirements_for_static_load,
    requirements_from_trajectory,
)

__all__ = [
    "ANGLE_TOLERANCE",
    "ActuationError",
    "ActuationPreset",
    "ActuationRequirements",
    "ClawDrive",
    "CylinderHistory",
    "GrooveCamDrive",
    "HydraulicCylinder",
    "JointDrive",
    "PAPER_ACTUATION",
    "PayloadSpec",
    "PivotCylinderDrive",
    "RackPinionDrive",
    "SUPPLY_PRESSURE",
    "StaticLoad",
    "cylinder_history",
    "design_arm_preset",
    "full_reach_configuration",
    "helical_groove_efficiency",
    "lead_for_range",
    "requirements_for_static_load",
    "requirements_from_trajectory",
    "static_payload_torques",
]
