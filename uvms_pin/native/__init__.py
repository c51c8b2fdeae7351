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

:class:`NativeCore` builds one ``Core`` from a Pinocchio model (its joints,
placements, lumped inertias and armature are rebuilt in C++; gravity is zero: it
is one of the fluid's wrenches, eq. 40.9) and the per-joint constants of
:mod:`uvms_pin.dynamics.joint_constants`. Its methods read their arguments
through the buffer protocol and accept only C-contiguous, aligned float64
``numpy.ndarray`` of the right shape; anything else returns :data:`BAD_ARRAY`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from uvms_pin.dynamics.joint_constants import JointConstants
from uvms_pin.errors import URDFStructureError, UVMSError


def _installed_module() -> object:
    """The compiled module of an installed uvms-pin, for a source tree that has none.

    A script run from the repository after ``pip install .`` imports ``uvms_pin``
    from the source tree, which holds no compiled module: the installed
    distribution's (the first ``uvms_pin/native/_core*`` on ``sys.path``) is used.
    """
    import importlib.machinery
    import importlib.util
    import sys
    from pathlib import Path

    here = Path(__file__).resolve().parent
    for entry in sys.path:
        folder = (Path(entry or ".") / "uvms_pin" / "native").resolve()
        if folder == here:
            continue
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = folder / f"_core{suffix}"
            if path.is_file():
                spec = importlib.util.spec_from_file_location("uvms_pin.native._core", path)
                if spec is not None and spec.loader is not None:
                    module = importlib.util.module_from_spec(spec)
                    sys.modules["uvms_pin.native._core"] = module
                    spec.loader.exec_module(module)
                    return module
    raise UVMSError(
        f"uvms-pin's compiled core (uvms_pin/native/_core*.so) is missing in {here} and no "
        "installed uvms-pin has one: install the package with `pip install .`, which builds "
        "it with scikit-build-core and CMake (a C++17 compiler is needed)")


try:
    from uvms_pin.native import _core
except ImportError:
    _core = _installed_module()  # type: ignore[assignment]

__all__ = [
    "ABI_VERSION", "JOINT_CODES", "NativeCore", "OK", "BAD_STATE", "NOT_POSITIVE_DEFINITE",
    "DIVERGED", "NOT_FINITE", "BAD_ARRAY", "JOINT_LIMIT", "STAGE_ROTATION", "LIMIT_IGNORE",
    "LIMIT_STOP", "LIMIT_ERROR", "STATUS", "allocate",
]

ABI_VERSION = 3
"""Version of the ``_core`` interface this module is written for."""

(OK, BAD_STATE, NOT_POSITIVE_DEFINITE, DIVERGED, NOT_FINITE, BAD_ARRAY, JOINT_LIMIT,
 STAGE_ROTATION) = range(8)
"""Status codes of the core's calls (``recursions.hpp``, ``Status``): OK; q or v not
finite or the quaternion not unit to 1e-12 (the caller checks the state properly);
the mass matrix not positive-definite; a simulation diverged; finite inputs whose
results overflow (the caller names the input); an argument compiled code cannot
read (the caller converts it); a simulation step ended beyond a joint limit (limit
mode "error"); a stage of the step derivatives turned the vehicle by 2 rad or more."""

LIMIT_IGNORE, LIMIT_STOP, LIMIT_ERROR = 0, 1, 2
"""Joint-limit modes of the compiled stepper (``stepper.hpp``, ``JointLimits``)."""

if _core.ABI_VERSION != ABI_VERSION:  # pragma: no cover - a stale build
    raise UVMSError(f"the compiled core has interface version {_core.ABI_VERSION}, this "
                    f"uvms_pin expects {ABI_VERSION}: reinstall the package (`pip install .`)")

STATUS: tuple[str, ...] = _core.STATUS
"""The status codes' names, indexed by code (for messages)."""

allocate = _core.allocate
"""The thrust allocation's bounded least squares (``allocation.hpp``), called by
:class:`uvms_pin.control.Allocator` with its packed arrays; see its docstring."""

JOINT_CODES = {
    "JointModelFreeFlyer": 0,
    "JointModelRX": 1,
    "JointModelRY": 2,
    "JointModelRZ": 3,
    "JointModelRevoluteUnaligned": 4,
    "JointModelPX": 5,
    "JointModelPY": 6,
    "JointModelPZ": 7,
    "JointModelPrismaticUnaligned": 8,
}
"""Pinocchio joint types the core supports, with their codes in ``core.hpp``."""


def _model_arrays(model: pin.Model) -> tuple[np.ndarray, ...]:
    """(parents, codes, axes, placements, inertias, armature) of ``model``."""
    nj = model.njoints
    parents = np.array(list(model.parents), dtype=np.int32)
    codes = np.zeros(nj, dtype=np.int32)
    axes = np.zeros((nj, 3))
    placements = np.zeros((nj, 12))
    inertias = np.zeros((nj, 10))
    for j in range(1, nj):
        joint = model.joints[j]
        kind = joint.shortname()
        if kind not in JOINT_CODES:
            raise URDFStructureError(f"joint {model.names[j]!r} is a {kind}; the compiled core "
                                     f"supports {sorted(JOINT_CODES)}")
        if kind == "JointModelFreeFlyer" and j != 1:
            raise URDFStructureError(
                f"joint {model.names[j]!r}: only the root may be a free flyer")
        codes[j] = JOINT_CODES[kind]
        if kind.endswith("Unaligned"):
            axes[j] = np.asarray(joint.extract().axis).reshape(3)
        X = model.jointPlacements[j]
        placements[j, :9] = X.rotation.ravel()
        placements[j, 9:] = X.translation
        inertia = model.inertias[j]
        Ic = inertia.inertia
        inertias[j] = [inertia.mass, *inertia.lever, Ic[0, 0], Ic[0, 1], Ic[0, 2], Ic[1, 1],
                       Ic[1, 2], Ic[2, 2]]
    armature = np.array(model.armature, dtype=np.float64).reshape(model.nv)
    return parents, codes, axes, placements, inertias, armature


def NativeCore(model: pin.Model, constants: JointConstants) -> _core.Core:  # noqa: N802
    """A compiled ``Core`` for ``model`` with the fluid's ``constants``.

    Raises:
        URDFStructureError: for a joint type the core does not support, or a free
            flyer that is not the root.
        UVMSError: when the core refuses the arrays (an internal inconsistency).
    """
    parents, codes, axes, placements, inertias, armature = _model_arrays(model)
    c = constants
    try:
        core = _core.Core(
            model.njoints, parents, codes, axes, placements, inertias, armature, model.nv,
            tuple(bool(f) for f in c.flags), c.current_W, c.added_mass_J, c.has_added_mass,
            c.buoyancy, c.buoyancy_moment_J, c.weight, c.weight_moment_J, c.strip_start,
            c.strips_J, c.line_start, c.lines_J, c.damping_joint, c.damping_placement,
            c.damping_identity, c.damping_matrices)
    except (ValueError, TypeError) as exc:
        raise UVMSError(f"internal: the compiled core refused the model: {exc}") from None
    if (core.nq, core.nv, core.njoints) != (model.nq, model.nv, model.njoints):
        raise UVMSError(
            f"internal: the compiled core rebuilt a model with nq, nv, njoints = {core.nq}, "
            f"{core.nv}, {core.njoints}; Pinocchio's has {model.nq}, {model.nv}, "
            f"{model.njoints}")
    return core
