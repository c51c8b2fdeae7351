"""The ``gz-sdf`` target: the SDF text, its read-back check and its report document.

gz-sim's Buoyancy system takes each link's volume and centre from its collisions
(:mod:`uvms_pin.export.gz_sdf`): with ``collisions="buoyancy"`` one non-colliding sphere
per link holds the project's volume and centre of buoyancy exactly; with ``"source"`` a
model whose volumes or centres are given explicitly (``<volume>``, lumped volumes, a UUV
block) comes back with its collisions' buoyancy. Either way the report gives the
restoring-force difference on the reference configuration, measured on the file read back.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from uvms_pin.export.fit import FitRange
from uvms_pin.export.gz_sdf import gz_sdf_text
from uvms_pin.export.gz_thrusters import thruster_entries
from uvms_pin.export.plan import plan_bodies
from uvms_pin.export.reference import read_back, reference_entry
from uvms_pin.export.report import body_entries, fit_range_entry
from uvms_pin.readers import parse_urdf_text
from uvms_pin.readers.sdf_source import sdf_to_urdf_text
from uvms_pin.readers.write_back import meshes_for, parse_tree
from uvms_pin.system import UVMS

__all__ = ["export_gz_sdf"]

WHERE_VOLUME = {
    "buoyancy": {"volume": "<collision name='LINK_buoyancy'>: a sphere of this volume "
                           "(collide_bitmask 0), the Buoyancy system's volume",
                 "center_of_buoyancy": "that sphere's <pose>, the Buoyancy system's centre"},
    "source": {"volume": "not written: gz Buoyancy uses the source's collision volumes",
               "center_of_buoyancy": "not written: gz Buoyancy uses the source collisions' "
                                     "pose positions"}}
WHERE = {**WHERE_VOLUME["buoyancy"],
         "added_mass": "<{xyzkmn}Dot{UVWPQR}> = -M_A (36, SNAME sign)",
         "linear_damping": "<{xyzkmn}{UVWPQR}> = -(D_L + diag(d)) (36)",
         "quadratic_damping": "<{f}{v}abs{v}> = -(q + q_fit) (6)",
         "forward_speed": "fitted into the diagonal (gz's u-products are not dissipative)"}

COLLISIONS_TO = {
    "buoyancy": "dropped; per link with a volume one sphere LINK_buoyancy (volume, centre "
                "of buoyancy) that collides with nothing",
    "source": "from the source (box, cylinder, sphere, mesh)"}

LOST_COLLISIONS = {
    "buoyancy": "contacts: the source's collisions are dropped (gz's Buoyancy counts every "
                "collision's volume); the buoyancy spheres collide with nothing "
                "(--collisions source keeps the source's collisions and loses the volumes)",
    "source": "explicit volumes and centres of buoyancy: gz-sim's Buoyancy takes the "
              "collisions' (difference on the reference configuration below; "
              "--collisions buoyancy holds them exactly)"}

LOST = [
    "the forward-speed damping D_LFS and the drag couplings a diagonal cannot hold: fitted",
    "gz-sim builds its added-mass Coriolis from the diagonal of M_A only "
    "(HydrodynamicsUtils.hh:35-72); this project from the full M_A",
    "the Buoyancy system is a world system in gz-sim: move it to the world file",
    "thrusters: the curve command -> force (gz's force mode takes the force as its "
    "command, exactly, within the curve's force range; its rotor-speed mode, "
    "use_angvel_cmd, holds one odd quadratic K|c|c: its difference from the curve is in "
    "'thrusters')",
]


def _massless(uvms: UVMS) -> list[str]:
    """The 'lost' entry of the massless links (none: empty).

    They are written with an explicit ``<inertial>`` of mass 0 and zero inertia (without
    one, SDFormat 1.9 defaults to 1 kg and a unit inertia, ``inertial.sdf``); ``ign sdf
    -k`` accepts it, but a physics engine of gz-sim may refuse or clamp a zero mass.
    """
    names = [name for name, spec in uvms.description.links.items() if not spec.mass > 0.0]
    if not names:
        return []
    return [f"massless links {names}: written with <inertial> mass 0 and zero inertia "
            "(SDFormat's default without one is 1 kg and a unit inertia); gz-sim's physics "
            "engine may refuse or clamp a zero mass"]


def export_gz_sdf(uvms: UVMS, path: Path, fit_range: FitRange, header: str,
                  collisions: str = "buoyancy") -> tuple[str, dict[str, Any]]:
    """The SDF text for ``path`` and the report document (without file and model).

    ``collisions``: one of :data:`uvms_pin.export.gz_sdf.COLLISIONS`.
    """
    bodies = plan_bodies(uvms, fit_range, holds_forward_speed=False, merge_fixed=False)
    source = uvms.description.source
    folder = source.path.resolve().parent if source.path is not None else None
    _, root = parse_tree(parse_urdf_text(meshes_for(source.text, folder, path.parent)))
    text = gz_sdf_text(uvms, root, bodies, header, collisions)
    back = read_back(uvms, sdf_to_urdf_text(text, str(path)), path)
    reference = reference_entry(uvms, back, bodies)
    doc = {"target": "gz-sdf", "fit_range": fit_range_entry(fit_range),
           "collisions": collisions,
           "bodies": body_entries(bodies, {**WHERE, **WHERE_VOLUME[collisions]}),
           "model_terms": {"fluid density [kg/m^3]":
                           f"{uvms.fluid.rho:g} -> Buoyancy <uniform_fluid_density>",
                           "current": "<default_current> of each Hydrodynamics system when on",
                           "rigid inertials": "<inertial> of each link (lumped masses merged)",
                           "links, joints, visuals, meshes": "from the source",
                           "collisions": COLLISIONS_TO[collisions]},
           "thrusters": thruster_entries(uvms),
           "lost": [LOST_COLLISIONS[collisions], *LOST, *_massless(uvms)],
           "reference_motion": reference}
    return text, doc
