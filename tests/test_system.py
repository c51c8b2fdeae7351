"""The facade's seams (issue 28): UVMS over public parts, no rollout on the model, no circles.

The reference path, the thruster geometry and the batch checks are modules with public
interfaces; UVMS delegates to them and its callers (sim, control, benchmarks) use those
interfaces, not its private attributes.
"""

from __future__ import annotations

import ast
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, StateError
from uvms_pin.description.thruster_layouts import paper_four_thrusters
from uvms_pin.dynamics.batch import check_configurations, check_rows, check_states
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.dynamics.reference import ReferenceDynamics
from uvms_pin.model.thruster_geometry import ThrusterGeometry, tau_from_resultant
from uvms_pin.urdf import bundled_urdf_path
from uvms_pin.urdf.thrusters import thruster_xml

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


def test_a_thruster_on_an_arm_link_makes_b_depend_on_q_and_its_fext_give_b_f():
    text = bundled_urdf_path().read_text()
    specs = [paper_four_thrusters()[0].with_link("elbow_link"), paper_four_thrusters()[1]]
    xml = "\n".join(ET.tostring(thruster_xml(s), encoding="unicode") for s in specs)
    uvms = UVMS.from_urdf_text(text.replace("</robot>", xml + "\n</robot>"))
    geometry = uvms.thruster_geometry
    assert geometry is uvms.thruster_geometry  # built once
    assert geometry.depends_on_configuration and geometry.constant_matrix is None
    q, _, _ = _state(uvms)
    f = np.array([12.0, -7.0])
    B = geometry.generalized_matrix(uvms.model.createData(), q)
    np.testing.assert_array_equal(B, uvms.thruster_generalized_matrix(q))
    # rnea(q, 0, 0, fext) = g(q) - B(q) f (the principle of virtual work)
    model = uvms.model
    data = model.createData()
    zeros = np.zeros(uvms.nv)
    rnea = pin.rnea(model, data, q, zeros, zeros, geometry.external_forces(f))
    gravity = pin.computeGeneralizedGravity(model, data, q)
    np.testing.assert_allclose(gravity - rnea, B @ f, rtol=1e-12, atol=1e-12)


def test_vehicle_thrusters_give_a_constant_matrix():
    uvms = UVMS.from_urdf(bundled_urdf_path("bluerov2_heavy_alpha5"))
    geometry = ThrusterGeometry(uvms.model, uvms.thrusters)
    assert not geometry.depends_on_configuration
    q, _, _ = _state(uvms)
    np.testing.assert_array_equal(geometry.generalized_matrix(uvms.model.createData(), q),
                                  geometry.constant_matrix)
    assert not ThrusterGeometry(uvms.model, ()).depends_on_configuration


def test_tau_from_resultant_names_the_joint_count():
    tau = tau_from_resultant([1, 2, 3], [4, 5, 6], [7.0, 8.0], ("a", "b"))
    np.testing.assert_array_equal(tau, np.arange(1.0, 9.0))
    with pytest.raises(StateError, match=r"this model has 2 joints \(a, b\), got 3"):
        tau_from_resultant([1, 2, 3], [4, 5, 6], [7.0, 8.0, 9.0], ("a", "b"))


def test_the_batch_checks_name_the_argument_and_normalize_like_a_single_call(bundled):
    q = bundled.neutral()
    Q = np.tile(q, (3, 1))
    Q[1, 3:7] *= 1.0 + 1e-9  # nearly unit: normalized as check_configuration does
    checked = check_configurations(Q, bundled.nq)
    np.testing.assert_array_equal(checked[1], bundled.check_configuration(Q[1]))
    with pytest.raises(StateError, match="X must have shape"):
        check_rows("X", np.zeros((3, 2)), 4)
    with pytest.raises(StateError, match="Q0 has 3 rows but V0 has 2"):
        check_states(Q, np.zeros((2, bundled.nv)), bundled.nq, bundled.nv, "V0", "Q0")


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
