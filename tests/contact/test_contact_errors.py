"""Bad constraints: one-line ContactError naming the frame, the argument or the value."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin.contact import ContactError, ContactSettings, PlaneContact, PointAnchor, Weld
from uvms_pin.errors import UVMSError

import models


def _call(constraints, uvms=None):
    uvms = uvms or models.uvms("bluerov2_heavy_alpha5")
    q = uvms.neutral()
    return uvms.constrained_forward_dynamics(q, np.zeros(uvms.nv), np.zeros(uvms.nv),
                                             constraints)


@pytest.mark.parametrize("make, message", [
    (lambda: PlaneContact("vehicle", [(0, 0, 0)], mu=-0.1), "mu must be >= 0, got -0.1"),
    (lambda: PlaneContact("vehicle", [(0, 0, 0)], mu=float("nan")), "mu must be a finite"),
    (lambda: PlaneContact("vehicle", [(0, 0, 0)], normal=(0, 0, 0)), "normal is zero"),
    (lambda: PlaneContact("vehicle", [(0, 0)]), "points has shape (1, 2)"),
    (lambda: PointAnchor("vehicle", point=(0, np.inf, 0)), "point is not finite"),
    (lambda: Weld("vehicle", np.eye(3)), "placement has shape (3, 3)"),
    (lambda: Weld("vehicle", 2 * np.eye(4)), "not a rigid transform"),
    (lambda: ContactSettings(kp=-1.0), "kp must be a finite number >= 0"),
])
def test_a_bad_specification_is_refused_in_one_line(make, message):
    with pytest.raises(ContactError) as caught:
        make()
    assert message in str(caught.value) and "\n" not in str(caught.value)
    assert isinstance(caught.value, UVMSError) and isinstance(caught.value, ValueError)


def test_an_unknown_frame_is_named_with_known_ones():
    with pytest.raises(ContactError, match=r"'gripper_x' is not a frame .*known: .*vehicle"):
        _call([Weld("gripper_x")])


def test_two_welds_of_one_frame_are_redundant():
    with pytest.raises(ContactError, match="redundant welds: frame 'vehicle' is welded twice"):
        _call([Weld("vehicle"), Weld("vehicle")])


def test_welds_of_one_rigid_body_are_redundant_or_inconsistent():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, uvms.neutral())
    mount = data.oMf[uvms.model.getFrameId("arm_mount")]
    assert uvms.model.frames[uvms.model.getFrameId("arm_mount")].parentJoint == 1
    with pytest.raises(ContactError, match="redundant welds: frames 'vehicle' and 'arm_mount'"):
        _call([Weld("vehicle"), Weld("arm_mount")], uvms)
    shifted = mount * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.1]))
    with pytest.raises(ContactError, match="inconsistent welds: .* error 0.1"):
        _call([Weld("vehicle"), Weld("arm_mount", shifted)], uvms)


def test_a_redundant_bilateral_set_is_refused_by_rank():
    with pytest.raises(ContactError, match="redundant constraints on frames 'vehicle'"):
        _call([Weld("vehicle"), PointAnchor("vehicle", (0.1, 0.0, 0.0))])


def test_a_frame_fixed_to_the_world_and_a_non_constraint_are_refused():
    with pytest.raises(ContactError, match="'universe' is fixed to the world"):
        _call([Weld("universe")])
    with pytest.raises(ContactError, match="must be Weld, PointAnchor or PlaneContact"):
        _call(["vehicle"])
    with pytest.raises(ContactError, match="sequence of constraints"):
        _call(Weld("vehicle"))


def test_an_unsolved_contact_problem_is_an_error_not_a_nan():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q = uvms.neutral()
    contact = PlaneContact("vehicle", [(0.2, 0.1, -0.1), (-0.2, 0.1, -0.1), (0.0, -0.2, -0.1)],
                           offset=float(q[2] - 0.1))
    from uvms_pin.contact import constrained_forward_dynamics
    tau = np.zeros(uvms.nv)
    tau[2] = -100.0
    with pytest.raises(ContactError, match=r"not solved: ADMM stopped after \d+ iterations"):
        constrained_forward_dynamics(uvms, q, np.zeros(uvms.nv), tau, [contact],
                                     ContactSettings(max_iterations=1, tolerance=1e-14))
