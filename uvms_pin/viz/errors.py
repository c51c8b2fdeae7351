"""The error type of the visualization export."""

from __future__ import annotations

from uvms_pin.errors import UVMSError

__all__ = ["VisualizationError"]


class VisualizationError(UVMSError, ValueError):
    """A scene cannot be built: a bad option, a malformed ``<visual>``, a missing mesh.

    Unwritable output raises :class:`uvms_pin.errors.ExportError` and a trajectory
    that does not fit the model :class:`uvms_pin.errors.ModelMismatchError`.
    """
