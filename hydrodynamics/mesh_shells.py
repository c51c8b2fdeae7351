r"""The shells of a closed triangle mesh: each turned outward, nested ones set apart.

A mesh file often holds several closed surfaces (shells: the connected components of
its faces through shared edges), and a modeller's tool may write some of them facing
inward (DAVE's wave glider, issue #33; the bottom plate of UUV Simulator's RexROV
STL). The divergence theorem then subtracts an inward shell instead of adding it: the
whole mesh's signed volume is wrong, and its second moments may not be positive.
:func:`orient_shells` decides per shell:

* **Orientation.** Each shell's signed volume ``V_k = sum_f det[a - o, b - o, c - o] / 6``
  (o the mean of its faces' corners) must be positive; a shell with ``V_k < 0`` has its faces
  turned (their vertex order reversed).
* **Flat shells.** A shell with ``|V_k| <= 1e-12 * (its largest bounding-box side)^3``
  encloses no volume (a sheet, a line); it is set apart.
* **Nested shells.** A shell that lies inside another (no sampled point outside it)
  is not wetted: water reaches only the outer surface, so the displaced volume is the
  volume the outer shells enclose, whatever an inner shell is (a cavity written facing
  inward, or a solid part inside a housing, written facing outward). Nested shells are
  set apart (they add nothing and subtract nothing), and so are their vertices.
* **Overlapping shells.** Two outer shells, one with sampled points inside the other
  (and some outside, else it is nested), overlap: the sum of their volumes counts
  the common part twice. They are kept and reported with an estimate of the common
  volume (the fraction of an :data:`OVERLAP_GRID`^3 grid over their bounding boxes'
  overlap that lies inside both); the reader warns when it exceeds
  :data:`OVERLAP_WARNING` of the mesh's volume. The union is not computed here (CAD
  meshes often touch or overlap by a hair: the UR5's by 1e-6 of their volume).

"Inside" is the generalized winding number of the point with respect to the oriented
shell, the sum of the solid angles of its triangles over 4 pi (van Oosterom and
Strackee 1983, IEEE Trans. Biomed. Eng. 30(2)): 1 inside, 0 outside, 1/2 on a face.
A point counts as inside above 3/4 and outside below 1/4 (a point on the other shell's
surface is neither). Up to :data:`CONTAINMENT_SAMPLES` vertices and as many triangle
centroids of a shell are tested, evenly spread over its lists; two shells that cross
without one of these points of either inside the other are not detected as overlapping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from hydrodynamics.errors import HydrodynamicsError

__all__ = ["CONTAINMENT_SAMPLES", "FLAT_VOLUME", "OVERLAP_GRID", "OVERLAP_WARNING",
           "MeshShells", "orient_shells", "shell_labels", "shell_volumes", "winding_numbers"]

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]

CONTAINMENT_SAMPLES = 64
"""Most vertices, and most triangle centroids, of a shell tested against another shell."""

FLAT_VOLUME = 1e-12
"""A shell whose |volume| is at most this times its largest side cubed encloses none."""

OVERLAP_GRID = 8
"""Grid points per side with which the volume two overlapping shells share is estimated."""

OVERLAP_WARNING = 0.01
"""Shared volume, as a fraction of the mesh's, above which the reader warns."""

_CHUNK = 2_000_000  # point-triangle pairs evaluated at once by winding_numbers


def _edge_keys(faces: IndexArray) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Each face's three edges as integers: undirected (sorted ends) and directed."""
    ends = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).astype(np.int64)
    n = int(ends.max()) + 1
    low, high = ends.min(axis=1), ends.max(axis=1)
    return low * n + high, ends[:, 0] * n + ends[:, 1]


def shell_labels(faces: IndexArray) -> tuple[int, IndexArray]:
    """The shells of a mesh: its faces connected through shared edges.

    Args:
        faces: Vertex indices of each triangle, shape (F, 3).

    Returns:
        ``(n, labels)``: the number of shells and the shell of each face (0 to n - 1,
        numbered in the order of their first faces), shape (F,).
    """
    n_faces = len(faces)
    undirected, _ = _edge_keys(faces)
    _, edge_ids = np.unique(undirected, return_inverse=True)
    rows = np.repeat(np.arange(n_faces), 3)
    size = n_faces + int(edge_ids.max()) + 1
    graph = coo_matrix((np.ones(len(rows)), (rows, n_faces + edge_ids.reshape(-1))),
                       shape=(size, size))
    _, labels = connected_components(graph, directed=False)
    _, first, inverse = np.unique(labels[:n_faces], return_index=True, return_inverse=True)
    rank = np.argsort(np.argsort(first))  # shell 0 holds face 0, and so on
    return len(first), rank[inverse.reshape(-1)].astype(np.intp)


def shell_volumes(vertices: FloatArray, faces: IndexArray, labels: IndexArray,
                  count: int) -> tuple[FloatArray, FloatArray]:
    """Signed volume and largest bounding-box side of each shell.

    Args:
        vertices: Vertex positions [m], shape (N, 3).
        faces: Triangles, shape (F, 3).
        labels: Shell of each face (:func:`shell_labels`), shape (F,).
        count: Number of shells.

    Returns:
        ``(V [m^3], side [m])``, each of shape (count,); V < 0 for an inward shell.
        Each shell's tetrahedra are taken from the mean of its corners (less round-off).
    """
    tri = vertices[faces]  # (F, 3, 3)
    per_shell = np.bincount(labels, minlength=count).astype(np.float64) * 3.0
    origin = np.stack([np.bincount(labels, weights=tri[:, :, i].sum(axis=1), minlength=count)
                       for i in range(3)], axis=1) / per_shell[:, None]
    rel = tri - origin[labels][:, None, :]
    det = np.einsum("ij,ij->i", rel[:, 0], np.cross(rel[:, 1], rel[:, 2]))
    volumes = np.bincount(labels, weights=det, minlength=count) / 6.0
    order = np.argsort(labels, kind="stable")
    starts = np.concatenate([[0], np.cumsum(np.bincount(labels, minlength=count))[:-1]])
    corners = tri[order]
    lo = np.minimum.reduceat(corners.min(axis=1), starts, axis=0)
    hi = np.maximum.reduceat(corners.max(axis=1), starts, axis=0)
    return volumes, np.max(hi - lo, axis=1)


def winding_numbers(points: FloatArray, triangles: FloatArray) -> FloatArray:
    """Generalized winding numbers of points with respect to a closed oriented surface.

    Args:
        points: Query points [m], shape (n, 3).
        triangles: The surface's triangles, counter-clockwise seen from outside,
            shape (F, 3, 3) [m].

    Returns:
        Sum of the triangles' signed solid angles over 4 pi, shape (n,): about 1 inside,
        0 outside (van Oosterom and Strackee 1983).
    """
    out = np.empty(len(points))
    step = max(1, _CHUNK // max(1, len(triangles)))
    for start in range(0, len(points), step):
        p = points[start:start + step, None, None, :]
        r = triangles[None, :, :, :] - p  # (n, F, 3 corners, 3)
        a, b, c = r[:, :, 0], r[:, :, 1], r[:, :, 2]
        la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
        det = np.einsum("nfi,nfi->nf", a, np.cross(b, c))
        dot = (la * lb * lc + np.einsum("nfi,nfi->nf", a, b) * lc
               + np.einsum("nfi,nfi->nf", b, c) * la + np.einsum("nfi,nfi->nf", c, a) * lb)
        out[start:start + step] = 2.0 * np.arctan2(det, dot).sum(axis=1) / (4.0 * math.pi)
    return out


@dataclass(frozen=True)
class MeshShells:
    """What :func:`orient_shells` found and kept (shells numbered from 1, by first face).

    Attributes:
        vertices: Vertices of the kept shells [m], shape (N', 3).
        faces: Faces of the kept (outer) shells, each shell outward, shape (F', 3).
        count: Shells in the mesh.
        triangles: Triangles of each shell, shape (count,).
        turned: Shells whose faces were turned outward.
        flat: Shells that enclose no volume (set apart).
        nested: ``(shell, container)`` pairs: a shell inside another (set apart).
        overlapping: Pairs of kept shells that overlap (kept; counted twice).
        volume: Sum of the kept shells' volumes [m^3].
        common_volume: Estimated volume the overlapping pairs share, counted twice in
            ``volume`` [m^3] (:data:`OVERLAP_GRID` points per side of each pair's
            common bounding box).
    """

    vertices: FloatArray
    faces: IndexArray
    count: int
    triangles: tuple[int, ...]
    turned: tuple[int, ...] = ()
    flat: tuple[int, ...] = ()
    nested: tuple[tuple[int, int], ...] = ()
    overlapping: tuple[tuple[int, int], ...] = ()
    volume: float = 0.0
    common_volume: float = 0.0

    @property
    def overlap_matters(self) -> bool:
        """The shared volume exceeds :data:`OVERLAP_WARNING` of the volume."""
        return self.common_volume > OVERLAP_WARNING * self.volume

    @property
    def overlap_text(self) -> str | None:
        """The overlapping pairs in words, or None."""
        if not self.overlapping:
            return None
        pairs = ", ".join(f"{i}-{j}" for i, j in self.overlapping)
        if self.common_volume == 0.0:
            return (f"shells {pairs} overlap: the common part, counted twice, is too small for "
                    f"a {OVERLAP_GRID}^3 grid to show")
        return (f"shells {pairs} overlap: about {self.common_volume:.3g} m^3 "
                f"({100.0 * self.common_volume / self.volume:.2g} % of {self.volume:.6g} m^3, "
                f"on a {OVERLAP_GRID}^3 grid) is counted twice")

    @property
    def summary(self) -> str | None:
        """One line for ``uvms info``, or None for one shell that needed nothing."""
        if self.count == 1 and not self.turned:
            return None
        nested = dict(self.nested)
        parts = [f"{self.count} closed shell" + ("s" if self.count > 1 else "")
                 + ", each oriented outward on its own"]
        turned = [k for k in self.turned if k not in nested]
        if turned:
            parts.append(f"{_shells(turned)} turned outward (faced inward)")
        if self.flat:
            parts.append(f"{_shells(self.flat)} enclose"
                         + ("s" if len(self.flat) == 1 else "") + " no volume: not counted")
        for k, c in self.nested:
            kind = "a cavity facing inward" if k in self.turned else "facing outward"
            parts.append(f"shell {k} ({self.triangles[k - 1]} triangles, {kind}) lies inside "
                         f"shell {c}: not wetted, not counted")
        if self.overlap_text:
            parts.append(self.overlap_text)
        return "; ".join(parts)


def _shells(numbers: tuple[int, ...] | list[int]) -> str:
    return ("shell " if len(numbers) == 1 else "shells ") + ", ".join(map(str, numbers))


def _spread(n: int) -> IndexArray:
    """Up to CONTAINMENT_SAMPLES indices spread evenly over range(n)."""
    if n <= CONTAINMENT_SAMPLES:
        return np.arange(n)
    return np.linspace(0, n - 1, CONTAINMENT_SAMPLES).astype(np.intp)


def _samples(vertices: FloatArray, faces: IndexArray) -> FloatArray:
    """Points of a shell's surface: some of its vertices and some triangle centroids."""
    used = np.unique(faces)
    centroids = vertices[faces[_spread(len(faces))]].mean(axis=1)
    return np.concatenate([vertices[used[_spread(len(used))]], centroids])


def _inside_outside(points: FloatArray, triangles: FloatArray) -> tuple[int, int]:
    w = winding_numbers(points, triangles)
    return int(np.sum(w > 0.75)), int(np.sum(w < 0.25))


def _relations(vertices: FloatArray, shells: list[IndexArray], solid: list[int]
               ) -> tuple[dict[int, int], list[tuple[int, int]]]:
    """Nesting (shell -> its container) and overlapping pairs among the solid shells.

    Only shells whose bounding boxes meet are compared (a sweep along x).
    """
    lo = np.array([vertices[shells[k]].reshape(-1, 3).min(axis=0) for k in solid])
    hi = np.array([vertices[shells[k]].reshape(-1, 3).max(axis=0) for k in solid])
    tol = 1e-9 * float(np.max(hi - lo))
    order = np.argsort(lo[:, 0], kind="stable")
    met = []
    for pos, a in enumerate(order):
        for b in order[pos + 1:]:
            if lo[b, 0] > hi[a, 0] + tol:
                break  # sorted by lower x: no later shell reaches shell a
            if not (np.any(lo[a] > hi[b] + tol) or np.any(lo[b] > hi[a] + tol)):
                met.append(tuple(sorted((solid[a], solid[b]))))
    nested: dict[int, int] = {}
    inside: list[tuple[int, int, bool]] = []
    for i, j in sorted(met):
        j_in, j_out = _inside_outside(_samples(vertices, shells[j]), vertices[shells[i]])
        i_in, i_out = _inside_outside(_samples(vertices, shells[i]), vertices[shells[j]])
        if j_out == 0 and j not in nested:
            nested[j] = i
        elif i_out == 0 and i not in nested:
            nested[i] = j
        inside.append((i, j, bool(j_in or i_in)))
    overlapping = [(i, j) for i, j, some in inside
                   if some and i not in nested and j not in nested]
    return nested, overlapping


def _common_volume(vertices: FloatArray, shell_i: IndexArray, shell_j: IndexArray) -> float:
    """The volume two shells share [m^3], from a grid over their bounding boxes' overlap."""
    tri_i, tri_j = vertices[shell_i], vertices[shell_j]
    lo = np.maximum(tri_i.reshape(-1, 3).min(axis=0), tri_j.reshape(-1, 3).min(axis=0))
    hi = np.minimum(tri_i.reshape(-1, 3).max(axis=0), tri_j.reshape(-1, 3).max(axis=0))
    if np.any(hi <= lo):
        return 0.0
    ticks = (np.arange(OVERLAP_GRID) + 0.5) / OVERLAP_GRID
    axes = [lo[k] + ticks * (hi[k] - lo[k]) for k in range(3)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    both = (winding_numbers(points, tri_i) > 0.5) & (winding_numbers(points, tri_j) > 0.5)
    return float(np.prod(hi - lo)) * float(np.mean(both))


def orient_shells(vertices: FloatArray, faces: IndexArray) -> MeshShells:
    """Turn each shell of a closed mesh outward and set apart flat and nested ones.

    Args:
        vertices: Vertex positions [m], shape (N, 3), finite.
        faces: Triangles, shape (F, 3); every edge shared by exactly two faces that
            run it in opposite directions (a closed, consistently wound surface, as
            trimesh's ``fix_winding`` leaves a watertight mesh).

    Returns:
        The kept shells (outward, vertices renumbered) and what was done.

    Raises:
        HydrodynamicsError: when the faces are not a closed, consistently wound
            surface, or no shell encloses a volume.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.intp)
    undirected, directed = _edge_keys(faces)
    _, counts = np.unique(undirected, return_counts=True)
    if np.any(counts != 2) or len(np.unique(directed)) != len(directed):
        raise HydrodynamicsError("its faces are not a closed, consistently wound surface "
                                 f"({int(np.sum(counts != 2))} edges not shared by exactly "
                                 "two faces)")
    count, labels = shell_labels(faces)
    volumes, sides = shell_volumes(vertices, faces, labels, count)
    order = np.argsort(labels, kind="stable")
    shells = np.split(faces[order], np.cumsum(np.bincount(labels, minlength=count))[:-1])
    flat = [k for k in range(count) if abs(volumes[k]) <= FLAT_VOLUME * sides[k] ** 3]
    apart = set(flat)
    solid = [k for k in range(count) if k not in apart]
    if not solid:
        raise HydrodynamicsError(f"none of its {count} shells encloses a volume (volumes "
                                 + ", ".join(f"{v:.3g}" for v in volumes[:5])
                                 + (", ..." if count > 5 else "") + " m^3)")
    turned = [k for k in solid if volumes[k] < 0.0]
    for k in turned:
        shells[k] = shells[k][:, ::-1]
    nested, overlapping = _relations(vertices, shells, solid)
    kept_shells = [k for k in solid if k not in nested]
    kept = np.concatenate([shells[k] for k in kept_shells])
    used, renumbered = np.unique(kept, return_inverse=True)
    return MeshShells(
        vertices=vertices[used],
        faces=renumbered.reshape(-1, 3).astype(np.intp),
        count=count,
        triangles=tuple(len(s) for s in shells),
        turned=tuple(k + 1 for k in turned),
        flat=tuple(k + 1 for k in flat),
        nested=tuple((k + 1, c + 1) for k, c in sorted(nested.items())),
        overlapping=tuple((i + 1, j + 1) for i, j in overlapping),
        volume=float(np.sum(np.abs(volumes[kept_shells]))),
        common_volume=sum(_common_volume(vertices, shells[i], shells[j])
                          for i, j in overlapping),
    )
