"""Command-line options shared by every command that reads a model.

``--model NAME|PATH`` names the model: a bundled model in either spelling
(``bluerov2_heavy_alpha5`` or ``bluerov2-heavy-alpha5``, ``paper``; ``uvms info
--list``) or a URDF / ``.xacro`` file. A command that also takes the model as its
positional URDF argument (``uvms info FILE``, kept for existing scripts) reads both
through :func:`model_source`, one code path; giving both is a usage error.
``--package-path NAME=DIR`` (repeatable) gives the folder of a package named by
``package://NAME/...`` mesh paths and ``$(find NAME)``; ``--mesh-volume hull`` takes the
convex hull of collision meshes that are not closed; ``--arg name:=value`` sets an
argument of a ``.xacro`` input and ``--trust-xacro`` lets its expressions run as Python
(docs/urdf.md); ``--allow-massless`` accepts a body in the water without mass
(:mod:`uvms_pin.readers.massless`); ``--lock JOINT`` (repeatable) locks a joint at 0
clipped into its limits, on top of the joints the file itself locks (``lower == upper``,
joints a thruster or fin plugin drives), and instead of the bundled model's default claw
lock (:func:`locked_joints_argument`; :mod:`uvms_pin.readers.locking`); ``uvms plan`` and
``uvms replay`` take it alone (:func:`add_lock_argument`), next to the model options.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uvms_pin.cli.args import UsageError, urdf_file
from uvms_pin.readers.meshes import MESH_VOLUME_METHODS

__all__ = ["add_description_arguments", "add_lock_argument", "add_model_source_arguments",
           "description_kwargs", "locked_joints_argument", "model_source", "parse_package_path",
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


MODEL_HELP = ("bundled model by name (uvms info --list; '-' and '_' alike) or a URDF / "
              ".xacro file (default: {default})")


def add_model_source_arguments(parser: argparse.ArgumentParser, *,
                               default: str | None = None) -> None:
    """Add ``--model NAME|PATH``, ``--package-path NAME=DIR`` and ``--arg NAME:=VALUE``.

    Args:
        parser: The command's parser.
        default: The model read when ``--model`` is not given (a bundled name), or None
            for the bundled default (``uvms_five_function``).
    """
    parser.add_argument("--model", type=urdf_file, default=default, metavar="NAME|PATH",
                        help=MODEL_HELP.format(default="%(default)s" if default
                                               else "uvms_five_function"))
    parser.add_argument("--package-path", type=parse_package_path, action="append", default=[],
                        metavar="NAME=DIR",
                        help="folder of the package NAME of package://NAME/... mesh paths "
                             "(repeatable; example-robot-data is found when installed)")
    parser.add_argument("--arg", type=parse_xacro_arg, action="append", default=[],
                        metavar="NAME:=VALUE", dest="xacro_arg",
                        help="argument of a .xacro input (repeatable)")
    parser.add_argument("--trust-xacro", action="store_true",
                        help="evaluate a .xacro input's expressions with Python, which can "
                             "run any code (default: a safe evaluator of arithmetic, math, "
                             "properties and arguments; docs/urdf.md)")


def model_source(args: argparse.Namespace) -> str | Path | None:
    """The model a command reads: ``--model`` or the positional URDF (one of them).

    Args:
        args: Parsed options with ``model`` and, for a command that has it, ``urdf``
            (both of :func:`uvms_pin.cli.args.urdf_file`).

    Returns:
        A URDF path, a canonical bundled name, or None for the bundled default
        (``uvms_five_function``, which ``--trim`` can trim).

    Raises:
        UsageError: when both the positional URDF and ``--model`` are given.
    """
    from uvms_pin.readers.model_names import DEFAULT_MODEL

    positional, option = getattr(args, "urdf", None), getattr(args, "model", None)
    if positional is not None and option is not None:
        raise UsageError(f"argument --model: the model is given twice, as the URDF "
                         f"'{positional}' and as --model '{option}'; give one of them")
    chosen = option if option is not None else positional
    return None if chosen == DEFAULT_MODEL else chosen


def add_description_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the model options (:func:`add_model_source_arguments`) and the mesh options."""
    add_model_source_arguments(parser)
    parser.add_argument("--mesh-volume", choices=MESH_VOLUME_METHODS, default="mesh",
                        help="mesh: collision meshes must be closed (after repair); hull: use "
                             "their convex hulls (default: %(default)s)")
    parser.add_argument("--continuous-unlimited", action="store_true",
                        help="read a revolute joint without <limit> as continuous (urdfdom "
                             "refuses it)")
    parser.add_argument("--allow-massless", action="store_true",
                        help="accept a body with a shape in the water and no mass (a link "
                             "without <inertial>): it gets buoyancy and added mass, no weight")
    add_lock_argument(parser)


def add_lock_argument(parser: argparse.ArgumentParser, note: str = "") -> None:
    """Add ``--lock JOINT`` (repeatable; read by :func:`locked_joints_argument`).

    Every command that builds a model from a user's description has it: ``info``,
    ``check``, ``simulate`` (through :func:`add_description_arguments`), ``plan`` and
    ``replay`` (next to their :func:`add_model_source_arguments`).

    Args:
        parser: The command's parser.
        note: What a lock means for this command besides, appended to the help.
    """
    parser.add_argument("--lock", action="append", default=[], metavar="JOINT",
                        help="lock JOINT at 0 clipped into its limits (repeatable); the "
                             "joints the file locks (<limit> lower == upper, joints a "
                             "thruster or fin plugin drives) are locked anyway; giving "
                             "--lock replaces the default claw lock (add --lock claw to "
                             f"keep it){note}")


def locked_joints_argument(args: argparse.Namespace) -> tuple[str, ...] | None:
    """``locked_joints`` of ``from_urdf`` from ``--lock`` and ``--keep-claw``.

    The ``--lock`` joints, else ``()`` for ``--keep-claw``, else None (the defaults:
    the claw, mimic joints).

    The file's own locks are added by :func:`uvms_pin.readers.resolve_locked_joints`
    in every case.
    """
    if args.lock:
        return tuple(args.lock)
    return () if getattr(args, "keep_claw", False) else None


def description_kwargs(args: argparse.Namespace) -> dict[str, object]:
    """The description keywords of ``from_urdf`` (package paths, meshes, xacro, limits, locks)."""
    return {"package_paths": dict(args.package_path), "mesh_volume": args.mesh_volume,
            "xacro_args": dict(args.xacro_arg), "trust_xacro": args.trust_xacro,
            "continuous_unlimited": args.continuous_unlimited,
            "allow_massless": args.allow_massless,
            "locked_joints": locked_joints_argument(args)}
