"""Build the HTML reference of the public API with pdoc: ``python -m uvms_pin.docs_api``.

The reference covers :data:`MODULES` (each module's ``__all__``), with Google docstrings,
and is written to ``docs/api/`` by default (not committed: build it). Any warning pdoc
gives (a docstring it cannot parse, an annotation it cannot resolve, ...) fails the
build, so the reference stays clean; ``tests/test_docs_api.py`` builds it into a
temporary folder. pdoc is in the ``test`` extra (``pip install -e ".[test]"``).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import warnings
from collections.abc import Sequence
from pathlib import Path

from uvms_pin.errors import UVMSError

__all__ = ["MODULES", "APIReferenceError", "build_api_reference", "main"]

#: The public modules of the reference.
MODULES: tuple[str, ...] = (
    "uvms_pin",
    "hydrodynamics",
    "uvms_pin.kane",
    "uvms_pin.sim",
    "uvms_pin.viz",
    "uvms_pin.actuation",
)


class APIReferenceError(UVMSError):
    """The API reference could not be built (pdoc missing, or pdoc warned)."""


def build_api_reference(output_dir: Path | str, modules: Sequence[str] = MODULES) -> list[Path]:
    """Write the HTML reference of ``modules`` into ``output_dir``.

    Args:
        output_dir: Folder to write into (created if missing).
        modules: Importable module names.

    Returns:
        The HTML files written, sorted.

    Raises:
        APIReferenceError: pdoc is not installed, or it gave a warning (the first is named).
    """
    try:
        import pdoc
        import pdoc.render
    except ImportError as exc:
        raise APIReferenceError(
            "the API reference needs pdoc: pip install -e '.[test]' (or pip install pdoc)"
        ) from exc
    output = Path(output_dir).resolve()
    pdoc.render.configure(docformat="google", show_source=False)
    here = Path.cwd()
    with warnings.catch_warnings(record=True) as caught, tempfile.TemporaryDirectory() as empty:
        warnings.simplefilter("always")
        # pdoc reads a module name that is also a folder of the working directory (a
        # checkout beside an installed package) as ambiguous: document the importable
        # modules from an empty folder
        os.chdir(empty)
        try:
            pdoc.pdoc(*modules, output_directory=output)
        finally:
            os.chdir(here)
    if caught:
        first = caught[0]
        raise APIReferenceError(f"pdoc warned ({len(caught)} warnings), first: "
                                f"{' '.join(str(first.message).split())}")
    return sorted(output.rglob("*.html"))


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: ``python -m uvms_pin.docs_api [-o DIR]``; returns the exit status."""
    parser = argparse.ArgumentParser(prog="python -m uvms_pin.docs_api",
                                     description="Build the HTML API reference with pdoc.")
    parser.add_argument("-o", "--output", default="docs/api",
                        help="output folder (default: docs/api)")
    args = parser.parse_args(argv)
    try:
        files = build_api_reference(args.output)
    except UVMSError as exc:
        print(f"python -m uvms_pin.docs_api: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(files)} HTML files to {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
