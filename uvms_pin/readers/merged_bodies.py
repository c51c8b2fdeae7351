"""What Gazebo makes of each link in the water: merged bodies and links with mass only.

Gazebo (classic, the home of UUV Simulator and DAVE) reads a URDF through sdformat's
converter, which merges every link on a ``fixed`` joint into its parent
(``ReduceFixedJoints`` in sdformat's ``src/parser_urdf.cc``: the child's inertial is
added to the parent's, its collisions and visuals move to it, the joint disappears).
A plugin block names a link of that merged model, and the plugin (UUV Simulator's
``BuoyantObject``) takes the mass of the link it is given, the merged one. This
module gives each link its *role*, the one rule both paths apply
(:func:`hydro_roles`):

* ``"described"``: the link holds a plugin block (UUV Simulator or gz-sim), which
  describes the whole body Gazebo makes of it with the links fixed to it; its
  ``<neutrally_buoyant>`` takes that body's mass (:attr:`HydroRole.body_mass`).
* ``"merged"``: a link fixed to a described link: it brings its mass and inertia,
  and nothing hydrodynamic of its own (its collision geometry infers nothing).
* ``"mass only"``: a link with mass, no collision geometry and no explicit values (an
  IMU, GPS, camera or battery link): it keeps its weight and gets no buoyancy, added
  mass or drag, as in Gazebo, where only a collision gives a link a shape.
* ``"own"``: every other link in the water: its ``<hydrodynamics>`` element (this
  project's element, which describes its own link only) and its collision shapes.
* ``"dry"``: no mass, no collision geometry, no explicit values (a frame).

Two plugin blocks in one merged body, or a block and a ``<hydrodynamics>`` element,
are refused, naming both links; so is a block that names a link merged away (not the
top of its chain of fixed joints), which Gazebo skips. Joints locked by the model
(``lower == upper``, ``locked_joints``) are not merged here: Gazebo keeps them as
joints (:mod:`uvms_pin.readers.implied_locks`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from hydrodynamics import HydroBody
from hydrodynamics.drag import StripSet
from uvms_pin.errors import HydroModelError
from uvms_pin.readers.hydro_sources import LinkHydroParameters

__all__ = [
    "ROLE_DESCRIBED",
    "ROLE_DRY",
    "ROLE_MASS_ONLY",
    "ROLE_MERGED",
    "ROLE_OWN",
    "HydroRole",
    "LinkFacts",
    "hydro_roles",
    "inert_body",
]

ROLE_OWN = "own"
ROLE_DESCRIBED = "described"
ROLE_MERGED = "merged"
ROLE_MASS_ONLY = "mass only"
ROLE_DRY = "dry"


@dataclass(frozen=True)
class LinkFacts:
    """What the role of a link depends on, as one path read it.

    Attributes:
        name: Link name.
        mass: Rigid mass [kg] (lumped loads included).
        has_collision: The link has ``<collision>`` geometry (primitive or mesh).
        hydro: Its explicit parameters (:func:`uvms_pin.readers.read_hydro_parameters`).
    """

    name: str
    mass: float
    has_collision: bool
    hydro: LinkHydroParameters


@dataclass(frozen=True)
class HydroRole:
    """The role of one link (module docstring).

    Attributes:
        kind: :data:`ROLE_OWN`, :data:`ROLE_DESCRIBED`, :data:`ROLE_MERGED`,
            :data:`ROLE_MASS_ONLY` or :data:`ROLE_DRY`.
        body: The link whose values describe it: the described link for a merged
            one, else the link itself.
        body_mass: Mass of the body its values describe [kg]: for a described link
            its own and that of every link fixed to it, else its own.
    """

    kind: str
    body: str
    body_mass: float

    @property
    def has_hydrodynamics(self) -> bool:
        """True when the link gets buoyancy, added mass or drag of its own values."""
        return self.kind in (ROLE_OWN, ROLE_DESCRIBED)


def _heads(names: Sequence[str], fixed_parent: Mapping[str, str]) -> dict[str, str]:
    """Link -> the link Gazebo merges it into (the top of its chain of fixed joints)."""
    heads = {}
    for name in names:
        head = name
        while head in fixed_parent:
            head = fixed_parent[head]
        heads[name] = head
    return heads


def _describer(group: list[LinkFacts], head: str, label: str | None) -> LinkFacts | None:
    """The one link of a merged body that holds a plugin block, or None; two refused."""
    blocks = [f for f in group if f.hydro.plugin is not None]
    if not blocks:
        return None
    others = [f for f in group if f is not blocks[0] and f.hydro.override is not None]
    if others:
        second = others[0]
        what = second.hydro.plugin or "<hydrodynamics>"
        raise HydroModelError(
            f"it is described by {blocks[0].hydro.plugin} and link '{second.name}' by {what}, "
            f"but fixed joints join them into one body ('{head}'), which Gazebo merges into "
            "one link: a plugin block describes that whole body, so give its values once",
            path=label, element=f"link '{blocks[0].name}'")
    if blocks[0].name != head:
        raise HydroModelError(
            f"{blocks[0].hydro.plugin} names this link, but a fixed joint merges it into "
            f"link '{head}' and Gazebo then has no such link (UUV Simulator warns 'Specified "
            "link not found' and skips the block, UnderwaterObjectPlugin.cc:123-128): the "
            f"body would lose these hydrodynamics; name '{head}' in the block",
            path=label, element=f"link '{blocks[0].name}'")
    return blocks[0]


def _own_kind(facts: LinkFacts) -> str:
    hydro = facts.hydro
    if hydro.override is not None or hydro.neutrally_buoyant or facts.has_collision:
        return ROLE_OWN
    return ROLE_MASS_ONLY if facts.mass > 0.0 else ROLE_DRY


def hydro_roles(links: Sequence[LinkFacts], fixed_parent: Mapping[str, str], *,
                label: str | None = None) -> dict[str, HydroRole]:
    """The role of every link (module docstring).

    Args:
        links: Every link of the file, as one path read it.
        fixed_parent: Child link -> parent link of every ``fixed`` joint of the file.
        label: File name, for messages.

    Returns:
        Link name -> its role, in the order of ``links``.

    Raises:
        HydroModelError: when two links of one merged body hold a plugin block, or a
            block and a ``<hydrodynamics>`` element, naming both; when a block names a
            link merged into another.
    """
    heads = _heads([f.name for f in links], fixed_parent)
    groups: dict[str, list[LinkFacts]] = {}
    for facts in links:
        groups.setdefault(heads[facts.name], []).append(facts)
    roles: dict[str, HydroRole] = {}
    for head, group in groups.items():
        described = _describer(group, head, label)
        for facts in group:
            if described is None:
                roles[facts.name] = HydroRole(_own_kind(facts), facts.name, facts.mass)
            elif facts is described:
                mass = float(sum(f.mass for f in group))
                roles[facts.name] = HydroRole(ROLE_DESCRIBED, facts.name, mass)
            else:
                kind = ROLE_MERGED if facts.mass > 0.0 else ROLE_DRY
                roles[facts.name] = HydroRole(kind, described.name, facts.mass)
    return {f.name: roles[f.name] for f in links}


def inert_body(name: str) -> HydroBody:
    """The hydrodynamics of a link with mass only: no volume, added mass or drag.

    Args:
        name: Link name.
    """
    zeros3, zeros66 = np.zeros(3), np.zeros((6, 6))
    zeros3.setflags(write=False)
    zeros66.setflags(write=False)
    return HydroBody(name, (), 0.0, zeros3, zeros66, (), StripSet.concatenate([]))
