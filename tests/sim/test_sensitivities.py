"""Replay sensitivities: exact d(vehicle state)/d(parameters) of a prescribed-joint run.

The parameters are values of the bundled BlueROV2 Heavy + Alpha 5 URDF, changed in the
file's text; each direction is the difference of the two perturbed models' packed
constants over the change (the packing is affine in these values: checked), the centre
of mass's root inertia derived by hand. The sensitivities are checked against central
differences of whole simulations of the perturbed models, with a current and every
fluid term on.
"""

from __future__ import annotations

import re
from dataclasses import fields

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, Fluid
from uvms_pin.errors import (
    ModelMismatchError,
    SimulationArgumentError,
    SimulationError,
    StateError,
)
from uvms_pin.native.packing import FluidArrays
from uvms_pin.presets.bundled import resolve_model
from uvms_pin.sim import QuinticWaypoints, SampledJointMotion, simulate
from uvms_pin.sim.sensitivities import (
    ParameterDirection,
    parameter_forces,
    replay_sensitivities,
    replay_sensitivities_reference,
    root_inertia_force,
)

PATH = resolve_model("bluerov2_heavy_alpha5")
TEXT = PATH.read_text()
FLUID = Fluid(current=(0.3, 0.1, 0.0))
DURATION, DT, OUTPUT_DT = 2.0, 0.01, 0.05


def _load(text: str) -> UVMS:
    return UVMS.from_urdf_text(text, fluid=FLUID, mesh_dirs=[PATH.parent])


def _motion() -> SampledJointMotion:
    t = np.linspace(0.0, 3.0, 151)
    y = np.stack([0.4 * np.sin(1.3 * t), 1.2 + 0.3 * np.sin(0.9 * t),
                  1.0 + 0.3 * np.cos(0.7 * t), 0.5 * np.sin(2.0 * t)], axis=1)
    return SampledJointMotion(t, y, cutoff_hz=None)


def _link_block(text: str, link: str) -> tuple[int, int]:
    start = text.index(f'<link name="{link}">')
    return start, text.index("</link>", start)


def _replace_in(text: str, link: str, pattern: str, value: float, group: int) -> str:
    """``text`` with the number in regex group ``group`` of ``pattern`` (once, in ``link``)
    replaced by ``value`` (exactly, by its repr)."""
    start, end = _link_block(text, link)
    block = text[start:end]
    matches = list(re.finditer(pattern, block, flags=re.S))
    assert len(matches) == 1, (link, pattern)
    m = matches[0]
    block = block[:m.start(group)] + repr(float(value)) + block[m.end(group):]
    return text[:start] + block + text[end:]


class Parameter:
    """One value of the URDF: its link, the regex that holds it, its nominal, its step."""

    def __init__(self, name, link, pattern, group, nominal, step, com_axis=None):
        self.name, self.link, self.pattern, self.group = name, link, pattern, group
        self.nominal, self.step, self.com_axis = nominal, step, com_axis

    def text(self, offset: float) -> str:
        return _replace_in(TEXT, self.link, self.pattern, self.nominal + offset, self.group)


_XYZ = r'xyz="(\S+) (\S+) (\S+)"'
_DAMPING = r'<{} value="(\S+) (\S+) (\S+) (\S+) (\S+) (\S+)" />'
# Steps: each the best of a scan over 0.1x-100x (the central difference's error against
# these sensitivities: O(step^2) truncation above, the simulations' round-off, ~1e-15
# of the state per sample over the step, below); at these steps it is 3e-9 to 6e-8 of
# the largest sensitivity, the tests' tolerance 1e-6.
PARAMETERS = [
    Parameter("volume", "vehicle", r'<hydrodynamics>\s*<volume value="(\S+)"', 1,
              0.013121364092, 3e-8),
    Parameter("cob_x", "vehicle", r"<center_of_buoyancy " + _XYZ, 1, 0.0074, 1e-6),
    Parameter("cob_z", "vehicle", r"<center_of_buoyancy " + _XYZ, 3, 0.02, 3e-6),
    Parameter("added_mass_pitch", "vehicle",
              r"<added_mass>\s*(?:\S+\s+){28}(\S+)", 1, 0.12, 3e-5),
    Parameter("linear_damping_roll", "vehicle", _DAMPING.format("linear_damping"), 4, 0.07,
              1e-4),
    Parameter("quadratic_damping_roll", "vehicle", _DAMPING.format("quadratic_damping"), 4,
              1.55, 1e-3),
    Parameter("drag_upper_arm", "alpha_upper_arm_link", r'<drag coefficient="(\S+)"', 1, 1.1,
              1e-3),
    Parameter("volume_upper_arm", "alpha_upper_arm_link",
              r'<hydrodynamics>.*?<volume value="(\S+)"', 1, 0.000203, 3e-8),
    Parameter("com_x", "vehicle", r"<inertial>\s*<origin " + _XYZ, 1, 0.0, 1e-6, com_axis=0),
    Parameter("com_z", "vehicle", r"<inertial>\s*<origin " + _XYZ, 3, 0.0, 3e-6, com_axis=2),
]
IDS = [p.name for p in PARAMETERS]


def _difference(plus: FluidArrays, minus: FluidArrays, step: float) -> FluidArrays:
    """(plus - minus) / step of every float array; the rest (flags, row starts) as plus."""
    out = {}
    for f in fields(plus):
        a, b = getattr(plus, f.name), getattr(minus, f.name)
        is_float = isinstance(a, np.ndarray) and a.dtype == np.float64 and f.name != "current_W"
        out[f.name] = (a - b) / step if is_float else a
    return FluidArrays(**out)


def com_root_inertia(mass: float, com: np.ndarray, axis: int) -> np.ndarray:
    """d I / d c_axis of a body of mass m, centre c, rotational inertia fixed about c.

    Pinocchio's ``I = [[m 1, -m [c]x], [m [c]x, I_c - m [c]x [c]x]]`` (linear first):
    ``dI = [[0, -m [dc]x], [m [dc]x, -m ([dc]x [c]x + [c]x [dc]x)]]``.
    """
    dc = np.zeros(3)
    dc[axis] = 1.0
    C, dC = pin.skew(np.asarray(com, dtype=float)), pin.skew(dc)
    out = np.zeros((6, 6))
    out[:3, 3:] = -mass * dC
    out[3:, :3] = mass * dC
    out[3:, 3:] = -mass * (dC @ C + C @ dC)
    return out


class Case:
    """The nominal model, its run and, per parameter, the perturbed models and direction."""

    def __init__(self):
        self.uvms = _load(TEXT)
        self.motion = _motion()
        q0 = self.uvms.neutral()
        q0[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.05, -0.08, 0.3)).coeffs()
        self.q0 = q0
        self.models = {p.name: (_load(p.text(p.step)), _load(p.text(-p.step)))
                       for p in PARAMETERS}
        self.directions = [self.direction(p) for p in PARAMETERS]

    def direction(self, p: Parameter) -> ParameterDirection:
        plus, minus = self.models[p.name]
        d = _difference(plus.core.constants, minus.core.constants, 2.0 * p.step)
        dI = None
        if p.com_axis is not None:  # the vehicle link is the root body, its frame the root's
            dI = com_root_inertia(13.17, np.zeros(3), p.com_axis)
        return ParameterDirection.from_constants(p.name, self.uvms, d, root_inertia=dI)

    def run(self, uvms: UVMS, **kwargs):
        return simulate(uvms, self.q0, None, DURATION, motion=self.motion, dt=DT,
                        output_dt=OUTPUT_DT, **kwargs)


@pytest.fixture(scope="module")
def case() -> Case:
    return Case()


@pytest.fixture(scope="module")
def sensitivities(case):
    return replay_sensitivities(case.uvms, case.q0, case.motion, DURATION, case.directions,
                                dt=DT, output_dt=OUTPUT_DT)


def _state(uvms: UVMS, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    q = pin.randomConfiguration(uvms.model, -np.ones(uvms.nq), np.ones(uvms.nq))
    return q, rng.uniform(-0.5, 0.5, uvms.nv), rng.uniform(-1.0, 1.0, uvms.nv)


# ---------------------------------------------------------------- the directions
@pytest.mark.parametrize("index", range(len(PARAMETERS)), ids=IDS)
def test_packing_is_affine_in_the_parameter(case, index):
    p = PARAMETERS[index]
    plus, minus = case.models[p.name]
    nominal = case.uvms.core.constants
    for f in fields(nominal):
        a, b, c = (getattr(m, f.name) for m in (plus.core.constants, nominal,
                                                  minus.core.constants))
        if not (isinstance(a, np.ndarray) and a.dtype == np.float64):
            np.testing.assert_array_equal(a, b)
            continue
        # round-off of the packing only: second differences ~1e-16 of the values
        second = np.abs(a - 2.0 * b + c).max(initial=0.0)
        assert second <= 1e-12 * max(np.abs(b).max(initial=0.0), 1.0), f.name


@pytest.mark.parametrize("index", range(len(PARAMETERS)), ids=IDS)
def test_parameter_forces_equal_differences_of_the_inverse_dynamics(case, rng, index):
    p = PARAMETERS[index]
    plus, minus = case.models[p.name]
    for _ in range(3):
        q, v, a = _state(case.uvms, rng)
        exact = parameter_forces([case.directions[index]], q, v, a)[:, 0]
        fd = (plus.inverse_dynamics(q, v, a) - minus.inverse_dynamics(q, v, a)) / (2 * p.step)
        # linear in the parameter (quadratic for the centre of mass's inertia, whose
        # central difference is exact too): only the round-off of tau / step is left
        scale = np.abs(plus.inverse_dynamics(q, v, a)).max() * 1e-14 / p.step
        np.testing.assert_allclose(exact, fd, rtol=1e-7, atol=scale)
        assert np.abs(exact).max() > 100 * scale


def test_com_root_inertia_is_the_derivative_of_pinocchios_inertia(rng):
    mass, c, Ic = 2.5, rng.uniform(-0.2, 0.2, 3), np.diag([0.1, 0.2, 0.3])
    for axis in range(3):
        e = np.eye(3)[axis]
        plus, minus = (pin.Inertia(mass, c + s * 1e-3 * e, Ic).matrix() for s in (1, -1))
        # the matrix is quadratic in c: the central difference is exact
        np.testing.assert_allclose((plus - minus) / 2e-3, com_root_inertia(mass, c, axis),
                                   atol=1e-12)


def test_com_root_inertia_is_the_change_of_the_models_root_inertia(case):
    frame = case.uvms.model.frames[case.uvms.model.getFrameId("vehicle")]
    assert frame.parentJoint == 1 and frame.placement.isIdentity()
    for p in PARAMETERS:
        if p.com_axis is None:
            continue
        plus, minus = (m.model.inertias[1].matrix() for m in case.models[p.name])
        np.testing.assert_allclose((plus - minus) / (2 * p.step),
                                   com_root_inertia(13.17, np.zeros(3), p.com_axis),
                                   atol=1e-9)


def test_root_inertia_term_is_pinocchios_rnea_and_leaves_the_joint_rows(case, rng):
    """Pinocchio's RNEA with the root body's centre moved (gravity off: the core's gravity
    is a fluid wrench): the root rows change by root_inertia_force, the joint rows not."""
    model = pin.Model(case.uvms.model)
    model.gravity.setZero()
    mass, c, Ic = 3.0, rng.uniform(-0.1, 0.1, 3), np.diag([0.1, 0.2, 0.3])
    q, v, a = _state(case.uvms, rng)
    tau = []
    for eps in (1e-4, -1e-4):
        m = pin.Model(model)
        m.inertias[1] = model.inertias[1] + pin.Inertia(mass, c + eps * np.eye(3)[1], Ic)
        tau.append(pin.rnea(m, m.createData(), q, v, a).copy())
    fd = (tau[0] - tau[1]) / 2e-4  # quadratic in c: exact to round-off
    np.testing.assert_allclose(fd[:6], root_inertia_force(com_root_inertia(mass, c, 1), v[:6],
                                                          a[:6]), rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(fd[6:], 0.0, atol=1e-9)


# ------------------------------------------------------------------ the runs
def _configuration_difference(uvms: UVMS, Q0: np.ndarray, Q1: np.ndarray) -> np.ndarray:
    """The vehicle tangents (N, 6) from Q0 to Q1: ``Q1 = Q0 (+) dq``."""
    return np.array([pin.difference(uvms.model, a, b)[:6] for a, b in zip(Q0, Q1)])


def _relative_error(exact: np.ndarray, approx: np.ndarray) -> float:
    return float(np.abs(exact - approx).max() / np.abs(exact).max())


def test_nominal_states_are_simulates_bit_for_bit(case, sensitivities):
    trajectory = case.run(case.uvms)
    np.testing.assert_array_equal(sensitivities.t, trajectory.t)
    np.testing.assert_array_equal(sensitivities.q, trajectory.q)
    np.testing.assert_array_equal(sensitivities.v, trajectory.v)
    assert sensitivities.dq.shape == (trajectory.t.size, 6, len(PARAMETERS))
    assert sensitivities.names == tuple(IDS)


@pytest.mark.parametrize("index", range(len(PARAMETERS)), ids=IDS)
def test_sensitivities_equal_central_differences_of_simulations(case, sensitivities, index):
    """Whole perturbed simulations, central differences. Tolerance 1e-6 of the largest
    sensitivity: at the steps of PARAMETERS the difference itself is within 3e-9 to 6e-8
    (its O(step^2) truncation and its round-off balanced)."""
    p = PARAMETERS[index]
    nominal = case.run(case.uvms)
    plus, minus = (case.run(m) for m in case.models[p.name])
    fd_q = (_configuration_difference(case.uvms, nominal.q, plus.q)
            - _configuration_difference(case.uvms, nominal.q, minus.q)) / (2 * p.step)
    fd_v = (plus.v[:, :6] - minus.v[:, :6]) / (2 * p.step)
    assert _relative_error(sensitivities.dq[:, :, index], fd_q) < 1e-6
    assert _relative_error(sensitivities.dv[:, :, index], fd_v) < 1e-6
    assert np.abs(fd_q).max() > 0.0


def test_compiled_run_equals_the_reference(case, rng):
    """The same chain rule in C++ and in Python: equal to round-off (1e-10 of each
    column's largest value), with a thrust and a nonzero S0."""
    thrust = np.array([5.0, -2.0, 3.0, 0.1, -0.2, 0.3])
    S0 = rng.standard_normal((12, len(PARAMETERS))) * 1e-3
    kwargs = dict(dt=DT, output_dt=0.1, S0=S0, thrust=thrust)
    compiled = replay_sensitivities(case.uvms, case.q0, case.motion, 1.0, case.directions,
                                    **kwargs)
    reference = replay_sensitivities_reference(case.uvms, case.q0, case.motion, 1.0,
                                               case.directions, **kwargs)
    np.testing.assert_array_equal(compiled.t, reference.t)
    np.testing.assert_allclose(compiled.q, reference.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(compiled.v, reference.v, rtol=0, atol=1e-12)
    for exact, port in ((reference.dq, compiled.dq), (reference.dv, compiled.dv)):
        scale = np.abs(exact).max(axis=(0, 1))
        assert np.all(np.abs(port - exact).max(axis=(0, 1)) <= 1e-10 * scale)
    trajectory = simulate(case.uvms, case.q0, None, 1.0, motion=case.motion, dt=DT,
                          output_dt=0.1, thrust=thrust)
    np.testing.assert_array_equal(compiled.q, trajectory.q)


def test_a_quintic_motion_runs_compiled_as_simulate(case):
    motion = QuinticWaypoints(times=np.array([0.0, 0.6, 1.2]),
                              waypoints=np.array([[0.0, 1.0, 1.0, 0.0], [0.3, 1.4, 0.8, 0.5],
                                                  [0.1, 1.1, 1.2, -0.2]]))
    run = replay_sensitivities(case.uvms, case.q0, motion, 1.2, case.directions[:2], dt=DT,
                               output_dt=0.1)
    ref = replay_sensitivities_reference(case.uvms, case.q0, motion, 1.2, case.directions[:2],
                                         dt=DT, output_dt=0.1)
    trajectory = simulate(case.uvms, case.q0, None, 1.2, motion=motion, dt=DT, output_dt=0.1)
    np.testing.assert_array_equal(run.q, trajectory.q)
    np.testing.assert_allclose(run.dq, ref.dq, rtol=0, atol=1e-10 * np.abs(ref.dq).max())


def test_initial_attitude_and_velocity_sensitivities_equal_perturbed_simulations(case):
    """S0's columns: a pitch of the initial attitude (dq_b = e_4) and an initial surge
    (dv_b = e_0), no forces; against simulations from q0 (+) +-eps e_4 and v0 = +-eps e_0."""
    S0 = np.zeros((12, 2))
    S0[4, 0] = 1.0
    S0[6, 1] = 1.0
    directions = [ParameterDirection("pitch0"), ParameterDirection("surge0")]
    run = replay_sensitivities(case.uvms, case.q0, case.motion, DURATION, directions, dt=DT,
                               output_dt=OUTPUT_DT, S0=S0)
    nominal = case.run(case.uvms)
    eps = 1e-5
    pitch = [simulate(case.uvms, case.uvms.integrate(case.q0, s * eps * np.eye(case.uvms.nv)[4]),
                      None, DURATION, motion=case.motion, dt=DT, output_dt=OUTPUT_DT)
             for s in (1, -1)]
    fd = (_configuration_difference(case.uvms, nominal.q, pitch[0].q)
          - _configuration_difference(case.uvms, nominal.q, pitch[1].q)) / (2 * eps)
    assert _relative_error(run.dq[:, :, 0], fd) < 1e-6
    np.testing.assert_allclose(run.dq[0, :, 0], np.eye(6)[4])
    surge = [simulate(case.uvms, case.q0, s * eps * np.eye(case.uvms.nv)[0], DURATION,
                      motion=case.motion, dt=DT, output_dt=OUTPUT_DT) for s in (1, -1)]
    assert _relative_error(run.dv[:, :, 1], (surge[0].v[:, :6] - surge[1].v[:, :6]) / (2 * eps)
                           ) < 1e-6


def test_no_parameter_gives_empty_sensitivities(case):
    run = replay_sensitivities(case.uvms, case.q0, case.motion, 0.5, [], dt=DT, output_dt=0.1)
    assert run.dq.shape == (6, 6, 0) and run.dv.shape == (6, 6, 0)
    trajectory = simulate(case.uvms, case.q0, None, 0.5, motion=case.motion, dt=DT,
                          output_dt=0.1)
    np.testing.assert_array_equal(run.t, trajectory.t)
    np.testing.assert_array_equal(run.q, trajectory.q)


# -------------------------------------------------------------------- bad input
def _call(case, **kwargs):
    args = dict(uvms=case.uvms, q0=case.q0, motion=case.motion, duration=0.2,
                directions=case.directions[:2], dt=DT, output_dt=0.1)
    args.update(kwargs)
    return replay_sensitivities(**args)


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(S0=np.zeros((12, 3))), StateError, r"S0 must be \(12, 2\)"),
    (dict(S0=np.full((12, 2), np.nan)), StateError, "S0 must be finite"),
    (dict(S0="x"), StateError, "S0"),
    (dict(q0=np.zeros(3)), StateError, None),
    (dict(dt=-1.0), SimulationArgumentError, "dt"),
    (dict(duration=0.0), SimulationArgumentError, "duration"),
    (dict(thrust=np.zeros(5)), StateError, "thrust"),
    (dict(thrust=lambda t, q, v: np.zeros(6)), SimulationArgumentError, "constant"),
    (dict(motion=None), SimulationArgumentError, "motion"),
    (dict(directions=["volume"]), SimulationArgumentError, "ParameterDirection"),
    (dict(motion=SampledJointMotion(np.linspace(0, 1, 20), np.zeros((20, 3)))),
     SimulationArgumentError, "the model has 4 joints"),
])
def test_bad_arguments_are_one_line_errors(case, kwargs, error, match):
    with pytest.raises(error, match=match) as info:
        _call(case, **kwargs)
    assert "\n" not in str(info.value)


def _buoyancy_direction(uvms: UVMS) -> ParameterDirection:
    constants = uvms.core.constants
    d = _difference(constants, constants, 1.0)
    jf = np.zeros_like(constants.joint_fluid)
    jf[1, 36] = 1.0  # rho g V of the root joint
    return ParameterDirection.from_constants("b", uvms, FluidArrays(
        **{**{f.name: getattr(d, f.name) for f in fields(d)}, "joint_fluid": jf}))


@pytest.mark.parametrize("other", [
    lambda: UVMS.from_urdf_text(TEXT, fluid=FLUID, mesh_dirs=[PATH.parent],
                                locked_joints=["alpha_axis_b"]),  # nv 9
    lambda: UVMS.from_urdf(),  # the paper's model: nv 10 too, other kinematics
], ids=["other-nv", "other-kinematics"])
def test_a_direction_of_another_model_is_refused(case, other):
    direction = _buoyancy_direction(other())
    with pytest.raises(ModelMismatchError, match="build it from this model"):
        _call(case, directions=[direction])
    with pytest.raises(ModelMismatchError, match="build it from this model"):
        replay_sensitivities_reference(case.uvms, case.q0, case.motion, 0.2, [direction])


def test_a_direction_of_the_model_itself_is_accepted(case):
    run = _call(case, directions=[_buoyancy_direction(case.uvms)])
    assert np.abs(run.dv).max() > 0.0


def test_a_direction_that_moves_geometry_or_rows_is_refused(case):
    constants = case.uvms.core.constants
    moved = FluidArrays(**{**{f.name: getattr(constants, f.name) for f in fields(constants)},
                           "strips": constants.strips.copy()})
    with pytest.raises(SimulationArgumentError, match="'point'"):
        ParameterDirection.from_constants("points", case.uvms, moved)
    fewer = FluidArrays(**{**{f.name: getattr(constants, f.name) for f in fields(constants)},
                           "strips": np.zeros((0, constants.strips.shape[1]))})
    with pytest.raises(SimulationArgumentError):
        ParameterDirection.from_constants("rows", case.uvms, fewer)
    with pytest.raises(SimulationArgumentError, match="FluidArrays"):
        ParameterDirection.from_constants("dict", case.uvms, {"joint_fluid": 1.0})


@pytest.mark.parametrize("root_inertia", [np.zeros((6, 5)), np.triu(np.ones((6, 6))),
                                          np.full((6, 6), np.inf), "x"])
def test_a_bad_root_inertia_is_refused(root_inertia):
    with pytest.raises(SimulationArgumentError, match="root_inertia"):
        ParameterDirection("com", root_inertia=root_inertia)


def test_a_motion_the_stepper_does_not_run_is_refused_by_the_compiled_run(case):
    class Still:
        def positions(self, t):
            return np.array([0.0, 1.0, 1.0, 0.0])

        def velocities(self, t):
            return np.zeros(4)

        def accelerations(self, t):
            return np.zeros(4)

    with pytest.raises(SimulationArgumentError, match="replay_sensitivities_reference"):
        _call(case, motion=Still())
    run = replay_sensitivities_reference(case.uvms, case.q0, Still(), 0.05, [], dt=DT,
                                         output_dt=DT)
    assert run.q.shape == (6, case.uvms.nq)


def test_a_diverging_run_raises_with_its_time(case):
    with pytest.raises(SimulationError, match="diverged") as info:  # 500 N on ~30 kg
        _call(case, max_speed=2.0, duration=1.0, thrust=[500.0, 0, 0, 0, 0, 0])
    assert info.value.time is not None and 0.03 < info.value.time < 0.3


def test_concurrent_runs_on_one_model_give_the_serial_results(case):
    """The compiled run releases the GIL and leases its own workspace: two threads on one
    model (and the same direction cores) give the serial run's arrays bit for bit."""
    from concurrent.futures import ThreadPoolExecutor

    def run(thrust):
        return replay_sensitivities(case.uvms, case.q0, case.motion, 0.5, case.directions,
                                    dt=DT, output_dt=0.1, thrust=thrust)

    thrusts = [np.zeros(6), np.array([3.0, 0, 0, 0, 0, 0.1])]
    serial = [run(f) for f in thrusts]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(run, thrusts))
    for a, b in zip(serial, threaded):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.dq, b.dq)
        np.testing.assert_array_equal(a.dv, b.dv)
