"""The compiled constrained step against the Python one (its specification).

Each run steps the Python :class:`ConstrainedStepper` and, from the same state at every
step, the compiled :class:`CompiledConstrainedStepper` (``_core.ConstrainedStep``): the
two agree on q, v, the impacts, the solver and the determinate forces to the solver's
tolerance (1e-6 N s on the impulses). The four normal forces of a rigid body on four
coplanar skids are statically indeterminate (the ADMM, started elsewhere, lands on
another point of the same set): there their resultant is compared, and each step's
generalized impulse through v.
"""

from __future__ import annotations

import numpy as np
import pytest
from contact_states import light_vehicle

from hydrodynamics import Fluid
from uvms_pin.contact import ContactError, PlaneContact, PointAnchor, Weld
from uvms_pin.contact.settings import ContactSettings
from uvms_pin.sim.compiled_constrained import (
    CompiledConstrainedStepper,
    constrained_stepper,
)
from uvms_pin.sim.constrained import ConstrainedStepper
from uvms_pin.sim.simulator import Simulator

import models

LIGHT = Fluid(rho=500.0)
ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(0.2, 0.15, -0.15), (0.2, -0.15, -0.15), (-0.2, 0.15, -0.15),
                  (-0.2, -0.15, -0.15)])
#: The Python and compiled steps from one state: |dv| [m/s, rad/s]. Each solve leaves
#: the rows' velocities within the ADMM's 1e-6 (m/s) of the cones, so two solves differ
#: by up to 2e-6 m/s at a point, 2e-5 rad/s over the 0.1 m lever arms here.
V_TOL = 2e-5


def _compare(uvms, constraints, q0, v0, steps, dt, tau=None, settings=None,
             warm_start=False):
    """Step the reference; at each step the compiled step from the same state agrees.

    Cold, the compiled ADMM runs the Python one's iterations: every force agrees. Warm,
    it ends elsewhere in the set of solutions: the points' forces agree by their sum.
    """
    kwargs = {} if settings is None else {"settings": settings}
    ref = ConstrainedStepper(uvms, constraints, q0, **kwargs)
    fast = CompiledConstrainedStepper(uvms, constraints, q0, **kwargs, warm_start=warm_start)
    q, v = np.array(q0, dtype=float), np.array(v0, dtype=float)
    q1c, v1c = np.zeros(uvms.nq), np.zeros(uvms.nv)
    worst, m_max = 0.0, float(np.abs(uvms.mass_matrix(q)).max())
    for k in range(steps):
        u = np.zeros(uvms.nv) if tau is None else tau(k, q, v)
        impacts = fast.impacts  # a second step from the same state: not counted
        assert fast.step_into(q, v, u, dt, q1c, v1c)  # compiled, not handed back
        fast.impacts = impacts
        q1, v1, a, forces = ref.step(q, v, u, dt)
        q2, v2, a2, forces2 = fast.step(q, v, u, dt)
        np.testing.assert_allclose(v1c, v2, atol=V_TOL, rtol=0)  # (warm-started anew)
        np.testing.assert_allclose(v2, v1, atol=V_TOL, rtol=0)
        np.testing.assert_allclose(uvms.difference(q1, q2), 0.0, atol=V_TOL * dt, rtol=0)
        assert forces2.solver == forces.solver
        assert forces2.multipliers.shape == forces.multipliers.shape
        # impulses within M's largest entry times the 2e-6 m/s of the two solves
        f_tol = m_max * 2e-6 / dt
        total = np.zeros((2, 3))  # the points' forces summed (world), both steps
        for spec, f1, f2 in zip(ref.bound, forces, forces2, strict=True):
            if isinstance(spec, PlaneContact):  # zero where inactive
                np.testing.assert_array_equal(f1 == 0.0, f2 == 0.0)
            if not warm_start or isinstance(spec, Weld):
                np.testing.assert_allclose(f2, f1, atol=f_tol, rtol=0)
            if not isinstance(spec, Weld):
                total += [f1.reshape(-1, 3).sum(axis=0), f2.reshape(-1, 3).sum(axis=0)]
        np.testing.assert_allclose(total[1], total[0], atol=f_tol, rtol=0)
        worst = max(worst, float(np.abs(v2 - v1).max()))
        q, v = q1, v1
    assert fast.impacts == ref.impacts
    return q, v, ref, worst


@pytest.mark.parametrize("warm_start", [False, True], ids=["cold", "warm"])
def test_four_skids_dropped_and_at_rest(warm_start):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    contacts = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.02, mu=0.5)]
    q, v, ref, worst = _compare(uvms, contacts, q0, np.zeros(6), 240, 0.005,
                                warm_start=warm_start)
    assert ref.impacts >= 1  # the touch-down is in the run
    assert np.abs(v).max() < 1e-4  # and the rest
    print(f"largest |dv| {worst:.3g}")


def test_warm_started_the_skids_stay_on_the_plane_at_rest():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    contacts = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.02, mu=0.5)]
    fast = CompiledConstrainedStepper(uvms, contacts, q0, warm_start=True)
    q, v, tau = q0.copy(), np.zeros(6), np.zeros(6)
    rows, iterations = [], []
    for _ in range(1600):  # 8 s: the drop (about 0.3 s), then at rest
        assert fast.step_into(q, v, tau, 0.005, q, v)
        rows.append(fast._info[0])
        iterations.append(fast._info[1])
    # Pinocchio's ADMM warm-started to 1e-6 lets a skid creep off within about 300 steps
    assert np.all(np.array(rows[200:]) == 12)  # all four skids in contact throughout
    assert np.abs(v).max() < 1e-6
    assert np.mean(iterations[200:]) < 5  # the cold solve takes 29
    weight = (uvms.total_mass - LIGHT.rho * uvms.total_volume) * LIGHT.g
    _, _, _, forces = fast.step(q, v, tau, 0.005)
    assert forces[0][:, 2].sum() == pytest.approx(weight, rel=1e-5)


def test_a_weld_in_a_current():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q0 = uvms.neutral()

    def tau(k, q, v):
        out = uvms.nonlinear_effects(q, np.zeros(uvms.nv))
        out[:6] = 0.0
        return out

    v0 = np.zeros(uvms.nv)
    v0[6] = 0.2  # an arm joint moving: the weld carries its reaction
    _compare(uvms, [Weld("vehicle")], q0, v0, 60, 0.01, tau)


def test_an_anchor():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.0, 0.2, 0.0)),
                       locked_joints=ARM)
    v0 = np.array([0.1, 0.0, -0.05, 0.0, 0.2, 0.0])  # an impact at the first step
    _, _, ref, _ = _compare(uvms, [PointAnchor("vehicle", point=(0.2, 0.0, 0.1))],
                            uvms.neutral(), v0, 60, 0.01)
    assert ref.impacts == 1


def test_a_push_that_slips():
    uvms = light_vehicle()
    corners = np.array([(x, y, -0.05) for x in (-0.15, 0.15) for y in (-0.1, 0.1)])
    weight = (2.0 - 1025.0 * 0.001) * 9.8
    push = np.zeros(6)
    push[1] = 2.0 * 0.3 * weight  # above the friction bound
    q, _, _, _ = _compare(uvms, [PlaneContact("body", corners, offset=-0.05, mu=0.3)],
                          uvms.neutral(), np.zeros(6), 80, 0.01, lambda k, q, v: push)
    assert q[1] > 0.01  # it slid


def test_a_mixed_set():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    contacts = [PlaneContact("vehicle", SKIDS[:2], offset=q0[2] - 0.15 - 0.005, mu=0.4),
                PointAnchor("vehicle", point=(-0.2, 0.0, 0.0))]
    _compare(uvms, contacts, q0, np.zeros(6), 80, 0.005)
    _compare(uvms, contacts, q0, np.zeros(6), 80, 0.005, warm_start=True)


def test_the_simulator_steps_compiled_and_matches_the_python_run():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    contacts = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.01, mu=0.5)]
    sim = Simulator(uvms, dt=0.005, q0=q0, record_every=10, contacts=contacts)
    assert isinstance(sim._stepper, CompiledConstrainedStepper)
    ref = ConstrainedStepper(uvms, contacts, q0)
    q, v = q0.copy(), np.zeros(6)
    for _ in range(100):
        sim.step()
        q, v, _, _ = ref.step(q, v, np.zeros(6), 0.005)
    # the impact check is at 1e-6 m/s, the solver's tolerance: past the touch-down the
    # count depends on the residuals (the compiled step, warm-started, sits below it)
    assert sim.impacts >= 1 and ref.impacts >= 1
    # the whole runs: the steps 2e-5 apart at most, then the same rest, within the creep
    # of sticking solved to 1e-6 (test_contact_stepping: < 1e-5 over 8 s)
    np.testing.assert_allclose(sim.v, v, atol=1e-5)
    np.testing.assert_allclose(uvms.difference(q, sim.q), 0.0, atol=1e-5)
    normal = sim.trajectory().constraint_forces["0"][-1, :, 2].sum()
    weight = (uvms.total_mass - LIGHT.rho * uvms.total_volume) * LIGHT.g
    assert normal == pytest.approx(weight, rel=1e-3)


def test_the_python_step_is_kept_on_request():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q0 = uvms.neutral()
    assert type(constrained_stepper(uvms, [Weld("vehicle")], q0, compiled=False)) \
        is ConstrainedStepper
    assert isinstance(constrained_stepper(uvms, [Weld("vehicle")], q0),
                      CompiledConstrainedStepper)


def _errors(make, call):
    """The one-line errors of the reference and the compiled stepper for one misuse."""
    messages = []
    for cls in (ConstrainedStepper, CompiledConstrainedStepper):
        with pytest.raises(Exception) as info:
            call(make(cls))
        assert "\n" not in str(info.value)
        messages.append((type(info.value), str(info.value)))
    return messages


@pytest.mark.parametrize("case", ["q-size", "v-nan", "redundant", "not-converged"])
def test_bad_input_gives_the_same_one_line_errors(case):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    skids = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.001, mu=0.5)]
    v0 = np.zeros(6)
    v0[2] = -0.5
    constraints, settings = skids, ContactSettings(tolerance=1e-6)
    q, v = q0, v0
    if case == "q-size":
        q = q0[:-1]
    elif case == "v-nan":
        v = np.full(6, np.nan)
    elif case == "redundant":  # a weld and an anchor of one frame: rank-deficient rows
        constraints = [Weld("vehicle"), PointAnchor("vehicle")]
    else:  # one ADMM iteration cannot stop the fall
        settings = ContactSettings(tolerance=1e-9, max_iterations=1)
    q = q.copy()
    q[2] -= 0.003 if case == "not-converged" else 0.0
    messages = _errors(lambda cls: cls(uvms, constraints, q0, settings),
                       lambda stepper: stepper.step(q, v, np.zeros(6), 0.005))
    assert messages[0] == messages[1]
    if case == "not-converged":
        assert messages[0][0] is ContactError


def test_one_stepper_stepped_from_two_threads_gives_the_serial_steps():
    from concurrent.futures import ThreadPoolExecutor

    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    contacts = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15, mu=0.5)]
    fast = CompiledConstrainedStepper(uvms, contacts, q0)  # cold: each step its own
    states = [(q0 + np.r_[0, 0, -1e-4 * k, 0, 0, 0, 0], np.r_[0, 0, -0.01 * k, 0, 0, 0])
              for k in range(8)]
    serial = [fast.step(q, v, np.zeros(6), 0.005)[:2] for q, v in states]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda s: fast.step(s[0], s[1], np.zeros(6), 0.005)[:2],
                                 states * 4))
    for k, (q1, v1) in enumerate(threaded):
        np.testing.assert_array_equal(q1, serial[k % 8][0])
        np.testing.assert_array_equal(v1, serial[k % 8][1])
