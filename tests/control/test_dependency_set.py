"""The dependency set in which Crocoddyl's compiled models work, and its import-time check.

Crocoddyl 3.2's compiled ``StateMultibody`` and ``DifferentialActionModelFreeFwdDynamics``
on a free-floating model give ``pin.aba`` and Pinocchio's manifold operations exactly with
the installed pin (4.0: the libpinocchio its wheels are built against); another pair is
refused at import with one line naming it, before any compiled Crocoddyl code runs.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest
import tomllib

from uvms_pin import UVMS
from uvms_pin.control.crocoddyl import _crocoddyl  # the compiled module it loaded
from uvms_pin.control.versions import (
    REQUIRED,
    DependencyError,
    check_build,
    check_versions,
    library_versions,
)

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("which", ["bluerov2_heavy_alpha5", "humanoid"])
def test_crocoddyls_compiled_models_give_pinocchios_aba_on_a_free_floating_model(which):
    model = (UVMS.from_urdf(which).model if which != "humanoid"
             else pin.buildSampleModelHumanoidRandom())
    assert model.joints[1].shortname() == "JointModelFreeFlyer"
    state = crocoddyl.StateMultibody(model)
    actuation = crocoddyl.ActuationModelFull(state)
    dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(
        state, actuation, crocoddyl.CostModelSum(state, actuation.nu))
    data = dam.createData()
    rng = np.random.default_rng(1)
    for _ in range(3):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        v, u = rng.normal(size=model.nv), rng.normal(size=model.nv)
        x = np.concatenate([q, v])
        dam.calc(data, x, u)
        assert np.all(np.isfinite(data.xout))
        np.testing.assert_array_equal(data.xout, pin.aba(model, model.createData(), q, v, u))
        dx = 0.1 * rng.normal(size=2 * model.nv)  # a turn below pi: log(exp(dx)) = dx
        np.testing.assert_allclose(state.integrate(x, dx)[:model.nq],
                                   pin.integrate(model, q, dx[:model.nv]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(state.diff(x, state.integrate(x, dx)), dx, atol=1e-12)


def test_the_installed_set_is_the_one_pyproject_pins():
    dependencies = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    pins = dict(d.replace(" ", "").split("==") for d in dependencies if "==" in d)
    assert pins["pin"].startswith(REQUIRED["pin"]) and pins["libpinocchio"] == pins["pin"]
    assert pins["crocoddyl"].startswith(REQUIRED["crocoddyl"])
    assert pins["libcrocoddyl"] == pins["crocoddyl"]
    assert pin.__version__ == pins["pin"] and crocoddyl.__version__ == pins["crocoddyl"]
    check_versions(pin.__version__, crocoddyl.__version__)
    assert library_versions() == (pins["libpinocchio"], pins["libcrocoddyl"])
    check_build(_crocoddyl.PINOCCHIO_VERSION, _crocoddyl.CROCODDYL_VERSION, pin.__version__,
                crocoddyl.__version__)


def test_a_mismatched_pair_is_refused_by_name():
    with pytest.raises(DependencyError, match=r"need pin 4\.0\.x with crocoddyl 3\.2\.x.*"
                                              r"found pin 4\.1\.0: pip install"):
        check_versions("4.1.0", "3.2.1")
    with pytest.raises(DependencyError, match=r"found crocoddyl 3\.3\.0"):
        check_versions("4.0.0", "3.3.0")
    with pytest.raises(DependencyError, match=r"built against pinocchio 4\.0\.0 .* pin 4\.1\.0"):
        check_build("4.0.0", "3.2.1", "4.1.0", "3.2.1")


@pytest.mark.slow  # a subprocess: about 3 s
def test_the_import_refuses_a_mismatched_pin_in_one_line():
    code = ("import pinocchio\npinocchio.__version__ = '4.1.0'\n"
            "try:\n    import uvms_pin.control.crocoddyl\n"
            "except ImportError as e:\n"
            "    from uvms_pin.errors import UVMSError\n"
            "    assert isinstance(e, UVMSError), type(e)\n    print(e)\n"
            "import sys\nassert 'uvms_pin.native._crocoddyl' not in sys.modules\n")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout.strip()
    assert "found pin 4.1.0" in out and "\n" not in out
