"""The ``uuv-urdf`` target: the text, its read-back check and its report document."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from uvms_pin.export.fit import FitRange
from uvms_pin.export.plan import plan_bodies
from uvms_pin.export.reference import read_back, reference_entry
from uvms_pin.export.report import body_entries, fit_range_entry
from uvms_pin.export.uuv_urdf import uuv_urdf_text
from uvms_pin.readers.write_back import meshes_for
from uvms_pin.system import UVMS

__all__ = ["export_uuv_urdf"]

WHERE = {"volume": "<link><volume>", "center_of_buoyancy": "<link><center_of_buoyancy>",
         "added_mass": "<hydrodynamic_model><added_mass> = T M_A T (FRD)",
         "linear_damping": "<linear_damping> = -T (D_L + diag(d)) T (FRD, Fossen sign)",
         "quadratic_damping": "<quadratic_damping> = -(q + q_fit) (Fossen sign)",
         "forward_speed": "<linear_damping_forward_speed> = -T D_LFS T (when non-zero)"}

LOST = [
    "the current (UUV Simulator reads the flow from a ROS topic): not written",
    "gravity g: Gazebo's world gravity, not the model's",
    "drag couplings a diagonal cannot hold (per body, 'couplings dropped' above)",
    "UUV Simulator applies the block's force at the link's centre of mass "
    "(AddRelativeForce), this project at the link origin: the moment differs by r_G x f",
    "thrusters: the rotor dynamics (ZeroOrder: the steady state, as here); the force is "
    "applied at the rotor's centre of mass, the thrust point",
]


def export_uuv_urdf(uvms: UVMS, path: Path, fit_range: FitRange, header: str
                    ) -> tuple[str, dict[str, Any]]:
    """The URDF text for ``path`` and the report document (without file and model)."""
    bodies = plan_bodies(uvms, fit_range)
    text = uuv_urdf_text(uvms, bodies, header)
    source = uvms.description.source.path
    text = meshes_for(text, source.resolve().parent if source else None, path.parent)
    reference = reference_entry(uvms, read_back(uvms, text, path), bodies)
    doc = {"target": "uuv-urdf", "fit_range": fit_range_entry(fit_range),
           "bodies": body_entries(bodies, WHERE),
           "model_terms": {"fluid density [kg/m^3]": f"{uvms.fluid.rho:g} -> <fluid_density>",
                           "rigid inertials": "<inertial> of each link (lumped masses merged)",
                           "links, joints, visuals, collisions, meshes": "kept from the source"},
           "lost": LOST, "reference_motion": reference}
    return text, doc
