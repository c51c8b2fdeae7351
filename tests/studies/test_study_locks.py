"""``locked_joints=`` in the APIs of ``uvms plan`` and ``uvms replay`` (issue 33).

The CLI side (``--lock``, the saved results, the resume) is in tests/cli/test_cli_lock.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from uvms_pin.readers import bundled_urdf_path
from uvms_pin.studies.plan import PlanConfig, PlanError, build_plant
from uvms_pin.studies.plan.problem import start_joint_angles
from uvms_pin.studies.replay import ReplayConfig, ReplayError, load_model

CLAW = ('<link name="jaw"><inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" '
        'iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>'
        '<joint name="claw" type="revolute"><parent link="alpha_wrist_link"/>'
        '<child link="jaw"/><origin xyz="0 0 -0.15"/><axis xyz="1 0 0"/>'
        '<limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>')
"""A claw on the Alpha 5's wrist: locked by default (``DEFAULT_LOCKED_JOINTS``)."""


@pytest.fixture
def with_claw(tmp_path):
    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text()
    path = tmp_path / "rov_claw.urdf"
    path.write_text(text.replace("</robot>", CLAW + "</robot>"))
    return str(path)


@pytest.mark.parametrize("error, make", [(PlanError, PlanConfig), (ReplayError, ReplayConfig)])
def test_locked_joints_are_none_or_names(error, make):
    assert make().locked_joints is None
    assert make(locked_joints=["a", "b"]).locked_joints == ("a", "b")  # as read from JSON
    assert make(locked_joints=[]).locked_joints == ()
    for bad in ("claw", [1], 3):
        with pytest.raises(error, match="locked_joints must be None or a sequence of joint "
                                        "names"):
            make(locked_joints=bad)


def test_the_plan_start_pose_drops_a_locked_joint_by_name(with_claw):
    start = PlanConfig().start_joints  # axes e, d, c, b
    default = build_plant(PlanConfig(model=with_claw))
    assert default.locked_joints == {"claw": 0.0}
    np.testing.assert_array_equal(start_joint_angles(default, PlanConfig(model=with_claw)),
                                  start)
    config = PlanConfig(model=with_claw, locked_joints=("alpha_axis_d", "claw"))
    plant = build_plant(config)
    assert plant.joint_names == ("alpha_axis_e", "alpha_axis_c", "alpha_axis_b")
    assert plant.locked_joints == {"alpha_axis_d": 0.0, "claw": 0.0}
    np.testing.assert_array_equal(start_joint_angles(plant, config),
                                  [start[0], start[2], start[3]])
    # --lock replaces the default claw lock: the claw moves, and has no start angle
    with pytest.raises(PlanError, match=r"joint\(s\) \['claw'\] have no start angle .* "
                                        r"lock them too$"):
        build_plant(PlanConfig(model=with_claw, locked_joints=("alpha_axis_d",)))


def test_the_replay_model_is_built_with_the_locks(with_claw):
    assert load_model(with_claw).locked_joints == {"claw": 0.0}
    uvms = load_model(with_claw, locked_joints=("alpha_axis_b",))
    assert uvms.locked_joints == {"alpha_axis_b": 0.0}
    assert "claw" in uvms.joint_names


GZ_BUOYANCY_1000 = ('<gazebo><plugin filename="gz-sim-buoyancy-system" '
                    'name="gz::sim::systems::Buoyancy"><uniform_fluid_density>1000'
                    '</uniform_fluid_density></plugin></gazebo>')
"""A density that disagrees with the bundled model's UUV block (997 kg/m^3)."""


def test_the_plan_locks_a_joint_of_a_file_whose_densities_disagree(tmp_path):
    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text()
    path = tmp_path / "rov_two_densities.urdf"
    path.write_text(text.replace("</robot>", GZ_BUOYANCY_1000 + "</robot>"))
    config = PlanConfig(model=str(path), locked_joints=("alpha_axis_d",))
    plant = build_plant(config)  # the plan's density serves the default joints' look-up too
    assert plant.fluid.rho == 997.0
    start = PlanConfig().start_joints
    np.testing.assert_array_equal(start_joint_angles(plant, config),
                                  [start[0], start[2], start[3]])


def test_one_helper_names_the_locks_of_the_reports_and_the_commands():
    from uvms_pin._text import printable
    from uvms_pin.studies.locks import locked_list, locks_text

    locked = {"alpha_axis_b": 0.0, "claw\x1b": 0.25}
    assert locked_list({}) == ""
    assert locked_list(locked) == "alpha_axis_b at 0, claw\x1b at 0.25"
    assert printable("claw\x1b") == "claw\\x1b"
    assert locked_list(locked, printable) == "alpha_axis_b at 0, claw\\x1b at 0.25"
    assert locks_text({}, None) == "none (the default locks)"
