"""The error of an export that cannot be made (:mod:`uvms_pin.export`)."""

from __future__ import annotations

from uvms_pin.errors import UVMSError

__all__ = ["ExportModelError"]


class ExportModelError(UVMSError, ValueError):
    """A model cannot be exported as asked; nothing is written.

    An unknown target, a term no target can hold, an output path that exists (without
    ``force``).
    """
