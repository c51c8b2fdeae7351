"""Identified values written back into a URDF read back as the model's values (the contract).

For each quantity and each dialect (the project's <hydrodynamics> in the bundled BlueROV2
+ Alpha 5, a UUV Simulator block in the RexROV, a gz-sim block in the Tethys), the text
written loads with UVMS.from_urdf_text and the model's value equals the edit to 1e-12;
everything else is unchanged; what has no unambiguous place is refused in one line.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from uvms_pin import HydroModelWarning
from uvms_pin.errors import URDFError, WriteBackError
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.rpy import rpy_to_matrix
from uvms_pin.readers.write_back import ModelEdit, write_back, write_back_file
from uvms_pin.system import UVMS

from helpers import random_state

pytestmark = pytest.mark.filterwarnings("ignore::uvms_pin.errors.HydroModelWarning")

ROOT = Path(__file__).resolve().parents[2]
BLUEROV = bundled_urdf_path("bluerov2_heavy_alpha5")
REXROV = ROOT / "tests" / "data" / "rexrov_uuv.urdf"
TETHYS = ROOT / "tests" / "data" / "tethys_gz.urdf"
REX = "rexrov/base_link"
TOL = dict(rtol=1e-12, atol=1e-12)
FIELDS = ("mass", "com_L", "volume", "cob_L", "added_mass_L", "linear_damping_L",
          "quadratic_damping_L", "forward_speed_damping_L")


def _load(text: str) -> UVMS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)  # the RexROV's, the gz-sim's
        return UVMS.from_urdf_text(text)


def _model(path: Path) -> UVMS:
    return _load(path.read_text())


MODELS = {}


def _before(path: Path) -> UVMS:
    if path not in MODELS:
        MODELS[path] = _model(path)
    return MODELS[path]


def _written(path: Path, *edits: ModelEdit) -> UVMS:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroModelWarning)
        return _load(write_back(path, list(edits)))


def _row(uvms: UVMS, link: str) -> int:
    return uvms.bodies.names.index(link)


def _assert_unchanged(before: UVMS, after: UVMS, changed: dict[str, tuple[str, ...]]) -> None:
    """Every body field equal, except those named per link; the strips too, unless named."""
    a, b = before.body_arrays, after.body_arrays
    assert before.bodies.names == after.bodies.names
    for field in FIELDS:
        keep = [i for i, name in enumerate(before.bodies.names)
                if field not in changed.get(name, ())]
        np.testing.assert_array_equal(getattr(a, field)[keep], getattr(b, field)[keep], field)
    if not any("strips" in fields for fields in changed.values()):
        np.testing.assert_array_equal(a.strips.coef, b.strips.coef)
        np.testing.assert_array_equal(a.segments.coef, b.segments.coef)
    if not any("inertia" in fields for fields in changed.values()):
        for ia, ib in zip(before.model.inertias, after.model.inertias):
            np.testing.assert_array_equal(ia.toDynamicParameters(), ib.toDynamicParameters())


@pytest.mark.parametrize("path", [BLUEROV, REXROV, TETHYS], ids=["element", "uuv", "gz"])
def test_a_write_back_without_edits_changes_nothing(path):
    before = _before(path)
    after = _written(path)
    _assert_unchanged(before, after, {})
    rng = np.random.default_rng(7)
    for _ in range(3):
        q, v, _ = random_state(before, rng)
        np.testing.assert_allclose(after.mass_matrix(q), before.mass_matrix(q), **TOL)
        np.testing.assert_allclose(after.nonlinear_effects(q, v),
                                   before.nonlinear_effects(q, v), **TOL)
    assert after.description.thrusters == before.description.thrusters
    assert after.fluid.rho == before.fluid.rho
    assert after.measurement.empty


# ------------------------------------------------------------ the project's <hydrodynamics>
def test_element_volume_and_center_of_buoyancy_are_the_links_own_before_its_lumped_loads():
    before = _before(BLUEROV)
    lumped = before.description.links["vehicle"].override.lumped
    V, c = 0.0125, np.array([0.005, -0.002, 0.03])
    after = _written(BLUEROV, ModelEdit("volume", V, "vehicle"),
                     ModelEdit("center_of_buoyancy", c, "vehicle"))
    override = after.description.links["vehicle"].override
    assert override.volume == V
    np.testing.assert_array_equal(override.center_of_buoyancy, c)
    V_total = V + sum(load.volume for load in lumped)
    body = after.bodies["vehicle"]
    assert body.volume == pytest.approx(V_total, rel=1e-12)
    moment = V * c + sum(load.volume * np.asarray(load.position_L) for load in lumped)
    np.testing.assert_allclose(body.center_of_buoyancy_L, moment / V_total, **TOL)
    _assert_unchanged(before, after, {"vehicle": ("volume", "cob_L")})


def test_element_added_mass_and_damping_diagonals():
    before = _before(BLUEROV)
    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    M_A = A @ A.T * 0.01
    D, Q = np.array([4.5, 6.0, 5.5, 0.08, 0.09, 0.1]), np.array([17, 22, 35, 1.4, 1.6, 1.5])
    after = _written(BLUEROV, ModelEdit("added_mass", M_A, "alpha_upper_arm_link"),
                     ModelEdit("linear_damping", D, "vehicle"),
                     ModelEdit("quadratic_damping", Q, "vehicle"))
    np.testing.assert_allclose(after.bodies["alpha_upper_arm_link"].added_mass_L, M_A, **TOL)
    i = _row(after, "vehicle")
    np.testing.assert_allclose(after.body_arrays.linear_damping_L[i], np.diag(D), **TOL)
    np.testing.assert_allclose(after.body_arrays.quadratic_damping_L[i], np.diag(Q), **TOL)
    _assert_unchanged(before, after, {"alpha_upper_arm_link": ("added_mass_L",),
                                      "vehicle": ("linear_damping_L", "quadratic_damping_L")})


def test_element_damping_on_a_link_without_one_and_a_full_matrix_keeps_its_other_entries():
    before = _before(BLUEROV)
    Q = np.array([0.1, 0.2, 0.3, 0.001, 0.002, 0.003])
    after = _written(BLUEROV, ModelEdit("quadratic_damping", Q, "alpha_forearm_link"))
    i = _row(after, "alpha_forearm_link")
    np.testing.assert_allclose(after.body_arrays.quadratic_damping_L[i], np.diag(Q), **TOL)
    # its <drag coefficient> is given, so its strips stay (both act, docs/urdf.md)
    _assert_unchanged(before, after, {"alpha_forearm_link": ("quadratic_damping_L",)})
    full = np.diag([4.0, 6.0, 5.0, 0.07, 0.07, 0.07])
    full[0, 4] = full[4, 0] = 0.01
    text = BLUEROV.read_text().replace(
        'linear_damping value="4.03 6.22 5.18 0.07 0.07 0.07"',
        'linear_damping value="' + " ".join(repr(float(x)) for x in full.ravel()) + '"')
    D = np.array([4.5, 6.5, 5.5, 0.08, 0.08, 0.08])
    written = _load(write_back(text, [ModelEdit("linear_damping", D, "vehicle")]))
    expected = full.copy()
    expected[np.diag_indices(6)] = D
    np.testing.assert_allclose(written.body_arrays.linear_damping_L[_row(written, "vehicle")],
                               expected, **TOL)


def test_element_drag_coefficient_scales_the_strips():
    before = _before(BLUEROV)
    after = _written(BLUEROV, ModelEdit("drag_coefficient", 0.9, "alpha_forearm_link"),
                     ModelEdit("drag_coefficient", 0.8, "vehicle"))
    assert set(after.bodies["alpha_forearm_link"].hydro.drag_coefficients) == {0.9}
    old, new = before.bodies["alpha_forearm_link"].hydro, after.bodies["alpha_forearm_link"].hydro
    np.testing.assert_allclose(new.strips.coef, old.strips.coef * 0.9 / 1.1, **TOL)
    # the vehicle had a damping law and no C_D: a C_D brings its strips (both act)
    assert set(after.bodies["vehicle"].hydro.drag_coefficients) == {0.8}
    assert len(before.bodies["vehicle"].hydro.drag_coefficients) == 0
    _assert_unchanged(before, after, {"alpha_forearm_link": ("strips",),
                                      "vehicle": ("strips",)})


def test_center_of_mass_is_the_inertial_origin_with_the_inertia_about_it_unchanged():
    before = _before(BLUEROV)
    c = np.array([0.004, -0.002, 0.012])
    shoulder = before.model.getJointId("alpha_axis_e")
    after = _written(BLUEROV, ModelEdit("center_of_mass", c, "alpha_shoulder_link"))
    np.testing.assert_allclose(after.model.inertias[shoulder].lever, c, **TOL)
    np.testing.assert_array_equal(after.model.inertias[shoulder].inertia,
                                  before.model.inertias[shoulder].inertia)
    assert after.model.inertias[shoulder].mass == before.model.inertias[shoulder].mass
    # the vehicle's body also holds its lumped loads and the fixed arm base: its center of
    # mass moves by m_link delta / m_body
    delta = np.array([0.01, 0.0, -0.02])
    moved = _written(BLUEROV, ModelEdit("center_of_mass", delta, "vehicle"))
    body = before.model.inertias[1]
    np.testing.assert_allclose(moved.model.inertias[1].lever - body.lever,
                               13.17 * delta / body.mass, **TOL)
    _assert_unchanged(before, after, {"alpha_shoulder_link": ("com_L", "inertia")})


# ------------------------------------------------------------------ a UUV Simulator block
def test_uuv_block_values_read_back_in_the_projects_convention():
    before = _before(REXROV)
    V, c = 1.9, np.array([0.01, -0.02, 0.29])
    M_A = np.diag([800.0, 1300, 3700, 540, 850, 230])
    M_A[0, 4] = M_A[4, 0] = -150.0  # FLU: the block's FRD entry is +150
    M_A[1, 3] = M_A[3, 1] = 400.0
    D, Q = np.array([70.0, 60, 700, 260, 300, 100]), np.array([700.0, 900, 1800, 600, 700, 500])
    text = write_back(REXROV, [ModelEdit("volume", V, REX), ModelEdit("center_of_buoyancy", c, REX),
                               ModelEdit("added_mass", M_A, REX),
                               ModelEdit("linear_damping", D, REX),
                               ModelEdit("quadratic_damping", Q, REX)])
    assert "<hydrodynamics>" not in text  # all in the block, as read
    block = text.split("<robot", 1)[1]
    assert "150.0" in block.split("<added_mass>")[1].split("\n")[1]  # FRD sign in the block
    after = _load(text)
    body, i = after.bodies[REX], _row(after, REX)
    assert body.volume == pytest.approx(V, rel=1e-12)
    np.testing.assert_allclose(body.center_of_buoyancy_L, c, **TOL)
    np.testing.assert_allclose(body.added_mass_L, M_A, **TOL)
    np.testing.assert_allclose(after.body_arrays.linear_damping_L[i], np.diag(D), **TOL)
    np.testing.assert_allclose(after.body_arrays.quadratic_damping_L[i], np.diag(Q), **TOL)
    _assert_unchanged(before, after, {REX: ("volume", "cob_L", "added_mass_L",
                                            "linear_damping_L", "quadratic_damping_L")})
    com = _load(write_back(REXROV, [ModelEdit("center_of_mass", (0.0, 0.0, -0.1), REX)]))
    np.testing.assert_allclose(com.model.inertias[1].lever, [0.0, 0.0, -0.1], **TOL)


UUV_SCALED = """<robot name="scaled"><link name="hull"><inertial><mass value="40"/>
  <inertia ixx="2" ixy="0" ixz="0" iyy="3" iyz="0" izz="3"/></inertial>
  <collision><geometry><box size="0.8 0.5 0.4"/></geometry></collision></link>
  <gazebo><plugin name="uuv" filename="libuuv_underwater_object_ros_plugin.so">
    <link name="hull"><neutrally_buoyant>1</neutrally_buoyant><volume>0.03</volume>
      <hydrodynamic_model><type>fossen</type>
        <added_mass>1 0 0 0 0 0 0 2 0 0 0 0 0 0 3 0 0 0 0 0 0 0.1 0 0 0 0 0 0 0.2 0
          0 0 0 0 0 0.3</added_mass>
        <linear_damping>-1 -2 -3 -0.1 -0.2 -0.3</linear_damping>
        <quadratic_damping>-4 0 0 0 0 0 0 -5 0 0 0 0.5 0 0 -6 0 0 0 0 0 0 -0.4 0 0
          0 0 0 0 -0.5 0 0 0 0 0 0 -0.6</quadratic_damping>
        <scaling_volume>2</scaling_volume><offset_volume>0.001</offset_volume>
        <scaling_added_mass>1.5</scaling_added_mass><offset_added_mass>0.5</offset_added_mass>
        <scaling_damping>0.5</scaling_damping><offset_linear_damping>-0.25</offset_linear_damping>
        <offset_nonlin_damping>-1</offset_nonlin_damping>
      </hydrodynamic_model></link></plugin></gazebo></robot>"""


def test_uuv_block_scalings_offsets_and_neutral_buoyancy_are_inverted():
    V, M_A = 0.045, np.diag([10.0, 20, 30, 1, 2, 3])
    D, Q = np.array([5.0, 6, 7, 0.5, 0.6, 0.7]), np.array([8.0, 9, 10, 0.8, 0.9, 1.0])
    text = write_back(UUV_SCALED, [ModelEdit("volume", V, "hull"),
                                   ModelEdit("added_mass", M_A, "hull"),
                                   ModelEdit("linear_damping", D, "hull"),
                                   ModelEdit("quadratic_damping", Q, "hull")])
    assert "<neutrally_buoyant>0</neutrally_buoyant>" in text
    assert "<neutrally_buoyant> set to 0" in text.split("<robot")[0]  # said in the header
    after = _load(text)
    body, i = after.bodies["hull"], 0
    assert body.volume == pytest.approx(V, rel=1e-12)
    np.testing.assert_allclose(body.added_mass_L, M_A, **TOL)
    np.testing.assert_allclose(after.body_arrays.linear_damping_L[i], np.diag(D), **TOL)
    np.testing.assert_allclose(after.body_arrays.quadratic_damping_L[i], np.diag(Q), **TOL)
    hints = after.description.hydro_parameters.links["hull"].hints
    assert "quadratic_damping off-diagonal" in hints  # the 0.5 it never applies, kept


def test_uuv_block_without_a_model_gets_a_fossen_one_and_a_type_that_overwrites_is_refused():
    bare = UUV_SCALED.split("<hydrodynamic_model>")[0] + "</link></plugin></gazebo></robot>"
    Q = np.array([8.0, 9, 10, 0.8, 0.9, 1.0])
    text = write_back(bare, [ModelEdit("quadratic_damping", Q, "hull")])
    assert "<type>fossen</type>" in text
    np.testing.assert_allclose(_load(text).body_arrays.quadratic_damping_L[0], np.diag(Q), **TOL)
    sphere = bare.replace("</link></plugin>", "<hydrodynamic_model><type>sphere</type>"
                                              "<radius>0.3</radius></hydrodynamic_model>"
                                              "</link></plugin>")
    with pytest.raises(WriteBackError, match="<type>sphere</type> overwrites the added mass"):
        write_back(sphere, [ModelEdit("added_mass", np.eye(6), "hull")])


# ----------------------------------------------------------------------- a gz-sim block
def test_gz_block_values_read_back_with_gz_sims_names_and_signs():
    before = _before(TETHYS)
    M_A = np.diag([5.0, 120, 130, 0.5, 30, 35])
    M_A[1, 5] = M_A[5, 1] = 4.0
    D, Q = np.array([1.0, 2, 3, 0.1, 0.2, 0.3]), np.array([7.0, 600, 610, 0.2, 630, 640])
    with pytest.warns(HydroModelWarning, match="off-diagonal terms"):
        text = write_back(TETHYS, [ModelEdit("added_mass", M_A, "base_link"),
                                   ModelEdit("linear_damping", D, "base_link"),
                                   ModelEdit("quadratic_damping", Q, "base_link")])
    assert "<yDotR>-4.0</yDotR>" in text and "<nDotV>-4.0</nDotV>" in text
    assert "<xU>-1.0</xU>" in text and "<nRabsR>-640.0</nRabsR>" in text
    after = _load(text)
    np.testing.assert_allclose(after.bodies["base_link"].added_mass_L, M_A, **TOL)
    np.testing.assert_allclose(after.body_arrays.linear_damping_L[0], np.diag(D), **TOL)
    np.testing.assert_allclose(after.body_arrays.quadratic_damping_L[0], np.diag(Q), **TOL)
    _assert_unchanged(before, after, {"base_link": ("added_mass_L", "linear_damping_L",
                                                    "quadratic_damping_L")})
    com = _load(write_back(TETHYS, [ModelEdit("center_of_mass", (0.05, 0.0, -0.01),
                                              "base_link")]))
    np.testing.assert_allclose(com.model.inertias[1].lever, [0.05, 0.0, -0.01], **TOL)


@pytest.mark.parametrize(("path", "link", "quantity", "value", "message"), [
    (TETHYS, "base_link", "volume", 0.15, "gz-sim takes the volume and center of buoyancy "
                                          "from the link's collision shapes"),
    (TETHYS, "base_link", "center_of_buoyancy", (0, 0, 0.01), "no element for the center of "
                                                              "buoyancy"),
    (TETHYS, "base_link", "drag_coefficient", 1.0, "no element for the drag coefficient"),
    (REXROV, REX, "drag_coefficient", 1.0, "a UUV Simulator block has no drag coefficient"),
])
def test_a_value_a_block_has_no_place_for_is_refused(path, link, quantity, value, message):
    with pytest.raises(WriteBackError, match=message) as info:
        write_back(path, [ModelEdit(quantity, value, link)])
    assert "\n" not in str(info.value) and str(info.value).startswith(f"file '{path}', link")
    assert "<hydrodynamics> next to the block is refused" in str(info.value)


# ---------------------------------------------------------------- the robot's <measurement>
@pytest.mark.parametrize("path", [BLUEROV, REXROV, TETHYS], ids=["element", "uuv", "gz"])
def test_the_imu_rotation_and_the_clock_shift_are_created_then_replaced(path):
    R = rpy_to_matrix((0.01, -0.02, 0.03))
    first = write_back(path, [ModelEdit("imu_rotation", R), ModelEdit("clock_shift", 0.12)])
    m = _load(first).measurement
    assert m.imu_link == _before(path).description.root_link and m.clock_shift == 0.12
    np.testing.assert_allclose(m.imu_rotation, R, **TOL)
    again = _load(write_back(first, [ModelEdit("clock_shift", -0.04)]))
    assert again.measurement.clock_shift == -0.04
    np.testing.assert_allclose(again.measurement.imu_rotation, R, **TOL)  # kept
    assert write_back(first, []).split("<robot", 1)[1].count("<measurement>") == 1
    rpy = _load(write_back(first, [ModelEdit("imu_rotation", (0.0, 0.02, 0.0))])).measurement
    np.testing.assert_allclose(rpy.imu_rpy, [0.0, 0.02, 0.0], **TOL)


def test_an_imu_rotation_without_a_link_is_the_vehicle_frames():
    """R_BI (the IMU in the vehicle frame, what a fit identifies) replaces an <imu> given on
    another link: the element then names the root link, and the replay's R_BI is the value."""
    from uvms_pin.studies.replay.setup import imu_rotation_in_body

    on_base = write_back(BLUEROV, [ModelEdit("imu_rotation", (0.1, 0.0, 0.0),
                                             "alpha_base_link")])
    assert _load(on_base).measurement.imu_link == "alpha_base_link"
    R_BI = rpy_to_matrix((0.0, 0.02, -0.01))
    uvms = _load(write_back(on_base, [ModelEdit("imu_rotation", R_BI)]))
    assert uvms.measurement.imu_link == "vehicle"
    np.testing.assert_allclose(imu_rotation_in_body(uvms, uvms.measurement), R_BI, **TOL)


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(("edit", "message"), [
    (dict(quantity="mass", value=1.0, link="vehicle"), "edit 'mass' of link 'vehicle': "
                                                       "unknown quantity"),
    (dict(quantity="volume", value=1.0), "needs the link"),
    (dict(quantity="volume", value=np.nan, link="vehicle"), "must be finite"),
    (dict(quantity="volume", value=-1.0, link="vehicle"), "must be > 0"),
    (dict(quantity="center_of_mass", value=(0, 0), link="vehicle"), r"shape \(3,\)"),
    (dict(quantity="linear_damping", value=np.eye(6), link="vehicle"), r"shape \(6,\)"),
    (dict(quantity="added_mass", value=np.triu(np.ones((6, 6))), link="vehicle"),
     "must be symmetric"),
    (dict(quantity="imu_rotation", value=2 * np.eye(3)), "not a rotation matrix"),
    (dict(quantity="clock_shift", value=np.inf), "must be finite"),
    (dict(quantity="clock_shift", value=0.1, link="vehicle"), "a value of the robot"),
])
def test_a_bad_edit_is_one_line(edit, message):
    with pytest.raises(WriteBackError, match=message) as info:
        ModelEdit(**edit)
    assert "\n" not in str(info.value) and isinstance(info.value, URDFError)


@pytest.mark.parametrize(("edits", "message"), [
    ([ModelEdit("volume", 0.01, "nowhere")], "link 'nowhere' volume: link 'nowhere' is not a "
                                             "link of the model"),
    ([ModelEdit("volume", 0.01, "vehicle"), ModelEdit("volume", 0.02, "vehicle")],
     "is given twice"),
    ([ModelEdit("imu_rotation", np.eye(3), "nowhere")], "<imu link='nowhere'>"),
    ([ModelEdit("added_mass", -np.eye(6), "vehicle")], "refused when read: .*added_mass"),
])
def test_bad_edits_of_a_file_are_one_line_naming_the_file(edits, message):
    with pytest.raises(WriteBackError, match=message) as info:
        write_back(BLUEROV, edits)
    assert "\n" not in str(info.value) and str(info.value).startswith(f"file '{BLUEROV}'")


CALDUS = ("<robot name='caldus_like'><link name='base'/><link name='hull'><inertial>"
          "<mass value='40'/><inertia ixx='2' ixy='0' ixz='0' iyy='3' iyz='0' izz='3'/>"
          "</inertial><collision><geometry><box size='0.8 0.5 0.4'/></geometry></collision>"
          "</link><link name='sensor'><inertial><mass value='1'/><inertia ixx='1' ixy='0' "
          "ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
          "<joint name='mount' type='fixed'><parent link='base'/><child link='hull'/></joint>"
          "<joint name='s' type='fixed'><parent link='hull'/><child link='sensor'/></joint>"
          "<gazebo><plugin name='uuv' filename='libuuv_underwater_object_ros_plugin.so'>"
          "<link name='base'><neutrally_buoyant>1</neutrally_buoyant></link></plugin>"
          "</gazebo></robot>")


def test_a_link_merged_into_a_blocks_body_and_a_massless_frame_are_refused():
    with pytest.raises(WriteBackError, match="is fixed to link 'base', whose plugin block "
                                             "describes the body"):
        write_back(CALDUS, [ModelEdit("volume", 0.04, "hull")])
    with pytest.raises(WriteBackError, match="has no <inertial>: a massless frame"):
        write_back(CALDUS, [ModelEdit("center_of_mass", (0, 0, 0), "base")])
    volume = _load(write_back(CALDUS, [ModelEdit("volume", 0.05, "base")]))
    assert volume.bodies["base"].volume == pytest.approx(0.05, rel=1e-12)


def test_a_freefloating_link_is_refused():
    g500 = ("<robot name='g500'><link name='base_link'><inertial><mass value='100'/>"
            "<inertia ixx='10' ixy='0' ixz='0' iyy='20' iyz='0' izz='20'/></inertial>"
            "<collision><geometry><box size='1.5 0.7 0.7'/></geometry></collision>"
            "<buoyancy><compensation>1.01</compensation></buoyancy></link></robot>")
    with pytest.raises(WriteBackError, match="freefloating_gazebo's <buoyancy>/<fluid> is not "
                                             "supported"):
        write_back(g500, [ModelEdit("volume", 0.1, "base_link")])


# ------------------------------------------------------------------- files, xacro, header
def test_the_header_names_the_tool_and_each_change_and_keeps_the_files_comments():
    text = write_back(REXROV, [ModelEdit("volume", 1.9, REX), ModelEdit("clock_shift", 0.12)])
    head, body = text.split("<robot", 1)
    assert head.startswith('<?xml version="1.0"?>\n<!-- written by uvms identify from')
    assert f"link '{REX}' volume: 1.83826 -> 1.9 (UUV block <link><volume>)" in head
    assert ("robot clock_shift [s]: not in the file -> 0.12 (<measurement><clock_shift "
            "value>)") in head
    assert "The RexROV of UUV Simulator, flattened" in head  # the file's own comment kept
    assert "2 value(s) changed" in head and "--" not in head.replace("<!--", "").replace(
        "-->", "")


def test_a_xacro_model_is_written_expanded_and_a_file_atomically(tmp_path):
    xacro = tmp_path / "cube.urdf.xacro"
    xacro.write_text("""<robot name="cube" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="side" value="0.5"/>
  <link name="cube"><inertial><mass value="${1000 * side**3}"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="${side} ${side} ${side}"/></geometry></collision>
  </link></robot>""")
    (tmp_path / "out").mkdir()
    out = write_back_file(tmp_path / "out" / "identified.urdf", xacro,
                          [ModelEdit("volume", 0.12, "cube"), ModelEdit("clock_shift", 0.2)])
    text = out.read_text()
    assert "${" not in text and 'box size="0.5 0.5 0.5"' in text
    uvms = UVMS.from_urdf(out)
    assert uvms.bodies["cube"].volume == 0.12 and uvms.measurement.clock_shift == 0.2
    assert not list(out.parent.glob("*.tmp*"))


def test_relative_mesh_paths_follow_the_written_file(tmp_path):
    import trimesh

    source = tmp_path / "model"
    (source / "meshes").mkdir(parents=True)
    trimesh.creation.box(extents=(0.4, 0.3, 0.2)).export(source / "meshes" / "hull.stl")
    (source / "hull.urdf").write_text(
        "<robot name='m'><link name='hull'><inertial><mass value='24'/><inertia ixx='1' "
        "ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial><collision><geometry><mesh "
        "filename='meshes/hull.stl'/></geometry></collision></link></robot>")
    (tmp_path / "fit").mkdir()
    out = write_back_file(tmp_path / "fit" / "identified.urdf", source / "hull.urdf",
                          [ModelEdit("volume", 0.025, "hull")])
    assert "filename=\"../model/meshes/hull.stl\"" in out.read_text()
    uvms = UVMS.from_urdf(out, package_paths={"model": source})  # its folder, as for mount
    assert uvms.bodies["hull"].volume == 0.025


def test_the_kane_path_reads_the_written_values_as_the_pinocchio_path(tmp_path):
    from uvms_pin.kane.check import run_check

    rng = np.random.default_rng(11)
    A = rng.normal(size=(6, 6))
    out = write_back_file(tmp_path / "identified.urdf", BLUEROV, [
        ModelEdit("volume", 0.0125, "vehicle"),
        ModelEdit("center_of_buoyancy", (0.002, 0.0, 0.02), "vehicle"),
        ModelEdit("center_of_mass", (0.003, -0.001, -0.01), "vehicle"),
        ModelEdit("added_mass", A @ A.T * 0.001, "alpha_wrist_link"),
        ModelEdit("linear_damping", [4.5, 6.0, 5.5, 0.08, 0.09, 0.1], "vehicle"),
        ModelEdit("quadratic_damping", [17, 22, 35, 1.4, 1.6, 1.5], "vehicle"),
        ModelEdit("drag_coefficient", 0.95, "alpha_upper_arm_link"),
        ModelEdit("imu_rotation", (0.01, -0.02, 0.0), "vehicle"),
        ModelEdit("clock_shift", 0.12)])
    assert run_check(out, n_states=2).passed


def test_a_replay_of_the_written_model_uses_its_clock_shift(tmp_path):
    from uvms_pin.data import read_trial, sample_trial
    from uvms_pin.studies.replay import ReplayConfig, replay_setup
    from uvms_pin.studies.replay.trial import load_model

    out = write_back_file(tmp_path / "identified.urdf", BLUEROV,
                          [ModelEdit("clock_shift", 0.12),
                           ModelEdit("imu_rotation", (0.0, 0.02, 0.0), "vehicle")])
    setup = replay_setup(read_trial(sample_trial()), ReplayConfig(model=str(out)),
                         load_model(str(out)))
    assert setup.time_shift == 0.12 and setup.time_shift_source.startswith("model")
    np.testing.assert_allclose(setup.R_BI, rpy_to_matrix((0.0, 0.02, 0.0)), **TOL)
