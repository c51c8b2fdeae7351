"""Refuse a moving joint with (almost) no inertia: the dynamics would be singular.

A joint j is free in ``M(q) a + h = tau``; its equation divides by the inertia it
moves, the diagonal entry ``M_jj`` of the mass matrix (rigid and added mass: the
inertia of everything beyond the joint about its axis, or along it for a prismatic
joint). A link with zero inertia about the axis (the fleet's free rotor links: 1 g
on the axis, zero inertia) makes ``M_jj = 0``, and the forward dynamics divides by
zero: a simulation stops with a float overflow, far from the cause.

:func:`check_joint_inertias` names such a joint when the model is loaded.
Threshold: ``M_jj <= INERTIA_RATIO * M_ref``, with ``M_ref`` the vehicle's largest
inertia of the same kind (the largest diagonal entry of M's rotational block for a
revolute joint [kg m^2], of its translational block for a prismatic one [kg]).
Since M is symmetric positive-definite, its eigenvalues bracket its diagonal, so
``cond(M) >= M_ref / M_jj``: beyond ``1 / INERTIA_RATIO = 1e12`` a solve of
``M a = b`` keeps fewer than 4 of float64's 16 digits (``eps cond(M) >= 2e-4``), far
from the 1e-9 agreement the two dynamics paths are checked to (docs/design.md).
Light but real links stay clear of it: a 1e-7 kg m^2 wrist encoder on a vehicle of
100 kg m^2 is at 1e-9. A joint a plugin drives is locked before this check
(:attr:`uvms_pin.readers.URDFDescription.implied_locks`).
"""

from __future__ import annotations

import shlex
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import URDFDescription

__all__ = ["INERTIA_RATIO", "check_joint_inertias"]

FloatArray = NDArray[np.float64]

INERTIA_RATIO = 1e-12
"""Smallest accepted ``M_jj / M_ref`` of a free joint (module docstring)."""


def _moved_links(description: URDFDescription, joint: str) -> list[str]:
    """The links a joint moves: its child and everything below it, in document order."""
    below = {description.joints[joint].child}
    grew = True  # document order is not tree order: grow until nothing is added
    while grew:
        grew = False
        for j in description.joints.values():
            if j.parent in below and j.child not in below:
                below.add(j.child)
                grew = True
    return [name for name in description.links if name in below]


def check_joint_inertias(M: FloatArray, joint_names: Sequence[str],
                         description: URDFDescription) -> None:
    """Refuse a free joint whose inertia ``M_jj`` is at most ``INERTIA_RATIO * M_ref``.

    Args:
        M: The mass matrix (nv, nv) at a configuration (neutral), with added mass.
        joint_names: The free joints, in the order of v[6:].
        description: The validated URDF (joint types, the links each joint moves).

    Raises:
        URDFStructureError: naming the first such joint, its inertia, the links it
            moves and both fixes: lock it (``--lock JOINT`` on the command line,
            ``locked_joints=[...]`` in the API) or give its links inertia.
    """
    diagonal = np.diag(M)
    rotational, translational = float(diagonal[3:6].max()), float(diagonal[:3].max())
    for k, name in enumerate(joint_names):
        prismatic = description.joints[name].type == "prismatic"
        reference = translational if prismatic else rotational
        inertia = float(diagonal[6 + k])
        if not reference > 0.0 or inertia > INERTIA_RATIO * reference:
            continue
        unit, what = ("kg", "mass") if prismatic else ("kg m^2", "inertia about its axis")
        links = ", ".join(f"'{n}'" for n in _moved_links(description, name))
        raise URDFStructureError(
            f"it moves link(s) {links} of {what} {inertia:.3g} {unit} (the vehicle's: "
            f"{reference:.3g} {unit}) and no plugin drives it: the dynamics is singular "
            f"(ratio below {INERTIA_RATIO:g}); lock it (--lock {shlex.quote(name)} on "
            f"the command line, locked_joints=[..., '{name}'] in the API) or give its link(s) "
            "inertia",
            path=description.source.label,
            element=f"joint '{name}'")
