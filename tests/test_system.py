"""The facade's seams (issue 28): UVMS over public parts, no rollout on the model, no circles.

The reference path, the thruster geometry and the batch checks are modules with public
interfaces; UVMS delegates to them and its callers (sim, control, benchmarks) use those
interfaces, not its private attributes.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np

from uvms_pin import UVMS
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.dynamics.reference import ReferenceDynamics

ROOT = Path(__file__).resolve().parents[1]


def _state(uvms: UVMS, seed: int = 3):
    rng = np.random.default_rng(seed)
    q = uvms.neutral()
    q[7:] += 0.2 * rng.normal(size=uvms.nv - 6)
    return q, 0.3 * rng.normal(size=uvms.nv), rng.normal(size=uvms.nv)


def test_the_public_parts_are_the_ones_the_methods_use(bundled):
    assert isinstance(bundled.core, FastDynamics)
    assert isinstance(bundled.reference, ReferenceDynamics)
    assert bundled.body_arrays.n == len(bundled.bodies)
    q, v, a = _state(bundled)
    # the reference path with the caller's own data equals the method, bit for bit
    data = bundled.model.createData()
    M, h, forces = bundled.reference.terms(data, q, v, a)
    M2, h2, forces2 = bundled.reference_terms(q, v, a)
    np.testing.assert_array_equal(M, M2)
    np.testing.assert_array_equal(h, h2)
    for term in forces:
        np.testing.assert_array_equal(forces[term], forces2[term])
    np.testing.assert_array_equal(bundled.reference.potential_energy(data, q),
                                  bundled.potential_energy(q))
    # and agrees with the compiled core
    np.testing.assert_allclose(h, bundled.nonlinear_effects(q, v), rtol=1e-9, atol=1e-9)


def test_rollout_is_a_function_of_the_simulation_not_a_method_of_the_model():
    from uvms_pin import sim

    assert not hasattr(UVMS, "rollout")
    assert callable(sim.rollout)
    # the model layer imports nothing of the simulation layer
    tree = ast.parse((ROOT / "uvms_pin" / "system.py").read_text())
    imported = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    imported += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    assert not [m for m in imported if m.startswith("uvms_pin.sim")]


def test_no_module_outside_system_reaches_into_its_private_attributes():
    # a system object's private attribute (uvms._x, self.uvms._x), or the old names
    reach = re.compile(r"(?<![\w.])(uvms|u|self\.uvms)\._[a-z]\w*|\._fast\b|"
                       r"\._thruster_table\b|\._batch(_pair|_status|_configurations)?\(")
    found = []
    for folder in ("uvms_pin", "sims", "benchmarks"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            if path.name == "system.py" and path.parent.name == "uvms_pin":
                continue
            for k, line in enumerate(path.read_text().splitlines(), 1):
                if reach.search(line):
                    found.append(f"{path.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not found, found
