"""Which joints are locked (uvms_pin.readers.locking): the file's own locks and the user's.

UUV Simulator's fixed joint, a revolute joint with ``<limit lower="0" upper="0">``, is
locked at that position whatever ``locked_joints`` says; ``locked_joints`` adds to the
file's locks; the bundled model's default claw lock applies only when it is None.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_description, parse_urdf_text
from uvms_pin.readers.implied_locks import LIMIT_LOCK_REASON
from uvms_pin.readers.locking import REASON_ASKED, REASON_DEFAULT, lock_reasons

from helpers import box, joint, link, random_state, robot

TEXT = robot(
    link("vehicle", box("0.6 0.4 0.3"), mass=40.0),
    link("sensor", box("0.05 0.05 0.05", '<origin xyz="0.1 0 0"/>'), mass=0.5),
    joint("sensor_joint", "vehicle", "sensor", xyz="0.2 0 0.1", axis="0 0 1",
          limits="0.25 0.25"),
    link("slider", box("0.05 0.05 0.05"), mass=0.3),
    joint("slide", "vehicle", "slider", kind="prismatic", xyz="0 0.1 0", axis="1 0 0",
          limits="0.1 0.1"),
    link("arm", box("0.1 0.1 0.3"), mass=2.0),
    joint("arm_joint", "vehicle", "arm", xyz="0.3 0 -0.1", axis="0 1 0"),
    link("jaw", box("0.05 0.05 0.1"), mass=0.2),
    joint("claw", "arm", "jaw", xyz="0 0 0.3", axis="1 0 0", limits="-0.5 0.5"))
"""Two joints the file locks (revolute at 0.25 rad, prismatic at 0.1 m), an arm, a claw."""

FILE_LOCKS = {"sensor_joint": 0.25, "slide": 0.1}


@pytest.fixture(scope="module")
def path(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("locking") / "locks.urdf"
    out.write_text(TEXT)
    return out


def test_lower_equal_upper_is_a_lock_the_file_implies():
    desc = parse_description(parse_urdf_text(TEXT))
    assert desc.implied_locks == {"sensor_joint": (0.25, LIMIT_LOCK_REASON),
                                  "slide": (0.1, LIMIT_LOCK_REASON)}


@pytest.mark.parametrize("asked, locked, moving", [
    (None, {"claw": 0.0, **FILE_LOCKS}, ("arm_joint",)),
    ((), FILE_LOCKS, ("arm_joint", "claw")),
    (("arm_joint",), {"arm_joint": 0.0, **FILE_LOCKS}, ("claw",)),
    (("sensor_joint", "claw"), {"sensor_joint": 0.25, "claw": 0.0, "slide": 0.1},
     ("arm_joint",)),
])
def test_the_file_locks_always_apply_and_locked_joints_add_to_them(path, asked, locked, moving):
    for system in (UVMS.from_urdf(path, locked_joints=asked),
                   KaneUVMS.from_urdf(path, locked_joints=asked)):
        assert dict(system.locked_joints) == locked
        assert tuple(system.joint_names) == moving


def test_the_joint_is_held_at_its_one_position_on_both_paths(path, rng):
    uvms, kane = UVMS.from_urdf(path), KaneUVMS.from_urdf(path)
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, uvms.neutral())
    sensor = data.oMf[uvms.model.getFrameId("sensor")]
    np.testing.assert_allclose(sensor.rotation, pin.rpy.rpyToMatrix(0, 0, 0.25), atol=1e-15)
    slider = data.oMf[uvms.model.getFrameId("slider")]
    np.testing.assert_allclose(slider.translation, [0.1, 0.1, 0.0], atol=1e-15)
    for _ in range(3):
        q, v, _ = random_state(uvms, rng)
        np.testing.assert_allclose(kane.mass_matrix(q), uvms.mass_matrix(q), rtol=1e-11,
                                   atol=1e-11)
        np.testing.assert_allclose(kane.nonlinear_effects(q, v), uvms.nonlinear_effects(q, v),
                                   rtol=1e-9, atol=1e-9)


def test_why_each_joint_is_locked(path):
    desc = parse_description(parse_urdf_text(TEXT))
    uvms = UVMS.from_urdf(path)
    assert lock_reasons(desc, uvms.locked_joints, None) == {
        "claw": REASON_DEFAULT, "sensor_joint": LIMIT_LOCK_REASON, "slide": LIMIT_LOCK_REASON}
    asked = UVMS.from_urdf(path, locked_joints=("arm_joint",))
    assert lock_reasons(desc, asked.locked_joints, ("arm_joint",)) == {
        "arm_joint": REASON_ASKED, "sensor_joint": LIMIT_LOCK_REASON, "slide": LIMIT_LOCK_REASON}


@pytest.mark.parametrize("kwargs, match", [
    ({"locked_joints": ("nope",)}, r"joint 'nope'.*cannot lock it: no movable joint"),
    ({"locked_joints": ("arm_joint", "nope")}, r"joint 'nope'"),
    ({"lock_positions": {"sensor_joint": 0.3}},
     r"joint 'sensor_joint'.*lock position 0.3 is outside the limits \[0.25, 0.25\]"),
])
def test_bad_locks_are_one_line_errors_naming_the_joint(path, kwargs, match):
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(URDFStructureError, match=match) as err:
            loader(path, **kwargs)
        assert "\n" not in str(err.value)


def test_a_lock_position_at_the_file_position_is_accepted(path):
    uvms = UVMS.from_urdf(path, locked_joints=(), lock_positions={"sensor_joint": 0.25})
    assert uvms.locked_joints["sensor_joint"] == 0.25
