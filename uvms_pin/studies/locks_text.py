"""The locked joints of a study's model in one line of its report (``plan``, ``replay``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = ["locks_text"]


def locks_text(locked: Mapping[str, float], asked: Sequence[str] | None) -> str:
    """``"alpha_axis_b at 0 (asked: alpha_axis_b; ...)"``: what is locked and why.

    Args:
        locked: The model's locked joints -> positions [rad or m] (``uvms.locked_joints``,
            as a summary records them).
        asked: The study's ``locked_joints`` (``--lock``), or None for the default locks.
    """
    text = ", ".join(f"{name} at {value:g}" for name, value in locked.items()) or "none"
    if asked is None:
        return f"{text} (the default locks)"
    return f"{text} (asked: {', '.join(asked) or 'none'}; the file's own locks apply too)"
