"""Reading URDF files safely and validating them (no Pinocchio here)."""

from uvms_pin.readers.description import (
    SUPPORTED_JOINT_TYPES,
    CollisionSpec,
    JointSpec,
    LinkSpec,
    URDFDescription,
    parse_description,
    rpy_to_matrix,
)
from uvms_pin.readers.hydro_element import parse_hydro_override
from uvms_pin.readers.hydro_sources import (
    FileFluid,
    HydroParameters,
    LinkHydroParameters,
    read_hydro_parameters,
)
from uvms_pin.readers.locking import DEFAULT_LOCKED_JOINTS, resolve_locked_joints
from uvms_pin.readers.meshes import (
    MESH_VOLUME_METHODS,
    installed_package_roots,
    load_collision_mesh,
    load_mesh_shape,
    mesh_roots,
    resolve_mesh_path,
)
from uvms_pin.readers.numbers import (
    NumberSyntaxError,
    parse_double,
    parse_number_list,
    parse_vector,
)
from uvms_pin.readers.safe_xml import URDFSource, bundled_urdf_path, parse_urdf_text, read_urdf

__all__ = [
    "DEFAULT_LOCKED_JOINTS",
    "MESH_VOLUME_METHODS",
    "SUPPORTED_JOINT_TYPES",
    "CollisionSpec",
    "FileFluid",
    "HydroParameters",
    "LinkHydroParameters",
    "JointSpec",
    "LinkSpec",
    "installed_package_roots",
    "load_collision_mesh",
    "load_mesh_shape",
    "mesh_roots",
    "NumberSyntaxError",
    "URDFDescription",
    "URDFSource",
    "bundled_urdf_path",
    "parse_description",
    "parse_double",
    "parse_hydro_override",
    "parse_number_list",
    "parse_urdf_text",
    "read_hydro_parameters",
    "parse_vector",
    "read_urdf",
    "resolve_locked_joints",
    "resolve_mesh_path",
    "rpy_to_matrix",
]
