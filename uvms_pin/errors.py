"""Exception hierarchy of uvms-pin.

Every error the library raises on bad input is a :class:`UVMSError`; each also
derives from :class:`ValueError` (or :class:`FileNotFoundError` /
:class:`OSError` where that is what went wrong) so that generic handlers keep
working. Messages name the file, the link or joint, and the offending value.

The pure-physics package :mod:`hydrodynamics` has its own root,
:class:`hydrodynamics.HydrodynamicsError` (also a :class:`ValueError`); errors it
raises while a URDF is being loaded are re-raised here as :class:`HydroModelError`
naming the link.
"""

from __future__ import annotations

__all__ = [
    "UVMSError",
    "URDFError",
    "URDFFileNotFoundError",
    "UnsafeXMLError",
    "URDFStructureError",
    "HydroModelError",
    "WriteBackError",
    "StateError",
    "ModelMismatchError",
    "SimulationError",
    "SimulationArgumentError",
    "ExportError",
    "UVMSWarning",
    "HydroModelWarning",
]


class UVMSError(Exception):
    """Root of every error raised by uvms-pin."""


class URDFError(UVMSError, ValueError):
    """A URDF file cannot be turned into a model.

    Attributes:
        path: File the error is about, or None for an in-memory string.
        element: Name of the link or joint concerned, or None.
    """

    def __init__(self, message: str, *, path: str | None = None, element: str | None = None):
        self.path = path
        self.element = element
        where = []
        if path is not None:
            where.append(f"file '{path}'")
        if element is not None:
            where.append(element)
        prefix = (", ".join(where) + ": ") if where else ""
        super().__init__(prefix + message)


class URDFFileNotFoundError(URDFError, FileNotFoundError):
    """The URDF path does not exist or is not a file."""


class UnsafeXMLError(URDFError):
    """The XML declares entities or external references, which are refused."""


class URDFStructureError(URDFError):
    """The URDF is well-formed XML but not a model we accept (bad joint, dimension...)."""


class HydroModelError(URDFError):
    """A link's hydrodynamic description is missing or invalid."""


class WriteBackError(URDFError):
    """Values cannot be written back into a URDF (:mod:`uvms_pin.readers.write_back`).

    An unknown link or quantity, a value of the wrong shape or not finite, or a value
    the file has no unambiguous place for (the message says why and what to do).
    """


class StateError(UVMSError, ValueError):
    """A configuration, velocity, acceleration or torque has the wrong shape or value."""


class ModelMismatchError(UVMSError, ValueError):
    """Data made for one model (e.g. a trajectory) is used with another."""


class SimulationError(UVMSError, RuntimeError):
    """A simulation diverged or produced non-finite values.

    Attributes:
        time: Simulated time [s] at which the failure was detected.
        trajectory: What was computed before the failure, or None.
    """

    def __init__(self, message: str, *, time: float | None = None, trajectory: object = None):
        self.time = time
        self.trajectory = trajectory
        super().__init__(message)


class SimulationArgumentError(SimulationError, ValueError):
    """A simulation's argument is invalid (a step, a duration, a mode name...).

    A :class:`ValueError` (bad input), and a :class:`SimulationError` for code that
    catches every simulation error.
    """


class ExportError(UVMSError, OSError):
    """An output file could not be written."""


class UVMSWarning(UserWarning):
    """Root of every warning issued by uvms-pin."""


class HydroModelWarning(UVMSWarning):
    """A link's hydrodynamic description is accepted but probably not what was meant.

    For example a link with mass that gets no buoyancy and no added mass, or a
    simulator's matrix that had to be symmetrized (the message says what was done).
    """
