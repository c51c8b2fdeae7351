"""Inferred against exact hydrodynamic values for primitives written as meshes.

Run ``python sims/mesh_primitives.py`` to print the table of docs/urdf.md: the
paper's vehicle box and link cylinder and a sphere, generated as meshes with
trimesh, read by :class:`hydrodynamics.MeshShape`, and compared with the
primitives (:class:`hydrodynamics.Cuboid`, ``Cylinder``, ``Sphere``).
"""

from __future__ import annotations

import argparse

import numpy as np
import trimesh

from hydrodynamics import Cuboid, Cylinder, MeshShape, Sphere

__all__ = ["main", "rows"]


def rows(rho: float = 1025.0) -> list[tuple[str, str, float, float, float, float]]:
    """(case, mesh, V exact, V mesh, max |M_A| exact, relative M_A error) per primitive."""
    cases = [
        ("box 0.7x0.5x0.5", "12 triangles", Cuboid((0.7, 0.5, 0.5)),
         trimesh.creation.box(extents=(0.7, 0.5, 0.5))),
        ("cylinder r0.04 L0.05", "64 sections", Cylinder(0.04, 0.05),
         trimesh.creation.cylinder(radius=0.04, height=0.05, sections=64)),
        ("cylinder r0.04 L0.05", "512 sections", Cylinder(0.04, 0.05),
         trimesh.creation.cylinder(radius=0.04, height=0.05, sections=512)),
        ("sphere r0.1", "icosphere 3", Sphere(0.1), trimesh.creation.icosphere(3, radius=0.1)),
        ("sphere r0.1", "icosphere 5", Sphere(0.1), trimesh.creation.icosphere(5, radius=0.1)),
    ]
    out = []
    for name, resolution, exact, tm in cases:
        mesh = MeshShape(np.asarray(tm.vertices), np.asarray(tm.faces), name)
        M_exact, M_mesh = exact.added_mass(rho), mesh.added_mass(rho)
        scale = float(np.max(np.abs(M_exact)))
        out.append((name, resolution, exact.volume, mesh.volume, scale,
                    float(np.max(np.abs(M_mesh - M_exact))) / scale))
    return out


def main(argv: list[str] | None = None) -> int:
    """Print the table (markdown)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rho", type=float, default=1025.0, help="density [kg/m^3]")
    args = parser.parse_args(argv)
    print("| primitive | mesh | V exact [m^3] | V mesh [m^3] | V error | "
          "max M_A error / max M_A |")
    print("|---|---|---|---|---|---|")
    for name, res, v_exact, v_mesh, _, m_err in rows(args.rho):
        print(f"| {name} | {res} | {v_exact:.6e} | {v_mesh:.6e} | "
              f"{v_mesh / v_exact - 1:+.2e} | {m_err:.2e} |")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
