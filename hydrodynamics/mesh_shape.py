r"""A closed triangle mesh as a hydrodynamic shape (numpy only; no file reading here).

Real robot descriptions give their collision geometry as meshes. A
:class:`MeshShape` holds the vertices and faces of a closed surface in its shape frame
S (the mesh file's frame, scaled to metres): one or more shells (connected components),
each oriented outward, none inside another (:func:`hydrodynamics.mesh_shells.orient_shells`
makes a mesh so; a shell facing inward is refused here, never subtracted). It infers
every hydrodynamic number from it, each with its source (:attr:`MeshShape.sources`):

* **Volume and center of buoyancy** (exact for the polyhedron): by the divergence
  theorem, the signed tetrahedra of each face with a reference point o,

      V = sum_f det[a - o, b - o, c - o] / 6,   c_B = o + sum_f V_f (a + b + c - 3 o) / 4 / V,

  and the second moments ``S = int (x - c_B)(x - c_B)^T dV`` from the tetrahedron
  formula ``int x x^T dV = V_t / 20 (sum_i x_i x_i^T + s s^T)``, ``s = sum_i x_i``
  over its four vertices (Tonon 2004, J. Math. Stat. 1(1)). Their eigenvectors are
  the mesh's principal axes P.
* **Added mass**, from an equivalent body with the mesh's volume and principal axes:

  - a mesh that is a circular cylinder (two equal second moments, the third axis
    its length L = the vertices' extent along it, and ``V = pi r^2 L`` with
    ``r^2 = 4 S_t / V`` from a transverse moment, each to :data:`CYLINDER_TOLERANCE`)
    gets the law of :class:`hydrodynamics.Cylinder` with ``r = sqrt(V / (pi L))``:
    strip theory transversely, the equivalent spheroid axially;
  - every other mesh gets the ellipsoid of the same volume whose semi-axes are
    proportional to those of its inertia ellipsoid (a solid ellipsoid has
    ``S_i = V a_i^2 / 5``): ``a_i = k sqrt(5 S_i / V)``, k such that
    ``4/3 pi a_1 a_2 a_3 = V``, with Lamb's coefficients
    (:func:`hydrodynamics.ellipsoid.ellipsoid_added_mass`). For a box this is
    exactly the equal-volume ellipsoid :class:`hydrodynamics.Cuboid` uses; for a
    sphere, Lamb's ``rho V / 2``.

  The matrix, given in P about c_B, is moved to S's origin
  (:func:`hydrodynamics.spatial.transform_inertia_to`).
* **Drag** by strips along the strip axis e_1 (the cylinder's axis, else the axis of
  largest spread): at each Gauss-Legendre station s the mesh is cut by the plane
  normal to e_1, and the section's projected widths w_2, w_3 along the other two
  principal axes e_2, e_3 are measured. Each station gets a cylinder-like strip
  (``U_perp`` normal to e_1, eq. 40.8) of width ``min(w_2, w_3)`` and, where the
  widths differ, a face strip (eq. 40.5) of width ``|w_2 - w_3|`` pushed along the
  axis that sees the wider side. A flow along e_2 or e_3 then meets exactly the
  section's projected width; a round section gives the cylinder's strips in every
  direction. No drag acts along e_1 (strip theory). Strip reference points are the
  centers of the sections' extents.

Default C_D: 1.1 for a cylinder-like mesh (DNV-RP-C205, smooth cylinder in
cross-flow), 1.05 otherwise (Hoerner 1965, a bluff body face-on); override per link
with ``<drag coefficient>``.

Limits (docs/urdf.md): the shapes of one link do not interact; a concave section's
width is its overall extent (holes and gaps are bridged); the ellipsoid's added
mass is a model, not the potential flow around the actual mesh (for a cube it gives
``C_A = 0.5`` against 0.67 in DNV-RP-C205 Table A-2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.ellipsoid import ellipsoid_added_mass
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.mesh_shells import shell_labels, shell_volumes
from hydrodynamics.quadrature import gauss_legendre
from hydrodynamics.shapes import Cylinder, Shape
from hydrodynamics.spatial import transform_inertia_to

__all__ = ["CYLINDER_TOLERANCE", "MeshSection", "MeshShape", "mesh_volume_properties"]

FloatArray = NDArray[np.float64]

CYLINDER_TOLERANCE = 0.02
"""Relative tolerance with which a mesh is recognized as a circular cylinder."""

_CYLINDER_CD = 1.1
_BLUFF_CD = 1.05


def mesh_volume_properties(
    vertices: FloatArray, faces: NDArray[np.intp]
) -> tuple[float, FloatArray, FloatArray]:
    """Volume, centroid and central second moments of a closed triangle mesh.

    Args:
        vertices: Vertex positions [m], shape (N, 3).
        faces: Vertex indices of each triangle, counter-clockwise seen from outside,
            shape (F, 3).

    Returns:
        ``(V [m^3], c [m] shape (3,), S = int (x - c)(x - c)^T dV [m^5] shape (3, 3))``;
        V is negative when the faces point inward.
    """
    origin = vertices.mean(axis=0)  # a reference point inside the mesh's extent: less round-off
    tri = vertices[faces] - origin  # (F, 3, 3): a, b, c per face
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    vol_t = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    volume = float(vol_t.sum())
    if volume == 0.0:
        return 0.0, origin, np.zeros((3, 3))
    s = a + b + c
    centroid_rel = (vol_t @ s) / (4.0 * volume)
    outer = (np.einsum("fi,fj->fij", a, a) + np.einsum("fi,fj->fij", b, b)
             + np.einsum("fi,fj->fij", c, c) + np.einsum("fi,fj->fij", s, s))
    second_origin = np.einsum("f,fij->ij", vol_t, outer) / 20.0
    second = second_origin - volume * np.outer(centroid_rel, centroid_rel)
    return volume, origin + centroid_rel, 0.5 * (second + second.T)


@dataclass(frozen=True)
class MeshSection:
    """The cuts of a mesh normal to its strip axis at the quadrature stations.

    Attributes:
        s: Station positions along e_1 from the centroid [m], shape (n,).
        weights: Quadrature weights [m], shape (n,).
        widths: Projected widths (w_2, w_3) of each section along e_2, e_3 [m],
            shape (n, 2).
        centers_S: Center of each section's extent in the shape frame S [m],
            shape (n, 3).
    """

    s: FloatArray
    weights: FloatArray
    widths: FloatArray
    centers_S: FloatArray


def _check_shells(vertices: FloatArray, faces: NDArray[np.intp], where: str) -> None:
    """Refuse a mesh one of whose shells faces inward (its volume would be subtracted)."""
    count, labels = shell_labels(faces)
    if count == 1:
        return
    volumes, _ = shell_volumes(vertices, faces, labels, count)
    inward = np.flatnonzero(volumes <= 0.0)
    if len(inward):
        k = int(inward[0])
        raise HydrodynamicsError(
            f"{where}shell {k + 1} of {count} ({int(np.sum(labels == k))} triangles): volume "
            f"{volumes[k]:.6g} m^3: its faces point inward (it would be subtracted); orient "
            "each shell outward (hydrodynamics.mesh_shells.orient_shells)")


@dataclass(frozen=True, eq=False)
class MeshShape(Shape):
    """A closed triangle mesh in its shape frame S (see the module docstring).

    Attributes:
        vertices: Vertex positions in S [m], shape (N, 3).
        faces: Triangles as vertex indices, outward-oriented, shape (F, 3).
        label: Where the mesh came from (a file name), for messages and sources.
        volume_method: How the closed surface was obtained: ``"mesh"`` (the file's
            own surface) or ``"hull"`` (its convex hull, on request).
        notes: ``(quantity, how)`` pairs of what the reader did to the file's surface
            (its unit, its shells), appended to :attr:`sources`.
    """

    vertices: FloatArray
    faces: NDArray[np.intp]
    label: str = "<mesh>"
    volume_method: str = "mesh"
    notes: tuple[tuple[str, str], ...] = ()
    kind: ClassVar[str] = "mesh"
    _props: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        where = f"mesh '{self.label}': "
        try:
            vertices = np.array(self.vertices, dtype=np.float64)
            faces = np.array(self.faces, dtype=np.intp)
        except (TypeError, ValueError) as exc:
            raise HydrodynamicsError(f"{where}vertices and faces must be numeric arrays") from exc
        if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) < 4:
            raise HydrodynamicsError(f"{where}needs at least 4 vertices of 3 coordinates, "
                                     f"got shape {vertices.shape}")
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) < 4:
            raise HydrodynamicsError(f"{where}needs at least 4 triangles, got shape {faces.shape}")
        if not np.all(np.isfinite(vertices)):
            raise HydrodynamicsError(f"{where}has non-finite vertex coordinates")
        if faces.min() < 0 or faces.max() >= len(vertices):
            raise HydrodynamicsError(f"{where}a face refers to a vertex that does not exist")
        volume, centroid, second = mesh_volume_properties(vertices, faces)
        extent = float(np.max(np.ptp(vertices, axis=0)))
        if not math.isfinite(volume) or volume <= 1e-12 * extent**3:
            detail = "its faces point inward" if volume < 0 else "it encloses no volume"
            raise HydrodynamicsError(f"{where}volume {volume:.6g} m^3: {detail}")
        _check_shells(vertices, faces, where)
        for arr in (vertices, faces):
            arr.setflags(write=False)
        object.__setattr__(self, "vertices", vertices)
        object.__setattr__(self, "faces", faces)
        object.__setattr__(self, "notes", tuple((str(q), str(t)) for q, t in self.notes))
        moments, axes = np.linalg.eigh(second)
        if not moments[0] > 0.0:  # round-off of a sheet-like volume: no inertia ellipsoid
            raise HydrodynamicsError(
                f"{where}its second moments of volume are not positive (smallest "
                f"{moments[0]:.3g} m^5 of {moments[-1]:.3g}): it is too thin for its "
                "added mass and drag axes to be inferred; give them in <hydrodynamics>")
        props = self._props
        props.update(volume=volume, centroid=centroid, moments=moments, axes=axes)
        self._classify(props)

    # ------------------------------------------------------------ inference
    def _classify(self, props: dict) -> None:
        volume, centroid = props["volume"], props["centroid"]
        moments, axes = props["moments"], props["axes"]
        tol = CYLINDER_TOLERANCE
        # the distinct eigenvalue of an axisymmetric body is its axis; else the largest spread
        pairs = ((0, (1, 2)), (2, (0, 1)))
        cylinder = None
        for axis_index, (i, j) in pairs:
            m_t = 0.5 * (moments[i] + moments[j])
            if abs(moments[i] - moments[j]) > tol * m_t:
                continue
            e_axis = axes[:, axis_index]
            d = (self.vertices - centroid) @ e_axis
            length = float(d.max() - d.min())
            r2 = 4.0 * m_t / volume
            ok_volume = abs(math.pi * r2 * length / volume - 1.0) <= tol
            ok_length = abs(math.sqrt(12.0 * moments[axis_index] / volume) / length - 1.0) <= tol
            if ok_volume and ok_length:
                cylinder = (axis_index, (i, j), length)
                break
        if cylinder is not None:
            axis_index, (i, j), length = cylinder
            order = [axis_index, i, j]
        else:
            order = [2, 1, 0]  # e_1 the largest spread
        R_SP = axes[:, order]
        if np.linalg.det(R_SP) < 0.0:
            R_SP[:, 2] = -R_SP[:, 2]
        R_SP.setflags(write=False)
        props["R_SP"] = R_SP
        if cylinder is not None:
            radius = math.sqrt(volume / (math.pi * cylinder[2]))
            props["equivalent"] = Cylinder(radius, cylinder[2])
            props["semi_axes"] = None
            object.__setattr__(self, "default_drag_coefficient", _CYLINDER_CD)
        else:
            spread = np.sqrt(5.0 * moments[order] / volume)
            # k^3 = 3 V / (4 pi prod(spread)), in logarithms: no underflow of the product
            k = math.exp((math.log(3.0 * volume / (4.0 * math.pi))
                          - float(np.sum(np.log(spread)))) / 3.0)
            props["equivalent"] = None
            props["semi_axes"] = tuple(float(x) for x in k * spread)
            object.__setattr__(self, "default_drag_coefficient", _BLUFF_CD)

    @property
    def volume(self) -> float:
        """Displaced volume of the closed mesh [m^3] (divergence theorem)."""
        return float(self._props["volume"])

    @property
    def center_of_buoyancy(self) -> FloatArray:
        """Centroid of the enclosed volume in S [m], shape (3,)."""
        return self._props["centroid"].copy()

    @property
    def principal_axes_S(self) -> FloatArray:
        """R_SP: the principal axes (e_1 the strip axis, e_2, e_3) as columns in S, (3, 3)."""
        return self._props["R_SP"].copy()

    @property
    def equivalent_cylinder(self) -> Cylinder | None:
        """The cylinder the mesh was recognized as (axis e_1), or None."""
        return self._props["equivalent"]

    @property
    def equivalent_semi_axes(self) -> tuple[float, float, float] | None:
        """Semi-axes along (e_1, e_2, e_3) of the equal-volume ellipsoid [m], or None."""
        return self._props["semi_axes"]

    @property
    def projected_areas(self) -> FloatArray:
        """Frontal areas along S's x, y, z [m^2], shape (3,).

        Half the sum of the faces' absolute projected areas: exact for a convex
        mesh, an upper bound otherwise.
        """
        tri = self.vertices[self.faces]
        normals = 0.5 * np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        return 0.5 * np.abs(normals).sum(axis=0)

    def added_mass(self, rho: float) -> FloatArray:
        """Added mass of the equivalent body about S's origin in S axes, shape (6, 6).

        Args:
            rho: Fluid density [kg/m^3].
        """
        R_SP = self._props["R_SP"]
        cyl = self._props["equivalent"]
        if cyl is not None:
            # the Cylinder's axis is its z; P's e_1 is the axis: P axes (e_2, e_3, e_1)
            R_SC = R_SP[:, [1, 2, 0]]
            M_C = cyl.added_mass(rho)
        else:
            a1, a2, a3 = self._props["semi_axes"]
            R_SC = R_SP
            M_C = ellipsoid_added_mass(a1, a2, a3, rho)
        return transform_inertia_to(M_C, R_SC, self._props["centroid"])

    def sections(self, order: int) -> MeshSection:
        """Cut the mesh normal to e_1 at ``order`` Gauss-Legendre stations.

        Args:
            order: Number of stations, >= 1.

        Returns:
            The sections; a station that cuts no face (a gap in a concave mesh)
            has zero widths.
        """
        R_SP = self._props["R_SP"]
        centroid = self._props["centroid"]
        local = (self.vertices - centroid) @ R_SP  # coordinates along e_1, e_2, e_3
        d = local[:, 0]
        s, w = gauss_legendre(order, float(d.min()), float(d.max()))
        edges = np.concatenate([self.faces[:, [0, 1]], self.faces[:, [1, 2]],
                                self.faces[:, [2, 0]]])
        da, db = d[edges[:, 0]], d[edges[:, 1]]
        widths = np.zeros((order, 2))
        centers = np.zeros((order, 3))
        for k, sk in enumerate(s):
            crossing = ((da - sk) * (db - sk) <= 0.0) & (da != db)
            ia, ib = edges[crossing, 0], edges[crossing, 1]
            t = ((sk - da[crossing]) / (db[crossing] - da[crossing]))[:, None]
            points = local[ia, 1:] + t * (local[ib, 1:] - local[ia, 1:])
            mid = np.zeros(2)
            if len(points):
                lo, hi = points.min(axis=0), points.max(axis=0)
                widths[k] = hi - lo
                mid = 0.5 * (lo + hi)
            centers[k] = centroid + R_SP @ np.array([sk, mid[0], mid[1]])
        return MeshSection(s, w, widths, centers)

    @property
    def sources(self) -> tuple[tuple[str, str], ...]:
        """(quantity, how it was obtained) pairs, for ``uvms info`` and docs."""
        p = self._props
        surface = ("the convex hull of" if self.volume_method == "hull" else "the closed")
        n = len(self.faces)
        out = [
            ("volume", f"{p['volume']:.6g} m^3: divergence theorem over {surface} mesh "
                       f"'{self.label}' ({n} triangles)"),
            ("center of buoyancy", "centroid of the enclosed volume, "
             + " ".join(f"{x:.4g}" for x in p["centroid"]) + " m in the mesh frame"),
        ]
        cyl = p["equivalent"]
        if cyl is not None:
            out.append(("added mass", f"mesh recognized as a cylinder r {cyl.radius:.4g} m, "
                                      f"L {cyl.length:.4g} m (to {CYLINDER_TOLERANCE:.0%}): "
                                      "strip theory transversely, Lamb's spheroid axially"))
        else:
            a = p["semi_axes"]
            out.append(("added mass", "equal-volume ellipsoid of the mesh's inertia, semi-axes "
                        + " ".join(f"{x:.4g}" for x in a) + " m: Lamb's coefficients (Imlay 1961)"))
        out.append(("drag", f"strips along the principal axis e_1 with the sections' projected "
                            f"widths; default C_D {self.default_drag_coefficient:g}"))
        return tuple(out) + self.notes

    @staticmethod
    def from_arrays(vertices: ArrayLike, faces: ArrayLike, label: str = "<mesh>",
                    volume_method: str = "mesh") -> MeshShape:
        """Build from array-likes (a convenience for tests and loaders)."""
        return MeshShape(np.asarray(vertices), np.asarray(faces), label, volume_method)
