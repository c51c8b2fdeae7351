"""Summarize a mutmut run over hydrodynamics/: score, and every survivor by kind of change.

Run after ``mutmut run`` from the repository root (docs/testing.md)::

    python .ci/mutation_report.py            # markdown on stdout

It reads ``mutmut results --all true`` and the mutated sources under ``mutants/`` and puts
each surviving mutant in one class, from its one-line change:

* ``einsum-case``: the subscripts of an ``np.einsum`` changed case only (``"ij,ij->i"`` to
  ``"IJ,IJ->I"``): the same contraction, an equivalent mutant;
* ``float-conversion``: ``dtype=np.float64`` removed or set to None in an input conversion
  whose value then enters only float arithmetic (integer input is tested, see
  tests/hydro/test_laws.py): equivalent for every numeric input;
* ``tolerance-boundary``: ``>`` to ``>=`` (or ``<`` to ``<=``) against a tolerance or a
  scale (a product with a small constant): differs only when the two sides are exactly
  equal, equivalent in floating point practice;
* ``argued``: shown equivalent one by one (:data:`ARGUED`);
* anything else is not equivalent and counts against the score.

The score printed is killed / (killed + surviving non-equivalent), over the mutants that
some selected test covers ("no tests" mutants are listed apart).
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EQUIVALENT = ("einsum-case", "float-conversion", "tolerance-boundary", "argued")

#: Survivors shown equivalent by an argument (this run's mutant names; a change of the
#: source renumbers them, and the report then lists them as not equivalent again).
ARGUED = {
    "hydrodynamics.drag.x__cuboid__mutmut_84":
        "meshgrid 'xy' instead of 'ij' on the face grid: point (s_j, t_i) gets weight "
        "ws_i wt_j = (L_a L_c / 4) w_i w_j, which is its own weight, since both directions use "
        "the same Gauss-Legendre order",
    "hydrodynamics.drag.x__cuboid__mutmut_88":
        "the face grid mirrored in t: Gauss-Legendre nodes and weights are symmetric, so the "
        "set of (point, weight) pairs is the same",
    "hydrodynamics.coriolis.x_coriolis_matrix__mutmut_21":
        "skew(p[:4]) reads the first three entries only, those of skew(p[:3])",
    "hydrodynamics.coriolis.x_coriolis_matrix__mutmut_27":
        "skew(p[:4]) reads the first three entries only, those of skew(p[:3])",
    "hydrodynamics.line_drag.x_segment_integrals__mutmut_60":
        "numpy's reshape takes any negative size as the unknown one: (-2, 2) is (-1, 2)",
    "hydrodynamics.drag.x_drag_wrenches__mutmut_27":
        "astype(None) is astype(float64)",
    "hydrodynamics._checks.x_damping_matrix__mutmut_21":
        "numpy's reshape takes any negative size as the unknown one: -2 is -1",
    "hydrodynamics._checks.x_finite_vector__mutmut_9":
        "numpy's reshape takes any negative size as the unknown one: -2 is -1",
    "hydrodynamics._checks.x_non_negative__mutmut_1":
        "the default of `where`: every caller (Fluid, LumpedLoad) passes its own",
    "hydrodynamics._checks.x_quadratic_damping_matrix__mutmut_6":
        "dissipative=None is false like False",
    "hydrodynamics._checks.x_rotation_matrix__mutmut_27":
        "det <= 0 for < 0 after the orthogonality check: an orthogonal matrix has det +-1",
    "hydrodynamics.body.x__add_lumped_volumes__mutmut_14":
        "sum's start: the loads are not empty here (returned before), and 0 + array is the "
        "array",
    "hydrodynamics.body.xǁHydroOverrideǁ__post_init____mutmut_140":
        "dissipative=None is false like False",
    "hydrodynamics.drag.x_shape_strips__mutmut_35":
        "gauss_legendre here only validates the order; its nodes are not used",
    "hydrodynamics.drag.x_shape_strips__mutmut_36":
        "gauss_legendre here only validates the order; its nodes are not used",
    "hydrodynamics.drag.x_shape_strips__mutmut_81":
        "the sphere's strip is a whole-vector one (alpha 1, beta 0): its direction is unused",
    "hydrodynamics.drag.x_shape_strips__mutmut_82":
        "the sphere's strip is a whole-vector one (alpha 1, beta 0): its direction is unused",
    "hydrodynamics.drag.x_shape_strips__mutmut_83":
        "the sphere's strip is a whole-vector one (alpha 1, beta 0): its direction is unused",
    "hydrodynamics.line_drag.x_signed_square_moments__mutmut_45":
        "alpha >= 0 for > 0 where |alpha| >= |beta| h: alpha = 0 means beta = 0, both give 0",
    "hydrodynamics.line_drag.x_signed_square_moments__mutmut_47":
        "alpha <= 0 for < 0 where |alpha| >= |beta| h: alpha = 0 means beta = 0, both give 0",
    "hydrodynamics.line_drag.x_signed_square_moments__mutmut_48":
        "alpha < 1 for < 0 after the branch alpha > 0: only alpha = 0 differs, which gives 0",
    "hydrodynamics.line_drag.x_signed_square_moments__mutmut_67":
        "beta >= 0 for > 0 where the root is inside the segment: beta is not 0 there",
    "hydrodynamics.line_drag.xǁSegmentSetǁ__post_init____mutmut_7":
        "n of a c_L that is not 2-D: the shape check of c_L itself fails for any n",
    "hydrodynamics.line_drag.xǁSegmentSetǁ__post_init____mutmut_8":
        "n of a c_L that is not 2-D: the shape check of c_L itself fails for any n",
    "hydrodynamics.conventions.x_quaternion_to_matrix__mutmut_24":
        "> for >= at the norm tolerance 1e-6: differs only at |n - 1| = 1e-6 exactly",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ__post_init____mutmut_58":
        "<= for < at the flat-mesh tolerance: differs only at volume = 1e-12 extent^3 exactly",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_26":
        "> for >= at the tolerance tol * m_t: differs only at exact equality",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_46":
        "<= for < at the tolerance: differs only at exact equality",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_56":
        "<= for < at the tolerance: differs only at exact equality",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_69":
        "det <= 0 for < 0 of eigh's orthogonal eigenvectors: their det is +-1",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_75":
        "the principal axes are never handed out (principal_axes_S returns a copy)",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_76":
        "the principal axes are never handed out (principal_axes_S returns a copy)",
    "hydrodynamics.drag.x__mesh__mutmut_45":
        "> for >= at the width resolution: differs only at exact equality",
    "hydrodynamics.ellipsoid.x__rotational__mutmut_4":
        "<= for < at the spheroid tolerance: differs only at exact equality",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_107":
        "a constant factor on all spreads (V^2): k rescales them to the mesh's volume",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_109":
        "a constant factor on all spreads (sqrt(6/5)): k rescales them to the mesh's volume",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁ_classify__mutmut_31":
        "the length is max - min of d: a shift of every d by centroid . e cancels",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁfrom_arrays__mutmut_12":
        "volume_method omitted: MeshShape's default is from_arrays' default, 'mesh'",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁsections__mutmut_62":
        "a third entry of mid is never read",
    "hydrodynamics.mesh_shape.xǁMeshShapeǁsections__mutmut_40":
        "the quotient has the product's sign; they differ only where a vertex lies exactly "
        "on a station (a zero denominator)",
    "hydrodynamics.conventions.x_matrix_to_quaternion__mutmut_165":
        "the quaternion is unit by construction to round-off: dividing or multiplying by "
        "its norm differs by about 1e-16",
}


def results() -> dict[str, str]:
    """Mutant name -> status (killed, survived, no tests, timeout, ...)."""
    text = subprocess.run([sys.executable, "-m", "mutmut", "results", "--all", "true"],
                          cwd=ROOT, check=True, capture_output=True, text=True).stdout
    out = {}
    for line in text.splitlines():
        name, _, status = line.strip().rpartition(": ")
        if name:
            out[name] = status
    return out


_SOURCES: dict[Path, dict[str, str]] = {}


def functions(path: Path) -> dict[str, str]:
    """The source of each function of a mutated module, by function name (cached)."""
    if path not in _SOURCES:
        source = path.read_text(encoding="utf-8")
        lines = source.splitlines()
        _SOURCES[path] = {node.name: "\n".join(lines[node.lineno - 1:node.end_lineno])
                          for node in ast.walk(ast.parse(source))
                          if isinstance(node, ast.FunctionDef)}
    return _SOURCES[path]


def change(name: str) -> tuple[str, str]:
    """The first changed line of a mutant: (original, mutated)."""
    module, _, function = name.rpartition(".")
    base = function.rsplit("__mutmut_", 1)[0]
    found = functions(ROOT / "mutants" / (module.replace(".", "/") + ".py"))
    original = found[base + "__mutmut_orig"].replace(base + "__mutmut_orig", "f").splitlines()
    mutated = found[function].replace(function, "f").splitlines()
    for a, b in zip(original, mutated):
        if a != b:
            return a.strip(), b.strip()
    return "", ""


def classify(name: str, original: str, mutated: str) -> str:
    """The class of a surviving mutant, from its one-line change (see the module doc)."""
    if name in ARGUED:
        return "argued"
    if "einsum" in original and original.lower() == mutated.lower():
        return "einsum-case"
    if "dtype=np.float64" in original and ("dtype=None" in mutated
                                           or mutated.count("dtype=") < original.count("dtype=")):
        return "float-conversion"
    for strict, loose in ((">", ">="), ("<", "<=")):
        if (f" {strict} " in original and original.replace(f" {strict} ", f" {loose} ", 1)
                == mutated and re.search(r"\d(e-\d+)?\s*\*\s*\w", original)):
            return "tolerance-boundary"
    return "not equivalent"


def main() -> int:
    """Print the score and every survivor by class, as markdown."""
    status = results()
    survivors = defaultdict(list)
    for name, state in sorted(status.items()):
        if state == "survived":
            original, mutated = change(name)
            survivors[classify(name, original, mutated)].append((name, original, mutated))
    killed = sum(1 for s in status.values() if s == "killed")
    equivalent = sum(len(survivors[k]) for k in EQUIVALENT)
    alive = len(survivors["not equivalent"])
    counts = defaultdict(int)
    for state in status.values():
        counts[state] += 1
    print(f"mutants: {len(status)}; " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    print(f"surviving equivalent: {equivalent}; surviving not equivalent: {alive}")
    if killed + alive:
        print(f"score: {killed} / {killed + alive} = {100 * killed / (killed + alive):.1f} % "
              "of the covered non-equivalent mutants killed")
    for kind in (*EQUIVALENT, "not equivalent"):
        print(f"\n### {kind} ({len(survivors[kind])})\n")
        for name, original, mutated in survivors[kind]:
            why = f" ({ARGUED[name]})" if name in ARGUED else ""
            print(f"- `{name}`: `{original}` -> `{mutated}`{why}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
