"""The one dependency set in which Crocoddyl's compiled models work, checked at import.

Crocoddyl 3.2's wheels (libcrocoddyl) are built against libpinocchio 4.0; with pin 4.1
its compiled ``StateMultibody`` on a free-floating model crashes or returns NaN, and the
project's compiled action model (``uvms_pin.native._crocoddyl``) is built against the
same libpinocchio and libcrocoddyl. :func:`check_versions` refuses another pair with a
one-line :class:`DependencyError` naming both versions, before any compiled Crocoddyl
code runs (pyproject.toml pins the set).
"""

from __future__ import annotations

from uvms_pin.errors import UVMSError

__all__ = ["DependencyError", "REQUIRED", "check_versions", "check_build", "library_versions"]

REQUIRED = {"pin": "4.0", "crocoddyl": "3.2"}
"""The major.minor of each package that work together (pyproject.toml pins the patch)."""


class DependencyError(UVMSError, ImportError):
    """The installed pin / crocoddyl pair is not the one the compiled models work with."""


def _minor(version: str) -> str:
    return ".".join(str(version).split(".")[:2])


def check_versions(pin_version: str, crocoddyl_version: str) -> None:
    """Refuse a pin / crocoddyl pair other than :data:`REQUIRED`.

    Raises:
        DependencyError: naming the installed versions and the set to install.
    """
    found = {"pin": pin_version, "crocoddyl": crocoddyl_version}
    wrong = [f"{name} {found[name]}" for name in REQUIRED if _minor(found[name]) != REQUIRED[name]]
    if wrong:
        raise DependencyError(
            f"uvms-pin's Crocoddyl models need pin {REQUIRED['pin']}.x with crocoddyl "
            f"{REQUIRED['crocoddyl']}.x (crocoddyl's wheels are built against libpinocchio "
            f"{REQUIRED['pin']}); found {', '.join(wrong)}: pip install 'pin==4.0.0' "
            "'libpinocchio==4.0.0' 'crocoddyl==3.2.1'")


def check_build(built_pinocchio: str, built_crocoddyl: str, pin_version: str,
                crocoddyl_version: str) -> None:
    """Refuse a compiled action model built against other libraries than those installed.

    Raises:
        DependencyError: naming the versions it was built with and those installed.
    """
    if (_minor(built_pinocchio), _minor(built_crocoddyl)) != (_minor(pin_version),
                                                              _minor(crocoddyl_version)):
        raise DependencyError(
            f"uvms_pin.native._crocoddyl was built against pinocchio {built_pinocchio} and "
            f"crocoddyl {built_crocoddyl}, but pin {pin_version} and crocoddyl "
            f"{crocoddyl_version} are installed: reinstall uvms-pin (pip install .)")


def library_versions() -> tuple[str, str] | None:
    """The installed libpinocchio and libcrocoddyl wheels' versions, or None.

    They are the C++ libraries the Python modules load; None where they are not installed
    as wheels (a conda or source install names no such distributions).
    """
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("libpinocchio"), version("libcrocoddyl")
    except PackageNotFoundError:
        return None
