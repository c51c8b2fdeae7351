"""File handling rules: atomic writing, strict JSON, where a file named in another may be read.

* Atomic writing: a reader never sees a half-written file.
* :func:`json_text`: the JSON the studies and ``uvms bench`` write is strict JSON (no
  ``NaN`` or ``Infinity``); a non-finite number is refused by its key, not written.
* :func:`resolve_inside`: a file named inside another file (a mesh in a URDF, a
  URDF named in a trajectory's metadata) is read only when its resolved real path
  (symbolic links followed) lies inside one of the folders the user gave: the
  URDF's own folder, or a package root or mesh folder passed explicitly. Every
  place in the library that opens such a file goes through this function.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, Any

from uvms_pin.errors import ExportError

__all__ = ["atomic_write_text", "atomic_write_bytes", "atomic_writer", "json_text",
           "resolve_inside", "INSIDE_RULE"]

INSIDE_RULE = ("a file named inside another file is read only from inside the URDF's own "
               "folder or a package root / mesh folder passed explicitly")
"""The rule :func:`resolve_inside` enforces, as error messages state it."""


def _non_finite(value: Any, key: str) -> tuple[str, float] | None:
    """The first key (``a.b[2]``) of ``value`` holding a non-finite float, and the float."""
    if isinstance(value, float) and not math.isfinite(value):
        return key, value
    if isinstance(value, dict):
        items = ((f"{key}.{k}" if key else str(k), v) for k, v in value.items())
    elif isinstance(value, (list, tuple)):
        items = ((f"{key}[{i}]", v) for i, v in enumerate(value))
    else:
        return None
    for sub_key, sub in items:
        found = _non_finite(sub, sub_key)
        if found is not None:
            return found
    return None


def json_text(doc: Any, *, what: str, sort_keys: bool = False) -> str:
    """``doc`` as strict JSON text (indented, one final newline).

    Args:
        doc: The document (dicts, lists, str, int, finite floats, bool, None).
        what: The file, for the message (``"summary.json"``).
        sort_keys: Sort the keys of each object.

    Raises:
        ExportError: for a NaN or infinite number, naming its key (JSON has none).
    """
    found = _non_finite(doc, "")
    if found is not None:
        raise ExportError(f"{what}: '{found[0]}' is {found[1]}, which JSON cannot hold; "
                          "not written")
    return json.dumps(doc, indent=2, sort_keys=sort_keys, allow_nan=False) + "\n"


@contextlib.contextmanager
def atomic_writer(path: Path, mode: str = "w") -> Iterator[IO]:
    """Open a temporary file beside ``path``; rename it over ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched.

    Raises:
        ExportError: when the folder does not exist or is not writable.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path()
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise ExportError(f"cannot write '{path}': {exc.strerror or exc}") from exc
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.fchmod(fd, 0o666 & ~umask)  # mkstemp creates 0600; give the usual permissions
        with os.fdopen(fd, mode) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        tmp_path.replace(path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp_path.unlink()
        if isinstance(exc, OSError):
            raise ExportError(f"cannot write '{path}': {exc.strerror or exc}") from exc
        raise


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and return ``path``."""
    with atomic_writer(path, "w") as fh:
        fh.write(text)
    return Path(path)


def atomic_write_texts(files: Sequence[tuple[Path, str]]) -> list[Path]:
    """Write several files together: every one of them, or none (the old ones kept).

    Each text goes to a temporary file beside its path first; then the paths are
    replaced one by one, an existing file moved aside until all are in place. If any
    step fails, the files replaced so far are restored, the temporary files removed,
    and nothing is changed.

    Raises:
        ExportError: a file cannot be written (a folder missing or not writable, a
            path that is a directory), naming it.
    """
    temps: list[tuple[Path, Path]] = []
    moved: list[tuple[Path, Path]] = []
    placed: list[Path] = []
    try:
        for path, text in files:
            path = Path(path)
            if path.is_dir():
                raise ExportError(f"cannot write '{path}': Is a directory")
            folder = path.parent if str(path.parent) else Path()
            try:
                fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
            except OSError as exc:
                raise ExportError(f"cannot write '{path}': {exc.strerror or exc}") from exc
            temps.append((Path(tmp), path))
            umask = os.umask(0)
            os.umask(umask)
            os.fchmod(fd, 0o666 & ~umask)
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
        for tmp, path in temps:
            if path.exists() or path.is_symlink():
                aside = tmp.with_name(tmp.name + ".old")
                path.replace(aside)
                moved.append((aside, path))
            tmp.replace(path)
            placed.append(path)
    except BaseException as exc:
        for path in placed:
            with contextlib.suppress(OSError):
                path.unlink()
        for aside, path in moved:
            with contextlib.suppress(OSError):
                aside.replace(path)
        for tmp, _ in temps:
            with contextlib.suppress(OSError):
                tmp.unlink()
        if isinstance(exc, OSError):
            raise ExportError(f"cannot write the files: {exc.strerror or exc}") from exc
        raise
    for aside, _ in moved:
        with contextlib.suppress(OSError):
            aside.unlink()
    return placed


def atomic_write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return ``path``."""
    with atomic_writer(path, "wb") as fh:
        fh.write(data)
    return Path(path)


def resolve_inside(path: str | Path, roots: Sequence[str | Path], *, what: str) -> Path:
    """The real path of ``path`` if it lies inside one of ``roots``; else refuse it.

    Symbolic links are followed (in ``path`` and in the roots) before the
    comparison, so a link inside a root that points outside it is refused.

    Args:
        path: The file named inside another file, absolute or relative to the
            current folder (callers join relative names to their folder first).
        roots: The folders it may be read from (the URDF's folder, package roots,
            mesh folders the user passed). Empty: nothing may be read.
        what: Where the name comes from, for the message (e.g. ``"file 'a.urdf',
            link 'base': mesh 'x.stl'"``).

    Returns:
        The resolved real path (read that one, not ``path``).

    Raises:
        ExportError: when the real path lies outside every root, naming the file as
            given, the roots and the rule; the message is the same whether the file
            exists or not and never names a symbolic link's target.
    """
    real = Path(os.path.realpath(path))
    real_roots = [Path(os.path.realpath(root)) for root in roots]
    for root in real_roots:
        if real == root or root in real.parents:
            return real
    allowed = ", ".join(f"'{root}'" for root in roots) or "none given"
    # neither where it resolves to (a symbolic link's target) nor whether it exists is
    # said: the message is the same for every path outside the roots
    raise ExportError(f"{what}: '{path}' lies outside the allowed folders ({allowed}; "
                      f"symbolic links followed); refused: {INSIDE_RULE}")
