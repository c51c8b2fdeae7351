"""A revolute joint without <limit>: refused in one line, or read as continuous on request."""

import numpy as np
import pytest

from uvms_pin.cli import EXIT_ERROR, main
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane.check import run_check
from uvms_pin.kane.system import KaneUVMS
from uvms_pin.system import UVMS

URDF = """<robot name="r">
  <link name="vehicle"><inertial><mass value="60"/>
    <inertia ixx="2" ixy="0" ixz="0" iyy="3" iyz="0" izz="3"/></inertial>
    <collision><geometry><box size="0.6 0.4 0.4"/></geometry></collision></link>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="vehicle"/><child link="arm"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
"""


@pytest.fixture
def path(tmp_path):
    p = tmp_path / "r.urdf"
    p.write_text(URDF)
    return p


@pytest.mark.cli
def test_refused_with_the_way_out(path, capsys):
    with pytest.raises(URDFStructureError, match=r"joint 'shoulder'.*needs a <limit>.*"
                                                 r"--continuous-unlimited"):
        UVMS.from_urdf(path)
    assert main(["info", str(path)]) == EXIT_ERROR
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--continuous-unlimited" in err


@pytest.mark.cli
def test_read_as_continuous_in_both_paths(path, capsys):
    uvms = UVMS.from_urdf(path, continuous_unlimited=True)
    kane = KaneUVMS.from_urdf(path, continuous_unlimited=True)
    assert uvms.description.joints["shoulder"].type == "continuous"
    assert np.isinf(uvms.joint_lower_limits[0]) and np.isinf(uvms.joint_upper_limits[0])
    q = uvms.neutral()
    q[7] = 7.0  # beyond any revolute range: an unlimited joint takes it
    v = np.zeros(uvms.nv)
    np.testing.assert_allclose(uvms.mass_matrix(q), kane.mass_matrix(q), rtol=1e-9, atol=1e-12)
    assert run_check(path, n_states=2, continuous_unlimited=True).passed
    assert main(["info", str(path), "--continuous-unlimited"]) == 0
    assert "continuous" in capsys.readouterr().out
    assert np.all(np.isfinite(uvms.forward_dynamics(q, v, np.zeros(uvms.nv))))
