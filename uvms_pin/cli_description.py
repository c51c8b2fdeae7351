"""Command-line options shared by every command that reads a URDF with meshes.

``--package-path NAME=DIR`` (repeatable) gives the folder of a package named by
``package://NAME/...`` mesh paths and ``$(find NAME)``; ``--mesh-volume hull`` takes the
convex hull of collision meshes that are not closed; ``--arg name:=value`` sets an
argument of a ``.xacro`` input and ``--trust-xacro`` lets its expressions run as Python
(docs/urdf.md); ``--allow-massless`` accepts a body in the water without mass
(:mod:`uvms_pin.urdf.massless`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uvms_pin.urdf.meshes import MESH_VOLUME_METHODS

__all__ = ["add_description_arguments", "description_kwargs", "parse_package_path",
           "parse_xacro_arg"]


def parse_xacro_arg(text: str) -> tuple[str, str]:
    """``name:=value`` -> (name, value); argparse turns the error into one line, exit 2."""
    name, sep, value = text.partition(":=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"expected name:=value, got {text!r}")
    return name.strip(), value


def parse_package_path(text: str) -> tuple[str, Path]:
    """``NAME=DIR`` -> (NAME, DIR); argparse turns the error into one line, exit 2."""
    name, sep, folder = text.partition("=")
    if not sep or not name or not folder:
        raise argparse.ArgumentTypeError(f"expected NAME=DIR, got {text!r}")
    path = Path(folder).expanduser()
    try:
        is_dir = path.is_dir()
    except OSError as exc:  # a name too long, a loop of links
        raise argparse.ArgumentTypeError(f"{name}={folder[:80]}: {exc.strerror or exc}") from None
    if not is_dir:
        raise argparse.ArgumentTypeError(f"{name}={folder}: not a folder")
    return name, path


def add_description_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--package-path`` and ``--mesh-volume`` to a command's parser."""
    parser.add_argument("--package-path", type=parse_package_path, action="append", default=[],
                        metavar="NAME=DIR",
                        help="folder of the package NAME of package://NAME/... mesh paths "
                             "(repeatable; example-robot-data is found when installed)")
    parser.add_argument("--mesh-volume", choices=MESH_VOLUME_METHODS, default="mesh",
                        help="mesh: collision meshes must be closed (after repair); hull: use "
                             "their convex hulls (default: %(default)s)")
    parser.add_argument("--arg", type=parse_xacro_arg, action="append", default=[],
                        metavar="NAME:=VALUE", dest="xacro_arg",
                        help="argument of a .xacro input (repeatable)")
    parser.add_argument("--trust-xacro", action="store_true",
                        help="evaluate a .xacro input's expressions with Python, which can "
                             "run any code (default: a safe evaluator of arithmetic, math, "
                             "properties and arguments; docs/urdf.md)")
    parser.add_argument("--continuous-unlimited", action="store_true",
                        help="read a revolute joint without <limit> as continuous (urdfdom "
                             "refuses it)")
    parser.add_argument("--allow-massless", action="store_true",
                        help="accept a body with a shape in the water and no mass (a link "
                             "without <inertial>): it gets buoyancy and added mass, no weight")


def description_kwargs(args: argparse.Namespace) -> dict[str, object]:
    """The description keywords of ``from_urdf`` (package paths, meshes, xacro, limits)."""
    return {"package_paths": dict(args.package_path), "mesh_volume": args.mesh_volume,
            "xacro_args": dict(args.xacro_arg), "trust_xacro": args.trust_xacro,
            "continuous_unlimited": args.continuous_unlimited,
            "allow_massless": args.allow_massless}
