"""The compiled core: Featherstone's recursions with the fluid inside (C++).

``uvms_pin/native/src`` holds one header-only C++ library, templated on the
scalar type, and ``bindings.cpp`` its one nanobind module, ``_core`` (built by
scikit-build-core with CMake, ``CMakeLists.txt``): the articulated-body algorithm
with articulated inertias that start from ``I_i + M_A,i`` and bias forces that
carry the hydrodynamic wrenches, Featherstone's hybrid algorithm (vehicle free,
joints prescribed), the RNEA and the CRBA with the same inertias and wrenches,
the laws of :mod:`hydrodynamics` (added mass, strips, closed-form lines, the
damping law, buoyancy, gravity, current), an RKMK4 stepper, and batches on a
C++ thread pool. Pinocchio supplies the joint models, the spatial algebra and
``integrate``; its own ``aba``/``rnea``/``crba`` are the reference the core is
checked against (``tests/native/test_core.py``).

The interface is defined once, in C++: the codes (``src/codes.hpp``) are bound as
the enums :class:`Status`, :class:`JointType`, :class:`LimitMode`, :class:`Term`
and imported here; the packed layout (``src/layout.hpp``) is exported as
``_core.LAYOUT``, from which :mod:`uvms_pin.native.packing` writes the arrays by
field name. :func:`NativeCore` builds one ``Core`` from a Pinocchio model (its
joints, placements, lumped inertias and armature are rebuilt in C++; gravity is
zero: it is one of the fluid's wrenches, eq. 40.9) and the fluid's
:class:`~uvms_pin.native.packing.FluidArrays`. Its methods read their array
arguments through NumPy's C API and accept only C-contiguous, aligned
``numpy.ndarray`` of the right type and shape (each method checks the sizes at its
entry); anything else returns :data:`BAD_ARRAY`.
"""

from __future__ import annotations

import pinocchio as pin

from uvms_pin.errors import UVMSError
from uvms_pin.native._compiled import core_module as _core
from uvms_pin.native.packing import JOINT_TYPES, FluidArrays, as_arguments, pack_model

__all__ = [
    "ABI_VERSION", "JOINT_CODES", "NativeCore", "OK", "BAD_STATE", "NOT_POSITIVE_DEFINITE",
    "DIVERGED", "NOT_FINITE", "BAD_ARRAY", "JOINT_LIMIT", "STAGE_ROTATION", "LIMIT_IGNORE",
    "LIMIT_STOP", "LIMIT_ERROR", "STATUS", "JointType", "LimitMode", "Status", "Term",
    "allocate",
]

ABI_VERSION = 5
"""Version of the ``_core`` interface this module is written for."""

if _core.ABI_VERSION != ABI_VERSION:  # pragma: no cover - a stale build
    raise UVMSError(f"the compiled core has interface version {_core.ABI_VERSION}, this "
                    f"uvms_pin expects {ABI_VERSION}: reinstall the package (`pip install .`)")

Status = _core.Status
"""Status codes of the core's calls (``src/codes.hpp``, an ``IntEnum``): OK; q or v not
finite or the quaternion not unit to 1e-12 (the caller checks the state properly);
the mass matrix not positive-definite; a simulation diverged; finite inputs whose
results overflow (the caller names the input); an argument compiled code cannot
read (the caller converts it); a simulation step ended beyond a joint limit (limit
mode ERROR); a stage of the step derivatives turned the vehicle by 2 rad or more; the
constrained step's contact solver stopped above its tolerance, or its bilateral rows
have a rank-deficient Jacobian (``src/constrained_step.hpp``)."""
JointType = _core.JointType
"""Pinocchio joint types the core supports, by their ``shortname()``."""
LimitMode = _core.LimitMode
"""Joint-limit modes of the compiled stepper (``src/stepper.hpp``, ``JointLimits``)."""
Term = _core.Term
"""Rows of the per-term generalized forces: ADDED_MASS, DRAG, BUOYANCY, GRAVITY, RIGID."""

OK, BAD_STATE, NOT_POSITIVE_DEFINITE, DIVERGED = (
    Status.OK, Status.BAD_STATE, Status.NOT_POSITIVE_DEFINITE, Status.DIVERGED)
NOT_FINITE, BAD_ARRAY, JOINT_LIMIT, STAGE_ROTATION = (
    Status.NOT_FINITE, Status.BAD_ARRAY, Status.JOINT_LIMIT, Status.STAGE_ROTATION)
LIMIT_IGNORE, LIMIT_STOP, LIMIT_ERROR = LimitMode.IGNORE, LimitMode.STOP, LimitMode.ERROR

STATUS: tuple[str, ...] = tuple(s.name for s in sorted(Status, key=int))
"""The status codes' names, indexed by code (for messages)."""

JOINT_CODES = JOINT_TYPES
"""Pinocchio joint types the core supports, with their codes (``JointType``)."""

allocate = _core.allocate
"""The thrust allocation's bounded least squares (``allocation.hpp``), called by
:class:`uvms_pin.control.Allocator` with its packed arrays; see its docstring."""


def NativeCore(model: pin.Model, fluid: FluidArrays) -> _core.Core:  # noqa: N802
    """A compiled ``Core`` for ``model`` with the fluid's packed constants.

    Raises:
        URDFStructureError: for a joint type the core does not support, or a free
            flyer that is not the root.
        UVMSError: when the core refuses the arrays (an internal inconsistency).
    """
    arrays = as_arguments(pack_model(model))
    try:
        core = _core.Core(**arrays, **as_arguments(fluid))
    except (ValueError, TypeError) as exc:
        raise UVMSError(f"internal: the compiled core refused the model: {exc}") from None
    if (core.nq, core.nv, core.njoints) != (model.nq, model.nv, model.njoints):
        raise UVMSError(
            f"internal: the compiled core rebuilt a model with nq, nv, njoints = {core.nq}, "
            f"{core.nv}, {core.njoints}; Pinocchio's has {model.nq}, {model.nv}, "
            f"{model.njoints}")
    return core
