"""The MJCF loads in MuJoCo with the project's rigid mass matrix; its drag is reported."""

from __future__ import annotations

import numpy as np
import pytest

from uvms_pin.export.mjcf_target import mujoco_dof_order
from uvms_pin.export.targets import export_model

import models

mujoco = pytest.importorskip("mujoco")


@pytest.mark.parametrize("name", ["bluerov2_heavy_alpha5", None, "rexrov_uuv"])
def test_rigid_mass_matrix_equals_the_projects(name, tmp_path, rng):
    uvms = models.uvms(name)
    result = export_model(uvms, "mjcf", tmp_path / "m.xml")
    model = mujoco.MjModel.from_xml_path(str(result.path))
    data = mujoco.MjData(model)
    order = mujoco_dof_order(uvms, model)
    assert model.nv == uvms.nv and sorted(order) == list(range(uvms.nv))
    for _ in range(3):
        q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv) * 0.5)
        x, y, z, w = q[3:7]
        data.qpos[:7] = [*q[:3], w, x, y, z]
        data.qpos[7:] = q[7:][order[6:] - 6]
        mujoco.mj_forward(model, data)
        M_mj = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M_mj)
        # MuJoCo's free-joint velocity is [v_W, w_B]; the project's [v_B, w_B]: v_B = R^T v_W
        S = np.eye(uvms.nv)
        S[:3, :3] = _R(q).T
        M_rigid = uvms.mass_matrix(q) - uvms.added_mass_matrix(q)
        expected = (S.T @ M_rigid @ S)[np.ix_(order, order)]
        np.testing.assert_allclose(M_mj, expected, rtol=0, atol=1e-10 * np.abs(expected).max())


def _R(q):
    from hydrodynamics.conventions import quaternion_to_matrix

    return quaternion_to_matrix(q[3:7])


def test_the_fitted_drag_is_closer_to_the_projects_than_mujocos_defaults(tmp_path):
    from uvms_pin.export.mjcf import to_mjcf
    from uvms_pin.export.mjcf_target import mujoco_fluid_force
    from uvms_pin.export.reference import reference_state

    uvms = models.uvms()
    result = export_model(uvms, "mjcf", tmp_path / "p.xml")
    ref = result.report["reference_motion"]
    q, v = reference_state(uvms)
    default = to_mjcf(uvms)
    D_default = -(mujoco_fluid_force(uvms, default, q, v)
                  - mujoco_fluid_force(uvms, default, q, v, zero_coefficients=True))
    D_project = np.array(ref["D v of the project [N, N m]"])
    fitted = ref["|D_mujoco - D_project| [N, N m]"]
    assert fitted < np.linalg.norm(D_default - D_project)
    assert "added-mass acceleration" in result.report_md.read_text()


def test_the_report_measures_that_mujoco_applies_no_buoyancy(tmp_path):
    ref = export_model(models.uvms(), "mjcf", tmp_path / "b.xml").report["reference_motion"]
    assert ref["MuJoCo's buoyancy at rest, |qfrc_fluid(q_ref, 0)| [N, N m]"] == 0.0
    assert ref["project's buoyancy lost, |Q_buoyancy(q_ref)| [N, N m]"] > 1000.0  # 175 L box
