"""Reading ``.npz`` files that may be hostile: sizes first, then the arrays.

``numpy.load`` decompresses a member before anything can look at its size: a
452 KB file can ask for gigabytes. :func:`read_npz` reads the zip directory and
each member's ``.npy`` header first, and refuses the file, naming it, the member
and the problem, when

* the file is not a zip archive, or is truncated or damaged (bad CRC, bad
  deflate stream);
* a member is not a plain ``NAME.npy`` (directories, other suffixes, names
  outside ``[A-Za-z0-9_]``, duplicates), is encrypted or uses a compression other
  than stored or deflate;
* the declared sizes add up to more than :data:`uvms_pin.limits.MAX_NPZ_BYTES`,
  or a member's header asks for more bytes than the member holds;
* a member's dtype holds Python objects (pickle is never used), fields or
  sub-arrays.

Every ``.npz`` the project reads goes through this function; what the arrays
must mean (names, dtypes, shapes) is checked by the caller (e.g.
:meth:`uvms_pin.sim.Trajectory.load`).
"""

from __future__ import annotations

import math
import re
import zipfile
import zlib
from pathlib import Path

import numpy as np

from uvms_pin.errors import UVMSError
from uvms_pin.limits import MAX_NPZ_BYTES

__all__ = ["read_npz"]

_MEMBER = re.compile(r"^[A-Za-z0-9_]{1,100}\.npy$")
_READ_ERRORS = (OSError, EOFError, zlib.error, zipfile.BadZipFile, ValueError,
                NotImplementedError, RuntimeError, OverflowError)


def _header(fh, label: str, error: type[UVMSError]) -> tuple[tuple[int, ...], bool, np.dtype]:
    version = np.lib.format.read_magic(fh)
    if version == (1, 0):
        return np.lib.format.read_array_header_1_0(fh)
    if version == (2, 0):
        return np.lib.format.read_array_header_2_0(fh)
    raise error(f"{label}: .npy format version {version} is not read (1.0 or 2.0 only)")


def read_npz(path: str | Path, error: type[UVMSError], *,
             max_bytes: int | None = None) -> dict[str, np.ndarray]:
    """Every member of a ``.npz`` file, after its sizes and header are checked.

    Args:
        path: The file.
        error: The project error type raised (e.g. ``TrajectoryFileError``).
        max_bytes: Most decompressed bytes, all members together; default
            :data:`uvms_pin.limits.MAX_NPZ_BYTES` (``UVMS_MAX_NPZ_BYTES``).

    Returns:
        Member name (without ``.npy``) -> its array (owned, writable).

    Raises:
        error: naming the file, the member and the problem (module docstring).
    """
    path = Path(path)
    if not path.is_file():
        raise error(f"no file '{path}'")
    limit = MAX_NPZ_BYTES.value(max_bytes)
    try:
        archive = zipfile.ZipFile(path)
    except _READ_ERRORS as exc:
        raise error(f"'{path}' is not a .npz file: {exc}") from exc
    with archive:
        infos = archive.infolist()
        names = [info.filename for info in infos]
        for info in infos:
            label = f"'{path}', member '{info.filename}'"
            if not _MEMBER.match(info.filename):
                raise error(f"{label}: not an array name (NAME.npy, NAME of letters, digits "
                            "and '_')")
            if names.count(info.filename) > 1:
                raise error(f"{label}: appears more than once")
            if info.flag_bits & 0x1:
                raise error(f"{label}: encrypted members are not read")
            if info.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
                raise error(f"{label}: compression method {info.compress_type} is not read "
                            "(stored or deflate only)")
        total = sum(info.file_size for info in infos)
        MAX_NPZ_BYTES.check(total, error, f"'{path}': its members decompress to ", max_bytes)
        arrays: dict[str, np.ndarray] = {}
        budget = limit
        for info in infos:
            label = f"'{path}', member '{info.filename}'"
            try:
                with archive.open(info) as fh:
                    shape, fortran, dtype = _header(fh, label, error)
                    if dtype.hasobject or dtype.fields is not None or dtype.subdtype is not None:
                        raise error(f"{label}: dtype {dtype} is not a plain number or text "
                                    "type (objects and pickles are never read)")
                    if any(n < 0 for n in shape):
                        raise error(f"{label}: negative shape {shape}")
                    nbytes = math.prod(shape) * dtype.itemsize
                    if nbytes > min(budget, info.file_size):
                        raise error(f"{label}: its header asks for {nbytes:,} bytes (shape "
                                    f"{shape}, {dtype}) but the member holds {info.file_size:,}"
                                    f" and {budget:,} remain of the limit on "
                                    f"{MAX_NPZ_BYTES.what} ({MAX_NPZ_BYTES.env})")
                    budget -= nbytes
                    data = fh.read(nbytes)
                    if len(data) != nbytes:
                        raise error(f"{label}: truncated ({len(data):,} of {nbytes:,} bytes)")
                    if fh.read(1):
                        raise error(f"{label}: bytes after the array")
                if dtype.itemsize == 0:
                    raise error(f"{label}: dtype {dtype} has no size")
                order = "F" if fortran else "C"
                array = np.frombuffer(data, dtype=dtype).reshape(shape, order=order)
            except UVMSError:
                raise
            except _READ_ERRORS as exc:
                raise error(f"{label}: cannot be read: {exc}") from exc
            arrays[info.filename[:-len(".npy")]] = np.array(array, order="C")
    return arrays
