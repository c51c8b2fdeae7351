"""The decompressed size of a compressed mesh file, counted with a cap while decompressing.

trimesh reads compressed meshes (``mesh.stl.bz2``, ``.zip``, ``.tar.gz``, ``.tar.bz2``)
and zip-based formats (``.3mf``, ``.zae``, ``.3dxml``) by decompressing them whole into
memory, so the limit on a mesh file's size (:data:`uvms_pin.limits.MAX_MESH_BYTES`),
checked on the file as stored, let 402 bytes become 1.76 GB. :func:`check_decompressed_size`
decompresses such a file as a stream, a chunk at a time, and stops as soon as the count
passes the limit; nothing is kept. Only then does trimesh read it, within the limit.

An archive inside an archive (a ``.zip`` inside a ``.tar.gz``, which trimesh would open
in turn) and zip members compressed with bzip2 or LZMA (whose decompressor Python's
zipfile cannot bound per chunk) are refused, and so is compressed COLLADA (``.zae``, a
``.dae`` inside an archive, ``.dae.gz``): the checks of its XML and its ``<unit>``
(:mod:`uvms_pin.readers.meshes`) are made on a plain ``.dae``, the only form Gazebo reads.
"""

from __future__ import annotations

import bz2
import gzip
import tarfile
import zipfile
from pathlib import Path
from typing import IO

from hydrodynamics import HydrodynamicsError
from uvms_pin.limits import MAX_MESH_BYTES

__all__ = ["ARCHIVE_KINDS", "archive_kind", "check_decompressed_size"]

ARCHIVE_KINDS = ("tar.gz", "tar.bz2", "tgz", "zip", "3mf", "zae", "3dxml", "bz2", "gz")
"""File name endings (lowercase) of the compressed forms trimesh opens."""

_CHUNK = 1 << 20
_ZIP_METHODS = (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED)


def archive_kind(name: str) -> str | None:
    """The compressed form a file name ends in (one of :data:`ARCHIVE_KINDS`), or None."""
    lower = name.lower()
    return next((kind for kind in ARCHIVE_KINDS if lower.endswith("." + kind)), None)


class _Counter:
    """Counts the decompressed bytes and refuses them beyond the limit."""

    def __init__(self, limit: int):
        self.limit = limit
        self.total = 0

    def add(self, size: int) -> None:
        self.total += size
        if self.total > self.limit:
            raise HydrodynamicsError(
                "decompressed, it holds more than it may (stopped after "
                f"{self.total:,} bytes): "
                + MAX_MESH_BYTES.exceeded(self.total, self.limit))

    def drain(self, stream: IO[bytes]) -> None:
        while chunk := stream.read(_CHUNK):
            self.add(len(chunk))


class _CountingReader:
    """A read-only stream over a decompressor that counts what passes through."""

    def __init__(self, stream: IO[bytes], counter: _Counter):
        self.stream = stream
        self.counter = counter

    def read(self, size: int = -1) -> bytes:
        data = self.stream.read(_CHUNK if size is None or size < 0 else min(size, _CHUNK))
        self.counter.add(len(data))
        return data


def _refuse_member(member: str) -> None:
    if archive_kind(member) is not None:
        raise HydrodynamicsError(f"it holds the compressed file '{member}' (an archive "
                                 "inside an archive is not read)")
    if member.lower().endswith(".dae"):
        raise HydrodynamicsError(
            f"it holds the COLLADA file '{member}': compressed COLLADA is not read (its XML "
            "and <unit> are checked on a plain .dae, as Gazebo reads it); decompress it")


def _tar(stream: IO[bytes], counter: _Counter) -> None:
    with tarfile.open(fileobj=_CountingReader(stream, counter), mode="r|") as archive:
        for member in archive:
            if member.isfile():
                _refuse_member(member.name)
                data = archive.extractfile(member)
                if data is not None:
                    while data.read(_CHUNK):
                        pass  # counted by the reader underneath


def _zip(path: Path, counter: _Counter) -> None:
    with zipfile.ZipFile(path) as archive:
        for info in archive.infolist():
            if info.is_dir():
                continue
            _refuse_member(info.filename)
            if info.compress_type not in _ZIP_METHODS:
                raise HydrodynamicsError(
                    f"its member '{info.filename}' is compressed with method "
                    f"{info.compress_type}; only stored and deflated zip members are read")
            with archive.open(info) as member:
                counter.drain(member)


def check_decompressed_size(path: Path, limit: int | None = None) -> int:
    """Refuse a compressed mesh file whose content exceeds the mesh size limit.

    Args:
        path: The mesh file (a name not ending in one of :data:`ARCHIVE_KINDS` is
            not compressed: 0 is returned at once).
        limit: Most decompressed bytes; default :data:`uvms_pin.limits.MAX_MESH_BYTES`
            (``UVMS_MAX_MESH_BYTES``).

    Returns:
        The decompressed size [bytes] (0 for a file that is not compressed).

    Raises:
        HydrodynamicsError: when the content exceeds the limit (counted while
            decompressing, stopped at the limit), the archive nests another one or
            holds COLLADA, or it cannot be decompressed.
    """
    kind = archive_kind(path.name)
    if kind is None:
        return 0
    if kind == "zae":
        _refuse_member(path.name[:-len(kind)] + "dae")
    counter = _Counter(MAX_MESH_BYTES.value(limit))
    if kind in ("bz2", "gz"):  # trimesh reads the content by the name without the ending
        _refuse_member(path.name[:-len(kind) - 1])
    try:
        if kind in ("zip", "3mf", "zae", "3dxml"):
            _zip(path, counter)
        elif kind in ("tar.gz", "tgz"):
            with gzip.open(path, "rb") as stream:
                _tar(stream, counter)
        elif kind == "tar.bz2":
            with bz2.open(path, "rb") as stream:
                _tar(stream, counter)
        else:
            with (bz2.open(path, "rb") if kind == "bz2" else gzip.open(path, "rb")) as stream:
                counter.drain(stream)
    except HydrodynamicsError:
        raise
    except (OSError, EOFError, ValueError, zipfile.BadZipFile, tarfile.TarError) as exc:
        raise HydrodynamicsError(f"it cannot be decompressed as .{kind}: "
                                 f"{type(exc).__name__}: {exc}") from exc
    return counter.total
