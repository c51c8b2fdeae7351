"""URDF to Pinocchio model and body table (imports Pinocchio)."""

from uvms_pin.model.body_table import BodyRow, BodyTable, build_body_table
from uvms_pin.model.pinocchio_model import ROOT_JOINT_NAME, PinocchioBuild, build_pinocchio_model

__all__ = [
    "ROOT_JOINT_NAME",
    "BodyRow",
    "BodyTable",
    "PinocchioBuild",
    "build_body_table",
    "build_pinocchio_model",
]
