"""The compiled module ``_core``: the source tree's, or an installed uvms-pin's."""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from uvms_pin.errors import UVMSError

__all__ = ["core_module"]


def _installed_module() -> ModuleType:
    """The compiled module of an installed uvms-pin, for a source tree that has none.

    A script run from the repository after ``pip install .`` imports ``uvms_pin``
    from the source tree, which holds no compiled module: the installed
    distribution's (the first ``uvms_pin/native/_core*`` on ``sys.path``) is used.
    """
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
    from uvms_pin.native import _core as core_module
except ImportError:
    core_module = _installed_module()
