"""Reading URDF files safely and validating them (no Pinocchio here)."""

from uvms_pin.urdf.description import (
    SUPPORTED_JOINT_TYPES,
    CollisionSpec,
    JointSpec,
    LinkSpec,
    URDFDescription,
    parse_description,
    parse_hydro_override,
    rpy_to_matrix,
)
from uvms_pin.urdf.safe_xml import URDFSource, bundled_urdf_path, parse_urdf_text, read_urdf

__all__ = [
    "SUPPORTED_JOINT_TYPES",
    "CollisionSpec",
    "JointSpec",
    "LinkSpec",
    "URDFDescription",
    "URDFSource",
    "bundled_urdf_path",
    "parse_description",
    "parse_hydro_override",
    "parse_urdf_text",
    "read_urdf",
    "rpy_to_matrix",
]
