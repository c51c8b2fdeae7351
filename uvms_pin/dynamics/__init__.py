"""Dynamics building blocks: options, per-body kinematics, environment wrenches."""

from uvms_pin.dynamics.options import TERMS, HydroOptions, OptionsError

__all__ = ["TERMS", "HydroOptions", "OptionsError"]
