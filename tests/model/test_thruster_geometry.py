"""uvms_pin.model.thruster_geometry: the thruster matrix B(q), its forces, tau from a resultant.

A thruster on an arm link makes B depend on q, and its forces through rnea give B f; the
vehicle's thrusters give a constant matrix; a wrong joint count is named in one line.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, StateError
from uvms_pin.model.thruster_geometry import ThrusterGeometry, tau_from_resultant
from uvms_pin.presets.thruster_layouts import paper_four_thrusters
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.thrusters import thruster_xml

import models


def _state(uvms: UVMS, seed: int = 3):
    rng = np.random.default_rng(seed)
    q = uvms.neutral()
    q[7:] += 0.2 * rng.normal(size=uvms.nv - 6)
    return q, 0.3 * rng.normal(size=uvms.nv), rng.normal(size=uvms.nv)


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
    uvms = models.uvms("bluerov2_heavy_alpha5")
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
