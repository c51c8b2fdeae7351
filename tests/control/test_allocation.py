"""Thruster matrix (closed form, Jacobian projection) and bounded least-squares allocation."""

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS
from uvms_pin.control import AllocationError, allocate
from uvms_pin.presets.thruster_layouts import paper_four_thrusters
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.thrusters import thruster_xml

import models


@pytest.fixture(scope="module")
def bluerov():
    return models.uvms("bluerov2_heavy_alpha5")


def _paper_with(specs):
    text = bundled_urdf_path().read_text()
    xml = "\n".join(ET.tostring(thruster_xml(s), encoding="unicode") for s in specs)
    return UVMS.from_urdf_text(text.replace("</robot>", xml + "\n</robot>"))


def test_vehicle_thruster_columns_are_force_and_moment(bluerov):
    T = bluerov.thruster_matrix(bluerov.neutral())
    for k, spec in enumerate(bluerov.thrusters):
        d, p = np.array(spec.axis), np.array(spec.xyz)
        np.testing.assert_allclose(T[:, k], np.concatenate([d, np.cross(p, d)]), atol=1e-15)
    # vehicle-mounted: the same at any configuration, no joint torques
    q = bluerov.neutral()
    q[7:] = 0.3
    B = bluerov.thruster_generalized_matrix(q)
    np.testing.assert_array_equal(B[:6], T)
    np.testing.assert_array_equal(B[6:], 0.0)


def test_arm_thruster_is_projected_through_its_jacobian():
    """Virtual power: tau . v equals the thruster force . velocity of its point."""
    spec = paper_four_thrusters()[0].with_link("elbow_link")
    uvms = _paper_with([spec])
    rng = np.random.default_rng(7)
    q = uvms.neutral()
    q[3:7] = rng.normal(size=4)
    q[3:7] /= np.linalg.norm(q[3:7])
    q[7:] = rng.uniform(-0.8, 0.8, size=uvms.nv - 6)
    B = uvms.thruster_generalized_matrix(q)
    model = uvms.model
    data = model.createData()
    fid = model.getFrameId("elbow_link")

    def point_and_direction(qq):
        pin.framesForwardKinematics(model, data, qq)
        X = data.oMf[fid]
        return X.act(np.array(spec.xyz)), X.rotation @ np.array(spec.axis)

    p0, d_W = point_and_direction(q)
    for _ in range(3):
        v = rng.normal(size=uvms.nv)
        eps = 1e-7
        p1, _ = point_and_direction(pin.integrate(model, q, eps * v))
        pm, _ = point_and_direction(pin.integrate(model, q, -eps * v))
        v_P = (p1 - pm) / (2 * eps)
        assert B[:, 0] @ v == pytest.approx(d_W @ v_P, rel=1e-6, abs=1e-9)
    assert np.abs(B[6:, 0]).max() > 1e-3  # it does push the joints
    np.testing.assert_array_equal(uvms.thruster_matrix(q), B[:6])


def test_feasible_wrench_is_met_exactly_with_least_force(bluerov):
    rng = np.random.default_rng(0)
    T = bluerov.thruster_matrix(bluerov.neutral())
    for _ in range(5):
        w = rng.uniform(-1, 1, 6) * [20, 20, 20, 2, 2, 2]
        sol = allocate(bluerov, w)
        assert not sol.saturated
        np.testing.assert_allclose(T @ sol.forces, w, atol=1e-6)
        np.testing.assert_allclose(sol.wrench, w, atol=1e-6)
        np.testing.assert_allclose(sol.forces, np.linalg.pinv(T) @ w, atol=1e-6)
        for spec, f, c in zip(bluerov.thrusters, sol.forces, sol.commands):
            assert float(spec.force(c)) == pytest.approx(f, abs=1e-9)


def test_saturated_allocation_is_the_bounded_least_squares_optimum(bluerov):
    from scipy.optimize import lsq_linear

    T = bluerov.thruster_matrix(bluerov.neutral())
    lo = np.array([s.min_force for s in bluerov.thrusters])
    hi = np.array([s.max_force for s in bluerov.thrusters])
    rng = np.random.default_rng(1)
    for _ in range(5):
        w = rng.uniform(-1, 1, 6) * [400, 400, 400, 40, 40, 40]
        sol = allocate(bluerov, w)
        assert sol.saturated and sol.at_limit.any()
        assert np.all(sol.forces >= lo - 1e-12) and np.all(sol.forces <= hi + 1e-12)
        ref = lsq_linear(T, w, bounds=(lo, hi), tol=1e-12, method="bvls")
        # same residual as scipy's bounded least squares (the optimum)
        assert np.linalg.norm(T @ sol.forces - w) == pytest.approx(
            np.linalg.norm(T @ ref.x - w), rel=1e-6)


def test_four_thrusters_reach_what_they_can():
    uvms = _paper_with(paper_four_thrusters())
    T = uvms.thruster_matrix(uvms.neutral())
    assert np.linalg.matrix_rank(T) == 4
    sol = allocate(uvms, [30.0, 10.0, -20.0, 2.0, 1.0, 3.0])
    # sway and pitch are not actuated: the achieved wrench is the projection onto range(T)
    np.testing.assert_allclose(sol.wrench, T @ np.linalg.pinv(T) @ sol.requested, atol=1e-6)
    assert sol.wrench[1] == pytest.approx(0.0, abs=1e-9)


def test_allocation_errors(bluerov):
    with pytest.raises(AllocationError, match="has no thrusters"):
        allocate(UVMS.from_urdf(), np.zeros(6))
    with pytest.raises(Exception, match="wrench"):
        allocate(bluerov, [1.0, 2.0])


@pytest.mark.cli
def test_cli_adds_the_paper_four_thruster_layout(tmp_path):
    from uvms_pin.cli import main

    out = tmp_path / "p4.urdf"
    assert main(["urdf", "--preset", "paper", "--thrusters", "paper-4", "-o", str(out)]) == 0
    uvms = UVMS.from_urdf(out)
    assert [t.name for t in uvms.thrusters] == ["stern_port", "stern_starboard",
                                                "vertical_port", "vertical_starboard"]
    assert models.uvms().thrusters == ()  # the bundled paper model has none


def test_a_disabled_thruster_takes_no_force_and_the_others_the_optimum(bluerov):
    # min_thrust_cmd = max_thrust_cmd = 0: a thruster held at zero force (a failed one);
    # its multiplier may have either sign, so no method may free it (the active-set
    # method of the numpy version cycled on such a thruster)
    from scipy.optimize import lsq_linear

    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text()
    old = ('<thruster name="thruster3" link="vehicle" xyz="-0.14 -0.092 0" '
           'axis="0.707106781187 -0.707106781187 0" min_thrust_cmd="-1.0" max_thrust_cmd="1.0">')
    assert old in text
    disabled = UVMS.from_urdf_text(text.replace(old, old.replace(
        'min_thrust_cmd="-1.0" max_thrust_cmd="1.0"', 'min_thrust_cmd="0" max_thrust_cmd="0"')))
    T = disabled.thruster_matrix(disabled.neutral())
    lo = np.array([s.min_force for s in disabled.thrusters])
    hi = np.array([s.max_force for s in disabled.thrusters])
    assert lo[2] == hi[2] == 0.0
    others = np.arange(8) != 2
    rng = np.random.default_rng(11)
    for scale in (20.0, 400.0):
        for _ in range(4):
            w = rng.uniform(-1, 1, 6) * [scale, scale, scale, scale / 10, scale / 10, scale / 10]
            sol = allocate(disabled, w)
            assert sol.forces[2] == 0.0 and sol.at_limit[2]
            ref = lsq_linear(T[:, others], w, bounds=(lo[others], hi[others]), tol=1e-12,
                             method="bvls")
            assert np.linalg.norm(sol.wrench - w) == pytest.approx(
                np.linalg.norm(T[:, others] @ ref.x - w), rel=1e-6, abs=1e-8 * np.abs(w).max())
