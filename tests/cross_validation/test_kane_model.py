"""The Kane model on its own and next to the Pinocchio model: joint order, placements,
control forces, the structure of Kane's equations, options and errors."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin import StateError, URDFStructureError, UVMSError
from uvms_pin.dynamics.options import TERMS, HydroOptions
from uvms_pin.kane import KaneUVMS
from uvms_pin.kane.rotations import euler_zyx_to_quaternion, quaternion_to_matrix
from uvms_pin.readers import rpy_to_matrix
from uvms_pin.system import UVMS

import models
from conftest import TEST_URDFS
from helpers import box, cylinder, joint, link, random_quaternion, random_state, robot, sphere

MODELS = [None, *sorted(TEST_URDFS)]
CURRENT = Fluid(current=(0.7, -0.5, 0.3))


def path_of(name):
    return None if name is None else TEST_URDFS[name]


def unsorted_urdf():
    """Joint names out of document order at every level, a fixed joint in the walk."""
    return robot(
        link("root", box()),
        link("A", cylinder()), link("B", sphere()), link("C", cylinder()),
        link("D", cylinder()), link("E", cylinder()), link("F", cylinder()),
        joint("zeta", "root", "A", axis="0 1 0"),
        joint("Mount", "root", "F", kind="fixed", xyz="0 0.2 0"),
        joint("beta", "A", "C", xyz="0.1 0 0"),
        joint("alpha", "root", "B", kind="prismatic", axis="1 0 0", limits="-0.1 0.1"),
        joint("yak", "A", "D", xyz="0 0.1 0", rpy="0.3 0 0"),
        joint("b2", "F", "E", kind="continuous", axis="0 0 1"),
    )


@pytest.mark.parametrize("name", [*MODELS, "unsorted"])
@pytest.mark.parametrize("locked", [None, ()])
def test_joint_names_match_pinocchio(name, locked, write_urdf):
    path = write_urdf(unsorted_urdf()) if name == "unsorted" else path_of(name)
    pin_uvms = UVMS.from_urdf(path, locked_joints=locked)
    kane = KaneUVMS.from_urdf(path, locked_joints=locked)
    assert kane.joint_names == tuple(pin_uvms.joint_names)
    assert (kane.nq, kane.nv) == (pin_uvms.nq, pin_uvms.nv)
    assert kane.locked_joints == pin_uvms.locked_joints
    np.testing.assert_array_equal(kane.joint_lower_limits, pin_uvms.joint_lower_limits)
    np.testing.assert_array_equal(kane.joint_upper_limits, pin_uvms.joint_upper_limits)
    np.testing.assert_array_equal(kane.neutral(), pin_uvms.neutral())
    if name == "unsorted":  # Pinocchio's order is by name, not by document order
        # root children by name bytes: "Mount" (fixed, -> b2) < "alpha" < "zeta"
        assert kane.joint_names == ("b2", "alpha", "zeta", "beta", "yak")


def test_unsorted_model_dynamics_agree(write_urdf, rng):
    path = write_urdf(unsorted_urdf())
    pin_uvms = UVMS.from_urdf(path, fluid=CURRENT)
    kane = KaneUVMS.from_urdf(path, fluid=CURRENT)
    for _ in range(5):
        q, v, a = random_state(kane, rng, speed=2.0)
        M = kane.mass_matrix_with_scale(q)
        assert np.all(np.abs(pin_uvms.mass_matrix(q) - M.value) <= 1e-9 * (np.abs(M.value)
                                                                            + M.scale))
        h = kane.nonlinear_effects_with_scale(q, v)
        assert np.all(np.abs(pin_uvms.nonlinear_effects(q, v) - h.value)
                      <= 1e-9 * (np.abs(h.value) + h.scale))


@pytest.mark.parametrize("name", MODELS)
def test_link_placements_match_pinocchio_frames(name, rng):
    pin_uvms = models.uvms(name, locked_joints=())
    kane = models.kane(name, locked_joints=())
    model, data = pin_uvms.model, pin_uvms.model.createData()
    for _ in range(5):
        q, _, _ = random_state(kane, rng)
        pin.framesForwardKinematics(model, data, q)
        placements = kane.link_placements(q)
        assert set(placements) == set(pin_uvms.description.links)
        for link_name, (R_WL, p_WL) in placements.items():
            oMf = data.oMf[model.getFrameId(link_name, pin.FrameType.BODY)]
            np.testing.assert_allclose(R_WL, oMf.rotation, rtol=0, atol=1e-14)
            np.testing.assert_allclose(p_WL, oMf.translation, rtol=0, atol=1e-13)


def test_quaternion_and_euler_conventions(rng):
    for _ in range(20):
        roll, pitch, yaw = rng.uniform(-3.0, 3.0, 3)
        quat = euler_zyx_to_quaternion(roll, pitch, yaw)
        assert np.linalg.norm(quat) == pytest.approx(1.0)
        np.testing.assert_allclose(quaternion_to_matrix(quat), rpy_to_matrix((roll, pitch, yaw)),
                                   atol=1e-15)
        quat = random_quaternion(rng)
        expected = pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix()  # w, x, y, z
        np.testing.assert_allclose(quaternion_to_matrix(quat), expected, atol=1e-15)


@pytest.mark.parametrize("name", MODELS)
def test_control_forces_reproduce_tau(name, rng):
    """Thrust in {0} and joint torques on child and parent give back tau (eqs. 40.11-40.13)."""
    kane = models.kane(name, locked_joints=())
    for _ in range(10):
        q, _, _ = random_state(kane, rng)
        tau = rng.normal(scale=20.0, size=kane.nv)
        np.testing.assert_allclose(kane.control_forces(q, tau), tau, rtol=1e-13, atol=1e-13)


@pytest.mark.slow
@pytest.mark.parametrize("name", MODELS)
def test_kane_equations_are_affine_in_acceleration(name, rng):
    """F*(a) = -M a + F*(0): tau(a) = M a + h, and forward dynamics inverts it."""
    kane = models.kane(name, fluid=CURRENT)
    for _ in range(5):
        q, v, a = random_state(kane, rng, speed=2.0)
        M = kane.mass_matrix(q)
        h = kane.nonlinear_effects(q, v)
        tau = kane.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(tau, M @ a + h, rtol=1e-12, atol=1e-10)
        np.testing.assert_allclose(kane.forward_dynamics(q, v, tau), a, rtol=1e-7, atol=1e-8)
        rigid = kane.rigid_mass_matrix(q)
        forces = kane.kane_forces(q, v, a)
        # the added-mass term carries its -M_A J a part (API meaning of UVMS)
        np.testing.assert_allclose(
            forces.terms["added_mass"].value - kane.kane_forces(q, v).terms["added_mass"].value,
            -(M - rigid) @ a, rtol=1e-12, atol=1e-10)


@pytest.mark.parametrize("name", MODELS)
def test_mass_matrix_symmetric_positive_definite(name, rng):
    kane = models.kane(name)
    for _ in range(5):
        q, _, _ = random_state(kane, rng)
        M = kane.mass_matrix(q)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M)[0] > 0.0
        assert np.linalg.eigvalsh(M - kane.rigid_mass_matrix(q))[0] > -1e-12


@pytest.mark.parametrize("name", MODELS)
def test_scales_bound_the_values(name, rng):
    kane = models.kane(name, fluid=CURRENT)
    for _ in range(5):
        q, v, a = random_state(kane, rng, speed=3.0)
        forces = kane.kane_forces(q, v, a)
        for item in (forces.rigid_inertia, forces.total, *forces.terms.values()):
            assert np.all(np.abs(item.value) <= item.scale * (1 + 1e-12))
        M = kane.mass_matrix_with_scale(q)
        assert np.all(np.abs(M.value) <= M.scale * (1 + 1e-12))


def test_options_switch_terms_off(rng):
    kane = models.kane(fluid=CURRENT)
    q, v, a = random_state(kane, rng, speed=2.0)
    full = kane.generalized_forces(q, v, a)
    for term in TERMS:
        only = kane.with_options(hydro=HydroOptions.only(term)).generalized_forces(q, v, a)
        for other in TERMS:
            if other == term:
                np.testing.assert_array_equal(only[other], full[other])
            else:
                assert not np.any(only[other])
    still = kane.with_options(hydro=HydroOptions(current=False))
    no_current = kane.with_options(fluid=Fluid(current=(0, 0, 0)))
    for key, value in still.generalized_forces(q, v, a).items():
        np.testing.assert_array_equal(value, no_current.generalized_forces(q, v, a)[key])
    assert not np.allclose(still.generalized_forces(q, v, a)["drag"], full["drag"])
    rigid = kane.with_options(hydro=HydroOptions.rigid())
    np.testing.assert_array_equal(rigid.mass_matrix(q), kane.rigid_mass_matrix(q))


def test_drifts_with_the_current_when_neutral(rng):
    """A body moving with the current feels no drag and no added-mass force."""
    kane = models.kane(fluid=CURRENT, hydro=HydroOptions(buoyancy=False, gravity=False))
    q = kane.neutral()
    q[3:7] = random_quaternion(rng)
    v = np.zeros(kane.nv)
    v[:3] = quaternion_to_matrix(q[3:7]).T @ CURRENT.current
    forces = kane.generalized_forces(q, v, np.zeros(kane.nv))
    np.testing.assert_allclose(forces["drag"], 0.0, atol=1e-12)
    np.testing.assert_allclose(forces["added_mass"], 0.0, atol=1e-12)


def test_errors_mirror_uvms(write_urdf):
    cases = [
        dict(locked_joints=("nope",)),
        dict(locked_joints=("claw",), lock_positions={"claw": 2.0}),
        dict(lock_positions={"shoulder_rotate": 0.1}),
        dict(locked_joints=("jaw_fixed_mount",)),
    ]
    for kwargs in cases:
        with pytest.raises(URDFStructureError) as pin_error:
            UVMS.from_urdf(**kwargs)
        with pytest.raises(URDFStructureError) as kane_error:
            KaneUVMS.from_urdf(**kwargs)
        assert str(kane_error.value) == str(pin_error.value)
    with pytest.raises(UVMSError):
        KaneUVMS.from_urdf(fluid="water")
    with pytest.raises(UVMSError):
        KaneUVMS.from_urdf(hydro={"drag": False})
    bad = write_urdf(robot(link("a", box()), link("b"), joint("j", "a", "b", kind="ball")))
    with pytest.raises(URDFStructureError, match="joint 'j'"):
        KaneUVMS.from_urdf(bad)


def test_state_errors_mirror_uvms():
    pin_uvms, kane = models.uvms(), models.kane()
    q, v = kane.neutral(), np.zeros(kane.nv)
    bad_q = q.copy()
    bad_q[3:7] = [0.0, 0.0, 0.0, 2.0]
    for call in (lambda s: s.mass_matrix(q[:-1]), lambda s: s.nonlinear_effects(q, v[:3]),
                 lambda s: s.forward_dynamics(q, v, np.full(kane.nv, np.nan)),
                 lambda s: s.mass_matrix(bad_q)):
        with pytest.raises(StateError) as pin_error:
            call(pin_uvms)
        with pytest.raises(StateError) as kane_error:
            call(kane)
        assert str(kane_error.value) == str(pin_error.value)


def test_locked_joint_moves_the_child(rng):
    """Locking at 0.5 rad is the same as the free joint held at 0.5 rad."""
    locked = KaneUVMS.from_urdf(locked_joints=("claw",), lock_positions={"claw": 0.5})
    free = models.kane(locked_joints=())
    q, _, _ = random_state(locked, rng)
    q_free = np.append(q, 0.5)
    a = locked.link_placements(q)["jaw_moving"]
    b = free.link_placements(q_free)["jaw_moving"]
    np.testing.assert_allclose(a[0], b[0], atol=1e-15)
    np.testing.assert_allclose(a[1], b[1], atol=1e-15)
    M_free = free.mass_matrix(q_free)
    np.testing.assert_allclose(locked.mass_matrix(q), M_free[:-1, :-1], rtol=1e-13, atol=1e-15)


def test_bodies_match_the_pinocchio_body_table():
    """The same HydroBody construction: volumes, centers of buoyancy, added mass."""
    for name in MODELS:
        pin_uvms = models.uvms(name, locked_joints=())
        kane = models.kane(name, locked_joints=())
        kane_bodies = {b.name: b.hydro for b in kane.bodies}
        assert set(kane_bodies) == set(pin_uvms.bodies.names)
        for row in pin_uvms.bodies:
            body = kane_bodies[row.name]
            assert body.volume == pytest.approx(row.volume, rel=1e-15)
            np.testing.assert_allclose(body.center_of_buoyancy_L, row.center_of_buoyancy_L,
                                       atol=1e-15)
            np.testing.assert_allclose(body.added_mass_L, row.added_mass_L, rtol=1e-13,
                                       atol=1e-15)
        assert kane.total_mass == pytest.approx(pin_uvms.total_mass, rel=1e-14)
        assert kane.total_volume == pytest.approx(pin_uvms.total_volume, rel=1e-14)


def test_perturbed_tree_is_a_new_model():
    """KaneUVMS can be built from a modified tree (used by the tolerance-rule tests)."""
    kane = models.kane()
    links = list(kane.tree.links)
    links[-1] = dataclasses.replace(links[-1], mass=2 * links[-1].mass)
    other = KaneUVMS(kane.source, dataclasses.replace(kane.tree, links=tuple(links)),
                     kane.fluid, kane.hydro)
    assert other.total_mass > kane.total_mass
