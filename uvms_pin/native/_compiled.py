"""The compiled modules ``_core`` and ``_crocoddyl``: the source tree's, or installed.

A source tree without them (a clone after ``pip install .``) takes the installed
distribution's.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from uvms_pin.errors import UVMSError

__all__ = ["core_module", "compiled_module"]


def _installed_module(name: str) -> ModuleType:
    """The compiled module ``name`` of an installed uvms-pin, for a source tree without it.

    A script run from the repository after ``pip install .`` imports ``uvms_pin``
    from the source tree, which holds no compiled module: the installed
    distribution's (the first ``uvms_pin/native/<name>*`` on ``sys.path``) is used.
    """
    here = Path(__file__).resolve().parent
    qualified = f"uvms_pin.native.{name}"
    for entry in sys.path:
        folder = (Path(entry or ".") / "uvms_pin" / "native").resolve()
        if folder == here:
            continue
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = folder / f"{name}{suffix}"
            if path.is_file():
                spec = importlib.util.spec_from_file_location(qualified, path)
                if spec is not None and spec.loader is not None:
                    module = importlib.util.module_from_spec(spec)
                    sys.modules[qualified] = module
                    spec.loader.exec_module(module)
                    return module
    raise UVMSError(
        f"uvms-pin's compiled module (uvms_pin/native/{name}*.so) is missing in {here} and no "
        "installed uvms-pin has one: install the package with `pip install .`, which builds "
        "it with scikit-build-core and CMake (a C++17 compiler is needed)")


def compiled_module(name: str) -> ModuleType:
    """``uvms_pin.native.<name>``: the source tree's, else the installed distribution's."""
    try:
        return importlib.import_module(f"uvms_pin.native.{name}")
    except ImportError:
        return _installed_module(name)


core_module = compiled_module("_core")
