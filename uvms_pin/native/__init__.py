"""The compiled rigid-body core: Pinocchio's algorithms behind a C interface.

``core.cpp`` (built by ``setup.py`` into the extension ``uvms_pin.native._core``)
holds, per :class:`NativeCore`, a ``pinocchio::Model`` rebuilt from the arrays of
the Python model (joint types, axes, joint placements, lumped inertias, armature)
and its ``pinocchio::Data``, and exposes ``crba`` + ``nonLinearEffects``, the
Jacobians + ``rnea``, the sparse Cholesky solve, ``integrate`` and the SE(3)
tangent map as C functions writing into caller-owned arrays. The core's gravity
is zero: the hydrodynamic kernel applies gravity per body with buoyancy (eq.
40.9), as the numpy reference path does, so that a state at rest gives exactly
zero bias accelerations.

They are called from numba-compiled code (:mod:`uvms_pin.dynamics.compiled`) as
external functions resolved by symbol name, so the hot paths (a dynamics call, a
batch, an RK4 run) run without Python between Pinocchio and the hydrodynamic
kernel, and numba can cache them on disk. Importing this module makes the
library's symbols visible to numba (``llvmlite.binding.load_library_permanently``).

The rebuilt model is checked against the Python one when a core is made (sizes
here; the mass matrix and bias at a sample state in
:class:`uvms_pin.dynamics.fast.FastDynamics`), so that a difference in how the
two were built cannot go unnoticed.
"""

from __future__ import annotations

import ctypes
import importlib.machinery
import sys
import weakref
from pathlib import Path

import llvmlite.binding as llvm
import numpy as np
import pinocchio as pin

from uvms_pin.errors import URDFStructureError, UVMSError

__all__ = ["ABI_VERSION", "JOINT_CODES", "NativeCore", "library_path"]

ABI_VERSION = 1
"""Version of the C interface of ``core.cpp`` this module is written for."""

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
"""Pinocchio joint types the core supports, with their codes in ``core.cpp``."""


def library_path() -> Path:
    """The compiled core's shared library.

    Next to this file (an installed package, or a source tree built in place with
    ``pip install -e .``); for a source tree imported as such (a script run from
    the repository after ``pip install .``), the installed distribution's library.
    """
    here = Path(__file__).resolve().parent
    folders = [here] + [Path(entry or ".") / "uvms_pin" / "native" for entry in sys.path]
    for folder in folders:
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            if (folder / f"_core{suffix}").is_file():
                return (folder / f"_core{suffix}").resolve()
    raise UVMSError(
        f"uvms-pin's compiled core (uvms_pin/native/_core*.so) is missing in {here} and no "
        "installed uvms-pin has one: install the package with `pip install .` (or "
        "`pip install -e .` to work on it), which builds it with setup.py"
    )


_PATH = library_path()
_LIB = ctypes.CDLL(str(_PATH))
_LIB.uvms_core_abi.restype = ctypes.c_int
if _LIB.uvms_core_abi() != ABI_VERSION:  # pragma: no cover - a stale build
    raise UVMSError(
        f"the compiled core {_PATH} has interface version {_LIB.uvms_core_abi()}, this "
        f"uvms_pin expects {ABI_VERSION}: reinstall the package (`pip install .`)"
    )
llvm.load_library_permanently(str(_PATH))
_P = ctypes.c_void_p
_LIB.uvms_core_new.restype = _P
_LIB.uvms_core_new.argtypes = [ctypes.c_int, _P, _P, _P, _P, _P, _P, _P]
_LIB.uvms_core_free.restype = None
_LIB.uvms_core_free.argtypes = [_P]
for _name in ("uvms_core_nq", "uvms_core_nv", "uvms_core_njoints"):
    getattr(_LIB, _name).restype = ctypes.c_int
    getattr(_LIB, _name).argtypes = [_P]


def _model_arrays(model: pin.Model) -> tuple[np.ndarray, ...]:
    """(parents, codes, axes, placements, inertias, armature, gravity) of ``model``.

    The gravity is zero: the kernel applies gravity per body (eq. 40.9).
    """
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
    return parents, codes, axes, placements, inertias, armature, np.zeros(3)


_LAYOUT = (  # (dtype, rows per joint or per speed, columns) of each _model_arrays array
    (np.int32, "njoints", 1), (np.int32, "njoints", 1), (np.float64, "njoints", 3),
    (np.float64, "njoints", 12), (np.float64, "njoints", 10), (np.float64, "nv", 1),
    (np.float64, None, 3),
)


def _check_layout(arrays: tuple[np.ndarray, ...], njoints: int, nv: int) -> None:
    """Raise ``UVMSError("internal: ...")`` unless each array is what ``core.cpp`` reads.

    ``uvms_core_new`` reads the arrays through their data pointers: each must be
    C-contiguous (and aligned) of the dtype and size in :data:`_LAYOUT`.
    """
    sizes = {"njoints": njoints, "nv": nv, None: 1}
    for k, (arr, (dtype, rows, cols)) in enumerate(zip(arrays, _LAYOUT, strict=True)):
        if (arr.dtype != np.dtype(dtype) or not arr.flags.c_contiguous
                or not arr.flags.aligned or arr.size != sizes[rows] * cols):
            raise UVMSError(f"internal: model array {k} for the compiled core has dtype "
                            f"{arr.dtype}, shape {arr.shape}, strides {arr.strides}; "
                            f"core.cpp reads {sizes[rows] * cols} contiguous {np.dtype(dtype)}")


class NativeCore:
    """One ``pinocchio::Model`` + ``Data`` in the compiled core.

    Attributes:
        handle: The core's address, passed to the compiled functions.
        nq: Configuration size.
        nv: Velocity size.
        njoints: Joints including the universe (rows of the per-joint outputs).
    """

    def __init__(self, model: pin.Model):
        arrays = _model_arrays(model)
        _check_layout(arrays, model.njoints, model.nv)
        handle = _LIB.uvms_core_new(model.njoints, *(a.ctypes.data for a in arrays))
        if not handle:
            raise UVMSError("the compiled core refused the model (joint parents out of order)")
        self.handle: int = int(handle)
        self._finalizer = weakref.finalize(self, _LIB.uvms_core_free, self.handle)
        self.nq = int(_LIB.uvms_core_nq(self.handle))
        self.nv = int(_LIB.uvms_core_nv(self.handle))
        self.njoints = int(_LIB.uvms_core_njoints(self.handle))
        if (self.nq, self.nv, self.njoints) != (model.nq, model.nv, model.njoints):
            raise UVMSError(
                f"the compiled core rebuilt a model with nq, nv, njoints = {self.nq}, "
                f"{self.nv}, {self.njoints}; Pinocchio's has {model.nq}, {model.nv}, "
                f"{model.njoints}")
