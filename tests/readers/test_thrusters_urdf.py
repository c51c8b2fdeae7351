"""The <thruster> URDF element: read, checked, refused with one-line errors."""

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.thrusters import ThrustCurve, ThrusterError, ThrusterSpec

BASE = bundled_urdf_path().read_text()


def _with(xml: str) -> str:
    return BASE.replace("</robot>", xml + "\n</robot>")


def test_thrusters_are_read_with_normalized_axis_and_curve():
    text = _with('<thruster name="a" link="vehicle" xyz="-0.35 0.25 0" axis="2 0 0" '
                 'min_thrust_cmd="-30" max_thrust_cmd="40"/>'
                 '<thruster name="b" link="upper_arm_link" axis="0 0 1" min_thrust_cmd="-1" '
                 'max_thrust_cmd="1"><thrust_curve command="-1 0 1" thrust="-20 0 25"/>'
                 '</thruster>')
    uvms = UVMS.from_urdf_text(text)
    a, b = uvms.thrusters
    assert a.axis == (1.0, 0.0, 0.0) and a.xyz == (-0.35, 0.25, 0.0)
    assert (a.min_force, a.max_force) == (-30.0, 40.0)
    assert b.link == "upper_arm_link" and b.xyz == (0.0, 0.0, 0.0)
    assert (b.min_force, b.max_force) == (-20.0, 25.0)
    np.testing.assert_allclose(b.force([0.5, -0.5, 2.0]), [12.5, -10.0, 25.0])
    np.testing.assert_allclose(b.command(b.force([0.3, -0.7])), [0.3, -0.7])


@pytest.mark.parametrize(("xml", "message"), [
    ('<thruster link="vehicle" axis="1 0 0" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "non-empty name"),
    ('<thruster name="t" link="nowhere" axis="1 0 0" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "thruster 't': link 'nowhere' is not a link of the model"),
    ('<thruster name="t" link="vehicle" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "thruster 't': axis is missing"),
    ('<thruster name="t" link="vehicle" axis="0 0 0" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "axis .* has zero length"),
    ('<thruster name="t" link="vehicle" axis="1 0 nan" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "axis must be 3 numbers, got '1 0 nan'"),
    ('<thruster name="t" link="vehicle" xyz="1 2" axis="1 0 0" min_thrust_cmd="0" '
     'max_thrust_cmd="1"/>', "xyz must be 3 numbers"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="2" max_thrust_cmd="1"/>',
     "min_thrust_cmd 2 > max_thrust_cmd 1"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" max_thrust_cmd="1"/>',
     "min_thrust_cmd is missing"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="0" max_thrust_cmd="1" '
     'min="0"/>', r"unknown attribute\(s\) \['min'\]"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="-1" max_thrust_cmd="1">'
     '<thrust_curve command="-1 0 1" thrust="-2 3 1"/></thruster>', "strictly increasing"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="-2" max_thrust_cmd="1">'
     '<thrust_curve command="-1 0 1" thrust="-2 0 1"/></thruster>',
     r"command limits \[-2, 1\] leave the thrust curve's commands \[-1, 1\]"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="0" max_thrust_cmd="1">'
     '<rpm value="3"/></thruster>', "unknown child <rpm>"),
    ('<thruster name="t" link="vehicle" axis="1 0 0" min_thrust_cmd="0" max_thrust_cmd="1"/>'
     '<thruster name="t" link="vehicle" axis="0 1 0" min_thrust_cmd="0" max_thrust_cmd="1"/>',
     "thruster 't': is defined twice"),
])
def test_bad_thrusters_are_refused_naming_what_is_wrong(xml, message):
    with pytest.raises(URDFStructureError, match=message) as info:
        UVMS.from_urdf_text(_with(xml))
    assert "\n" not in str(info.value)


def test_spec_checks_itself():
    with pytest.raises(ThrusterError, match="zero length"):
        ThrusterSpec("t", "vehicle", (0, 0, 0), (0, 0, 0), -1, 1)
    with pytest.raises(ThrusterError, match="as many commands as thrusts"):
        ThrustCurve((0.0, 1.0), (0.0,))


def test_bundled_bluerov2_has_the_eight_t200s():
    from uvms_pin.presets.thruster_layouts import KGF, T200_16V

    uvms = UVMS.from_urdf(bundled_urdf_path("bluerov2_heavy_alpha5"))
    assert [t.name for t in uvms.thrusters] == [f"thruster{k}" for k in range(1, 9)]
    t1 = uvms.thrusters[0]
    assert t1.max_force == pytest.approx(5.25 * KGF) and t1.min_force == pytest.approx(-4.1 * KGF)
    np.testing.assert_allclose(t1.curve.thrust, T200_16V.thrust, rtol=1e-12)
    assert np.linalg.matrix_rank(uvms.thruster_matrix(uvms.neutral())) == 6
