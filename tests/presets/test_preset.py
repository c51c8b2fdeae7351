import math

import pytest

from uvms_pin.presets import PAPER_PRESET, JointRange, PresetError, UVMSPreset, get_preset


def test_paper_preset_holds_table_40_2():
    p = PAPER_PRESET
    assert p.vehicle_size == (0.7, 0.5, 0.5)
    assert p.vehicle_mass == 70.0
    for link in (p.link1, p.link2, p.link34):
        assert (link.length, link.radius, link.mass) == (0.05, 0.04, 0.16)
    assert p.fluid_density == 1025.0
    assert p.gravity == 9.8


def test_paper_preset_holds_table_40_1():
    p = PAPER_PRESET
    spans = [p.shoulder_range.span, p.lift_range.span, p.elbow_range.span, p.wrist_range.span]
    assert [math.degrees(s) for s in spans] == pytest.approx([120.0, 190.0, 135.0, 180.0])
    assert p.payload_mass == 10.0
    assert p.arm_length == 0.65


def test_volume_ratio_and_vehicle_scaling():
    p = PAPER_PRESET
    v_arm = 3 * math.pi * 0.04**2 * 0.05 + 2 * 0.04 * 0.01 * 0.02
    assert p.manipulator_volume == pytest.approx(v_arm)
    assert p.volume_ratio == pytest.approx(v_arm / 0.175)
    scaled = p.with_vehicle_scale(0.5)
    assert scaled.volume_ratio == pytest.approx(8 * p.volume_ratio)
    assert scaled.vehicle_mass == p.vehicle_mass


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"vehicle_size": (0.7, -0.5, 0.5)}, "vehicle_size[y]"),
        ({"vehicle_mass": 0.0}, "vehicle_mass"),
        ({"mount_point": (0.0, float("nan"), 0.0)}, "mount_point"),
        ({"jaw_mass": -1.0}, "jaw_mass"),
    ],
)
def test_invalid_preset_names_the_field(changes, field):
    with pytest.raises(PresetError, match=field.replace("[", r"\[").replace("]", r"\]")):
        UVMSPreset(**changes)


def test_joint_range_and_lookup_errors():
    with pytest.raises(PresetError, match="lower < upper"):
        JointRange(1.0, 0.5)
    with pytest.raises(PresetError, match="unknown preset 'nope'"):
        get_preset("nope")


def test_preset_field_names_are_its_fields():
    from uvms_pin.presets import PAPER_PRESET, UVMSPreset

    names = UVMSPreset.field_names()
    assert {"vehicle_mass", "mount_point", "fluid_density"} <= set(names)
    assert all(hasattr(PAPER_PRESET, name) for name in names)
