"""Build the compiled rigid-body core (``uvms_pin/native/core.cpp``).

Everything else about the package is in ``pyproject.toml``. The core uses
Pinocchio header-only: the headers come from the ``libpinocchio`` wheel (and Eigen
from ``cmeel-eigen``, Boost from ``cmeel-boost``), which pip installs into the
build environment (``[build-system] requires``); they live under
``<site-packages>/cmeel.prefix/include``. Set ``UVMS_PIN_INCLUDE`` (a
``os.pathsep``-separated list) to build against other Pinocchio/Eigen headers.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from setuptools import Extension, setup


def _include_dirs() -> list[str]:
    extra = [p for p in os.environ.get("UVMS_PIN_INCLUDE", "").split(os.pathsep) if p]
    found: list[str] = []
    for entry in sys.path:
        prefix = Path(entry) / "cmeel.prefix" / "include"
        if (prefix / "pinocchio" / "config.hpp").is_file() and not found:
            found.append(str(prefix))
        if (prefix / "eigen3" / "Eigen").is_dir():
            found.append(str(prefix / "eigen3"))
    dirs = extra + found
    if not any((Path(d) / "pinocchio" / "config.hpp").is_file() for d in dirs):
        raise SystemExit("uvms-pin build: Pinocchio headers not found (the build needs the "
                         "libpinocchio wheel, or UVMS_PIN_INCLUDE)")
    if not any((Path(d) / "Eigen").is_dir() for d in dirs):
        raise SystemExit("uvms-pin build: Eigen headers not found (the build needs the "
                         "cmeel-eigen wheel, or UVMS_PIN_INCLUDE)")
    return dirs


core = Extension(
    "uvms_pin.native._core",
    sources=["uvms_pin/native/core.cpp"],
    include_dirs=_include_dirs(),
    language="c++",
    # Pinocchio's own compile definitions (its CMake target), optimized, no debug info
    define_macros=[
        ("NDEBUG", None),
        ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
        ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
        ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
        ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
    ],
    extra_compile_args=["-std=c++17", "-O3", "-g0", "-w"],
)

setup(ext_modules=[core])
