"""A study's ``locked_joints`` (``plan``, ``replay``): the option checked, and its text.

:func:`locked_joint_names` checks the option of a study's config; :func:`locked_list`
names the locked joints of a summary (the reports' line and the commands' closing
line); :func:`locks_text` is the report's line, with why each joint is locked.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["locked_joint_names", "locked_list", "locks_text"]


def locked_joint_names(value: Any, error: type[Exception]) -> tuple[str, ...] | None:
    """``locked_joints`` of a study's config: None, or a sequence of joint names as a tuple.

    Args:
        value: The option (a list when read back from JSON).
        error: The study's error class (``PlanError``, ``ReplayError``).

    Raises:
        error: for anything else (a lone string included).
    """
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or not all(
            isinstance(name, str) for name in value):
        raise error(f"locked_joints must be None or a sequence of joint names, got {value!r}")
    return tuple(value)


def locked_list(locked: Mapping[str, float], show: Callable[[str], str] = str) -> str:
    """``"alpha_axis_b at 0, claw at 0.1"``; ``""`` for none.

    Args:
        locked: Joint name -> position [rad or m] (``uvms.locked_joints``).
        show: How a name is written (the commands pass ``uvms_pin._text.printable``).
    """
    return ", ".join(f"{show(name)} at {value:g}" for name, value in locked.items())


def locks_text(locked: Mapping[str, float], asked: Sequence[str] | None) -> str:
    """``"alpha_axis_b at 0 (asked: alpha_axis_b; ...)"``: what is locked and why.

    Args:
        locked: The model's locked joints -> positions [rad or m] (``uvms.locked_joints``,
            as a summary records them).
        asked: The study's ``locked_joints`` (``--lock``), or None for the default locks.
    """
    text = locked_list(locked) or "none"
    if asked is None:
        return f"{text} (the default locks)"
    return f"{text} (asked: {', '.join(asked) or 'none'}; the file's own locks apply too)"
