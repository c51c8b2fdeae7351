"""Which joints are locked, where and why: :func:`resolve_locked_joints`, :func:`lock_reasons`.

A locked joint becomes fixed at its lock position (Pinocchio's reduced model on the
Pinocchio path, a fixed joint on the Kane path). The joints locked are

* always, the joints the file itself locks
  (:attr:`~uvms_pin.readers.URDFDescription.implied_locks`: a ``<limit>`` with
  ``lower == upper``, UUV Simulator's fixed joint, at that position; the joints a
  thruster or fin plugin drives), whatever ``locked_joints`` says;
* with ``locked_joints=None`` (the default), the claw of the bundled model
  (:data:`DEFAULT_LOCKED_JOINTS`) and every ``<mimic>`` joint with its leader (the
  dynamics cannot keep the coupling);
* otherwise, the joints ``locked_joints`` names (``--lock JOINT`` on the command
  line), added to the file's: ``()`` locks only the file's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers.description import URDFDescription

__all__ = ["DEFAULT_LOCKED_JOINTS", "REASON_ASKED", "REASON_DEFAULT", "REASON_MIMIC",
           "lock_reasons", "resolve_locked_joints"]

DEFAULT_LOCKED_JOINTS: tuple[str, ...] = ("claw",)
"""Joints locked when ``locked_joints`` is None and the URDF has them: the bundled
model's claw (the paper's dynamics has 10 DOF, eq. 40.1)."""

REASON_DEFAULT = "by default, the bundled model's claw (the paper's 10 DOF)"
REASON_MIMIC = "a <mimic> coupling the dynamics cannot keep, locked with its leader"
REASON_ASKED = "asked (locked_joints, --lock)"


def resolve_locked_joints(
    description: URDFDescription,
    locked_joints: Sequence[str] | None,
    lock_positions: Mapping[str, float] | None,
) -> dict[str, float]:
    """The joints to lock and their positions, checked.

    Args:
        description: The validated URDF.
        locked_joints: Joint names, locked with the file's own locks
            (``description.implied_locks``, always locked at their positions); None
            locks :data:`DEFAULT_LOCKED_JOINTS` where the URDF has them and every
            ``<mimic>`` joint with its leader (the leader at 0 clipped into its limits,
            the mimic joint where the coupling puts it); ``()`` keeps every joint the
            file does not lock (and refuses mimic joints).
        lock_positions: Position of each locked joint [rad or m]; default 0 clipped
            into the joint's limits (the file's position for a joint it locks).

    Returns:
        Joint name -> lock position, in the order given, then the file's locks.

    Raises:
        URDFStructureError: for an unknown or fixed joint, a position outside the
            limits, or a position given for a joint that is not locked.
    """
    label = description.source.label
    mimics = {n: j.mimic for n, j in description.joints.items() if j.mimic is not None}
    for name, (leader, _, _) in mimics.items():
        if leader not in description.joints or description.joints[leader].type == "fixed":
            raise URDFStructureError(f"<mimic joint='{leader}'>: no movable joint of that name",
                                     path=label, element=f"joint '{name}'")
    default = locked_joints is None
    if locked_joints is None:
        locked_joints = tuple(j for j in DEFAULT_LOCKED_JOINTS if j in description.joints)
        # mimic joints and their leaders: the coupling is kept by holding both
        for name, (leader, _, _) in mimics.items():
            locked_joints += tuple(j for j in (leader, name) if j not in locked_joints)
    implied = description.implied_locks
    locked_joints = (*locked_joints, *(j for j in implied if j not in locked_joints))
    positions = {**{j: p for j, (p, _) in implied.items()}, **dict(lock_positions or {})}
    unknown = set(positions) - set(locked_joints)
    if unknown:
        raise URDFStructureError(
            f"lock positions given for joints not locked: {sorted(unknown)}", path=label
        )
    locked: dict[str, float] = {}
    for name in locked_joints:
        spec = description.joints.get(name)
        if spec is None or spec.type == "fixed":
            raise URDFStructureError(
                "cannot lock it: no movable joint of that name in the model",
                path=label,
                element=f"joint '{name}'",
            )
        value = float(positions.get(name, min(max(0.0, spec.lower), spec.upper)))
        if not (math.isfinite(value) and spec.lower <= value <= spec.upper):
            raise URDFStructureError(
                f"lock position {value!r} is outside the limits [{spec.lower}, {spec.upper}]",
                path=label,
                element=f"joint '{name}'",
            )
        locked[name] = value
    for name, (leader, multiplier, offset) in mimics.items():
        if name not in locked or leader not in locked:
            raise URDFStructureError(
                f"it mimics joint '{leader}' (<mimic>), a coupling the dynamics cannot keep: "
                f"lock both ({'the default' if default else 'add them to locked_joints or --lock'}"
                "; "
                "locked_joints=None locks every mimic joint with its leader)",
                path=label, element=f"joint '{name}'")
        if default and name not in positions:
            value = multiplier * locked[leader] + offset
            spec = description.joints[name]
            if not spec.lower <= value <= spec.upper:
                raise URDFStructureError(
                    f"its mimic position {value!r} (from '{leader}' at {locked[leader]!r}) is "
                    f"outside the limits [{spec.lower}, {spec.upper}]; give lock_positions",
                    path=label, element=f"joint '{name}'")
            locked[name] = value
    return locked


def lock_reasons(description: URDFDescription, locked: Mapping[str, float],
                 locked_joints: Sequence[str] | None) -> dict[str, str]:
    """Why each joint of ``locked`` is locked (for ``uvms info``).

    Args:
        description: The validated URDF.
        locked: The locked joints and positions (:func:`resolve_locked_joints`).
        locked_joints: What was asked (``None``: the defaults).

    Returns:
        Joint name -> one line: the file's reason, :data:`REASON_DEFAULT`,
        :data:`REASON_MIMIC` or :data:`REASON_ASKED`.
    """
    mimics = {n for n, j in description.joints.items() if j.mimic is not None}
    mimics |= {description.joints[n].mimic[0] for n in mimics}  # type: ignore[index]
    reasons = {}
    for name in locked:
        if name in description.implied_locks:
            reasons[name] = description.implied_locks[name][1]
        elif locked_joints is None:
            reasons[name] = REASON_MIMIC if name in mimics else REASON_DEFAULT
        else:
            reasons[name] = REASON_ASKED
    return reasons
