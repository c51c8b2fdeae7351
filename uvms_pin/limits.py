"""Resource limits: sizes checked before anything is allocated.

A hostile or mistaken input must not make the toolkit ask for gigabytes or run
without end: an HTML export at ``fps = 1e7``, a trajectory that spans 1e9 s, a
small ``.npz`` whose members decompress to gigabytes (a "zip bomb"). Each size
that grows with an input is compared with a :class:`Limit` *before* the memory is
allocated or the work starts, and the error names the limit and how to raise it.

Every limit has a default and an environment variable that overrides it (a
positive integer); the functions that enforce a limit also take a keyword
argument (named in :attr:`Limit.keyword`) that overrides both for one call.

=========================  ===========================  ==================  ==============
limit                      environment variable         keyword             default
=========================  ===========================  ==================  ==============
:data:`MAX_FRAMES`         ``UVMS_MAX_FRAMES``          ``max_frames``      100,000
:data:`MAX_SAMPLES`        ``UVMS_MAX_SAMPLES``         ``max_samples``     10,000,000
:data:`MAX_NPZ_BYTES`      ``UVMS_MAX_NPZ_BYTES``       ``max_bytes``       512 MiB
:data:`MAX_MESH_BYTES`     ``UVMS_MAX_MESH_BYTES``      ``max_mesh_bytes``  64 MiB
:data:`MAX_XML_DEPTH`      ``UVMS_MAX_XML_DEPTH``       ``max_xml_depth``   100
:data:`MAX_LINKS`          ``UVMS_MAX_LINKS``           ``max_links``       10,000
=========================  ===========================  ==================  ==============
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from uvms_pin.errors import UVMSError

__all__ = [
    "Limit",
    "LimitSettingError",
    "MAX_FRAMES",
    "MAX_SAMPLES",
    "MAX_NPZ_BYTES",
    "MAX_MESH_BYTES",
    "MAX_XML_DEPTH",
    "MAX_LINKS",
]


class LimitSettingError(UVMSError, ValueError):
    """A limit's environment variable or keyword argument is not a positive integer."""


@dataclass(frozen=True)
class Limit:
    """One resource limit.

    Attributes:
        what: What is counted, for messages ("frames of an HTML animation").
        unit: The unit of the count ("frames", "bytes").
        default: The limit when neither the keyword nor the variable is set [unit].
        env: Environment variable that overrides the default.
        keyword: Keyword argument of the enforcing functions that overrides both.
    """

    what: str
    unit: str
    default: int
    env: str
    keyword: str

    def value(self, override: int | None = None) -> int:
        """The limit in force [unit]: ``override``, else the variable, else the default.

        Raises:
            LimitSettingError: when the override or the variable is not a positive integer.
        """
        if override is not None:
            return self._positive(override, f"{self.keyword}=")
        text = os.environ.get(self.env)
        if text is None or not text.strip():
            return self.default
        return self._positive(text, f"the environment variable {self.env}=")

    def _positive(self, raw: object, source: str) -> int:
        try:
            number = int(str(raw).strip().replace("_", ""), 10)
        except ValueError:
            number = 0
        if isinstance(raw, bool) or number <= 0:
            raise LimitSettingError(f"{source}{raw!r}: the limit on {self.what} must be a "
                                    "positive integer")
        return number

    def exceeded(self, amount: int, limit: int) -> str:
        """The sentence that says ``amount`` is over ``limit`` and how to raise it."""
        return (f"{amount:,} {self.unit} exceed the limit of {limit:,} {self.unit} on "
                f"{self.what} (raise it with {self.keyword}=... or the environment "
                f"variable {self.env})")

    def check(self, amount: int, error: type[Exception], prefix: str = "",
              override: int | None = None) -> None:
        """Raise ``error(prefix + sentence)`` when ``amount`` exceeds the limit in force."""
        limit = self.value(override)
        if amount > limit:
            raise error(prefix + self.exceeded(amount, limit))


MAX_FRAMES = Limit("frames of an HTML animation", "frames", 100_000, "UVMS_MAX_FRAMES",
                   "max_frames")
"""Frames of one HTML export (55 minutes at 30 fps)."""

MAX_SAMPLES = Limit("samples of a simulated trajectory", "samples", 10_000_000,
                    "UVMS_MAX_SAMPLES", "max_samples")
"""Output samples of one simulation (about 11 GB of arrays for the bundled model)."""

MAX_NPZ_BYTES = Limit("the decompressed size of a .npz file", "bytes", 512 * 2**20,
                      "UVMS_MAX_NPZ_BYTES", "max_bytes")
"""Sum of the members' sizes of one ``.npz`` file, read from the zip directory and
the ``.npy`` headers before anything is decompressed."""

MAX_MESH_BYTES = Limit("the size of a mesh file", "bytes", 64 * 2**20, "UVMS_MAX_MESH_BYTES",
                       "max_mesh_bytes")
"""One mesh file embedded in an HTML export or read as a hydrodynamic shape; for a
compressed mesh (``.stl.bz2``, ``.zip``, ``.tar.gz``...) its decompressed size too,
counted while it is decompressed (:mod:`uvms_pin.readers.compressed_meshes`)."""

MAX_XML_DEPTH = Limit("the nesting depth of XML elements", "levels", 100, "UVMS_MAX_XML_DEPTH",
                      "max_xml_depth")
"""How deeply the elements of one XML document (URDF, xacro, COLLADA) nest, counted
before any parser builds a tree (:mod:`uvms_pin.readers.xml_text`); a URDF nests about
6 deep, and 200,000 levels crash the parsers' recursive code."""

MAX_LINKS = Limit("the links (or joints) of one URDF", "elements", 10_000,
                  "UVMS_MAX_LINKS", "max_links")
"""Links, and joints, of one model (each counted); 100,000 links take minutes and
gigabytes to build."""
