"""uuv-urdf export read back by this project's readers: the same M, D(v), g(q) (issue 32)."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS
from uvms_pin.export.fit import FitRange
from uvms_pin.export.plan import plan_bodies
from uvms_pin.export.targets import export_model

import models

MODELS = ("bluerov2_heavy_alpha5", None, "rexrov_uuv")  # bundled, the paper's, a UUV block


def _read_back(path):
    with warnings.catch_warnings():  # UUV's centre-of-mass note, in the report's 'lost'
        warnings.simplefilter("ignore")
        return UVMS.from_urdf(path)


def _exported_damping(uvms, bodies, q, v):
    """-sum J^T F(J v) of the exported laws, on the ORIGINAL model's own Jacobians."""
    data = uvms.model.createData()
    pin.computeJointJacobians(uvms.model, data, q)
    out = np.zeros(uvms.nv)
    for item in bodies:
        J = pin.getFrameJacobian(uvms.model, data, item.body.frame_id, pin.LOCAL)
        nu = J @ v
        f = -(item.linear_damping_L @ nu + nu[0] * (item.body.forward_speed_L @ nu)
              + item.quadratic_diagonal_L * np.abs(nu) * nu)
        out -= J.T @ f
    return out


@pytest.mark.parametrize("name", MODELS)
def test_round_trip_gives_the_same_mass_matrix_restoring_and_damping(name, tmp_path, rng):
    uvms = models.uvms(name)
    path = export_model(uvms, "uuv-urdf", tmp_path / "out.urdf").path
    back = _read_back(path)
    bodies = plan_bodies(uvms, FitRange())
    assert back.nv == uvms.nv and back.fluid.rho == uvms.fluid.rho
    for _ in range(3):
        q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv) * 0.4)
        v = rng.normal(size=uvms.nv)
        M = uvms.mass_matrix(q)
        np.testing.assert_allclose(back.mass_matrix(q), M, rtol=0, atol=1e-12 * np.abs(M).max())
        g = uvms.restoring_forces(q)
        np.testing.assert_allclose(back.restoring_forces(q), g, rtol=0,
                                   atol=1e-12 * max(np.abs(g).max(), 1.0))
        D = _exported_damping(uvms, bodies, q, v)
        np.testing.assert_allclose(back.damping_forces(q, v), D, rtol=0,
                                   atol=1e-12 * max(np.abs(D).max(), 1.0))


def test_a_model_of_damping_laws_only_comes_back_with_its_own_damping(tmp_path, rng):
    """RexROV's block holds only Fossen terms: nothing is fitted, D(v) is the model's."""
    uvms = models.uvms("rexrov_uuv")
    back = _read_back(export_model(uvms, "uuv-urdf", tmp_path / "r.urdf").path)
    q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv))
    v = rng.normal(size=uvms.nv)
    D = uvms.damping_forces(q, v)
    np.testing.assert_allclose(back.damping_forces(q, v), D, rtol=0, atol=1e-12 * np.abs(D).max())


def test_the_strip_drag_is_fitted_and_its_loss_reported(tmp_path):
    result = export_model(models.uvms(), "uuv-urdf", tmp_path / "p.urdf")
    vehicle = next(b for b in result.report["bodies"] if b["link"] == "vehicle")
    q_fit = vehicle["fit"]["quadratic q (diagonal)"]
    assert all(x > 0 for x in q_fit[:3])  # the box's surge, sway, heave drag went somewhere
    ref = result.report["reference_motion"]
    assert ref["max |M_back - M| / max |M| (read back)"] < 1e-12
    assert 0.0 < ref["|D_exported - D_project| / |D_project|"] < 0.5
    assert "couplings dropped" in result.report_md.read_text()


def test_thrusters_come_back_as_uuv_plugins_with_the_same_geometry_and_curve(tmp_path, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    back = _read_back(export_model(uvms, "uuv-urdf", tmp_path / "t.urdf").path)
    assert len(back.thrusters) == len(uvms.thrusters) == 8
    q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv))
    np.testing.assert_allclose(back.thruster_matrix(q), uvms.thruster_matrix(q), rtol=0,
                               atol=1e-12)
    for mine, theirs in zip(uvms.thrusters, back.thrusters):
        curve = mine.curve
        assert theirs.name == f"{mine.name}_rotor" and theirs.link == mine.link
        # the UUV command is the project's command: the same steady thrust at every knot
        np.testing.assert_array_equal(theirs.provenance.thrust(np.array(curve.command)),
                                      np.array(curve.thrust))
        assert (theirs.min_thrust_cmd, theirs.max_thrust_cmd) == (curve.thrust[0],
                                                                   curve.thrust[-1])
