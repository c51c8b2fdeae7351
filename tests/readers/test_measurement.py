"""The <measurement> URDF element: read into the description, refused with one-line errors."""

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import bundled_urdf_path, parse_description, parse_urdf_text
from uvms_pin.readers.measurement import MeasurementSpec, measurement_xml, parse_measurement
from uvms_pin.readers.rpy import matrix_to_rpy, rpy_to_matrix

BASE = bundled_urdf_path().read_text()


def _with(xml: str) -> str:
    return BASE.replace("</robot>", xml + "\n</robot>")


def _read(xml: str) -> MeasurementSpec:
    return parse_description(parse_urdf_text(_with(xml))).measurement


def test_the_element_is_read_into_the_description_and_the_uvms():
    uvms = UVMS.from_urdf_text(_with(
        '<measurement><!-- the pool trials -->\n  <imu link="vehicle" rpy="0.01 -0.02 0"/>'
        '\n  <clock_shift value="0.12"/>\n</measurement>'))
    m = uvms.measurement
    assert m is uvms.description.measurement
    assert m.imu_link == "vehicle" and m.clock_shift == 0.12
    np.testing.assert_array_equal(m.imu_rotation, rpy_to_matrix((0.01, -0.02, 0.0)))
    np.testing.assert_allclose(m.imu_rpy, [0.01, -0.02, 0.0], rtol=0, atol=1e-15)
    assert not uvms.description.ignored  # read, so not reported as an unknown element


def test_without_the_element_every_value_is_none_and_each_child_is_optional():
    assert parse_description(parse_urdf_text(BASE)).measurement.empty
    only_shift = _read('<measurement><clock_shift value="-0.05"/></measurement>')
    assert (only_shift.imu_link, only_shift.imu_rotation, only_shift.clock_shift) == (
        None, None, -0.05)
    only_imu = _read('<measurement><imu link="upper_arm_link"/></measurement>')
    assert only_imu.imu_link == "upper_arm_link" and only_imu.clock_shift is None
    np.testing.assert_array_equal(only_imu.imu_rotation, np.eye(3))  # rpy defaults to 0


@pytest.mark.parametrize(("xml", "message"), [
    ('<measurement><imu link="nowhere"/></measurement>',
     "<measurement> <imu>: link 'nowhere' is not a link of the model"),
    ('<measurement><imu rpy="0 0 0"/></measurement>', "<measurement> <imu>: link is missing"),
    ('<measurement><imu link="vehicle" rpy="0 nan 0"/></measurement>',
     r"<measurement> <imu>: rpy must be 3 numbers \[rad\], got '0 nan 0'"),
    ('<measurement><imu link="vehicle" rpy="0 0"/></measurement>', "rpy must be 3 numbers"),
    ('<measurement><imu link="vehicle" rpy="0 1e400 0"/></measurement>', "overflows a double"),
    ('<measurement><clock_shift value="inf"/></measurement>',
     "<measurement> <clock_shift>: value must be a number of seconds, got 'inf'"),
    ('<measurement><clock_shift/></measurement>', "<clock_shift>: value is missing"),
    ('<measurement><imu link="vehicle" xyz="0 0 0.1"/></measurement>',
     r"<measurement> <imu>: unknown attribute\(s\) \['xyz'\]; expected \['link', 'rpy'\]"),
    ('<measurement><clock_shift value="1" unit="ms"/></measurement>',
     r"unknown attribute\(s\) \['unit'\]"),
    ('<measurement><gps link="vehicle"/></measurement>',
     r"<measurement>: unknown child <gps>; expected \['clock_shift', 'imu'\]"),
    ('<measurement><clock_shift value="1"/><clock_shift value="2"/></measurement>',
     "<clock_shift> is given twice"),
    ('<measurement><clock_shift value="1"/></measurement><measurement/>',
     "<measurement>: is given 2 times"),
    ('<measurement name="pool"/>', r"takes no attributes, got \['name'\]"),
    ('<measurement>0.12</measurement>', "not text '0.12'"),
    ('<measurement><clock_shift value="1">s</clock_shift></measurement>',
     "<clock_shift>: takes attributes only"),
])
def test_bad_elements_are_refused_in_one_line_naming_file_and_element(xml, message):
    with pytest.raises(URDFStructureError, match=message) as info:
        parse_description(parse_urdf_text(_with(xml), path=None))
    assert "\n" not in str(info.value) and str(info.value).startswith("file '<string>'")


def test_the_writer_writes_what_the_reader_reads():
    R = rpy_to_matrix((0.3, -1.2, 2.5))
    spec = MeasurementSpec("vehicle", R, 0.25)
    import xml.etree.ElementTree as ET

    root = ET.fromstring(BASE)
    root.append(measurement_xml(spec))
    back = parse_measurement(root, [e.get("name") for e in root.findall("link")])
    np.testing.assert_allclose(back.imu_rotation, R, rtol=0, atol=1e-15)
    assert back.imu_link == "vehicle" and back.clock_shift == 0.25


@pytest.mark.parametrize("rpy", [(0.1, 0.2, 0.3), (-3.0, 1.4, -2.9), (0.5, np.pi / 2, 0.0),
                                 (0.2, -np.pi / 2, 0.7), (0.0, 0.0, 0.0)])
def test_rpy_and_matrix_are_inverses(rpy):
    R = rpy_to_matrix(rpy)
    np.testing.assert_allclose(rpy_to_matrix(matrix_to_rpy(R)), R, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("value", "message"), [
    (np.diag([1.0, 1.0, -1.0]), "not a rotation matrix"),
    (2 * np.eye(3), "not a rotation matrix"),
    (np.eye(2), "shape"),
    ((0.0, np.inf, 0.0), "finite"),
])
def test_a_spec_refuses_what_is_not_a_rotation(value, message):
    with pytest.raises(ValueError, match=message):
        MeasurementSpec("vehicle", value)
    with pytest.raises(ValueError, match="both its link and its rotation"):
        MeasurementSpec("vehicle")
    with pytest.raises(ValueError, match="clock_shift must be finite"):
        MeasurementSpec(clock_shift=float("nan"))


def test_uvms_info_prints_the_element(tmp_path, capsys):
    from uvms_pin.cli import main

    path = tmp_path / "measured.urdf"
    path.write_text(_with('<measurement><imu link="vehicle" rpy="0 0.02 0"/>'
                          '<clock_shift value="0.12"/></measurement>'))
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert ("measurement  IMU on link 'vehicle', rpy 0 0.02 0 rad; IMU/mocap clock 0.12 s "
            "behind the joint log (<measurement>: applied by uvms replay)") in out
    assert main(["info", str(bundled_urdf_path())]) == 0
    assert "measurement" not in capsys.readouterr().out
