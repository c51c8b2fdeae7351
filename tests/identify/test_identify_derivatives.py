"""The parameters' derivatives: of the dynamics (every parameter, every fluid term, a
current) and of whole trajectories, against central differences."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic import ROV2, catalog, problem_for, synthetic_setup

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.identify.model_at import ParametrizedModel
from uvms_pin.presets.bundled import resolve_model
from uvms_pin.sim.sensitivities import root_inertia_force

pytestmark = pytest.mark.slow  # cross-checks by differences: many models, many simulations

CURRENT = Fluid(current=(0.3, -0.1, 0.05))


@pytest.fixture(scope="module", params=["bundled", "rov2"])
def uvms(request) -> UVMS:
    path = resolve_model("bluerov2_heavy_alpha5") if request.param == "bundled" else ROV2
    return UVMS.from_urdf(path, fluid=CURRENT)


def _state(uvms: UVMS, seed: int = 3):
    rng = np.random.default_rng(seed)
    q = uvms.integrate(uvms.neutral(), rng.normal(scale=0.3, size=uvms.nv))
    return q, rng.normal(scale=0.4, size=uvms.nv), rng.normal(scale=0.5, size=uvms.nv)


def _dynamic(cat):
    return [s for s in cat.values() if not s.target.measurement]


def test_every_parameter_direction_equals_central_differences_of_the_dynamics(uvms) -> None:
    """d tau / dx of the direction (its core's RNEA + the root inertia term) equals the
    central difference of the inverse dynamics of the models at x +- h, to 1e-7 of the
    largest generalized force (h = 1e-4 in the fit coordinate; the truncation is h^2)."""
    cat = catalog(uvms)
    model = ParametrizedModel(uvms, list(cat.values()))
    values = {n: s.prior for n, s in cat.items()}
    q, v, a = _state(uvms)
    assert uvms.fluid.current is not None and np.any(uvms.fluid.current)
    for spec in _dynamic(cat):
        x = {spec.name: 0.1}
        at = {**values, spec.name: spec.value(0.1)}
        (direction,) = model.directions(at, x)
        tau = np.empty(uvms.nv)
        assert direction.core.inverse(q, v, a, tau) == 0
        if direction.root_inertia is not None:
            tau[:6] += root_inertia_force(direction.root_inertia, v[:6], a[:6])
        h = 1e-4
        plus = model.model_at({**values, spec.name: spec.value(0.1 + h)})
        minus = model.model_at({**values, spec.name: spec.value(0.1 - h)})
        fd = (plus.inverse_dynamics(q, v, a) - minus.inverse_dynamics(q, v, a)) / (2 * h)
        scale = np.abs(uvms.inverse_dynamics(q, v, a)).max()
        np.testing.assert_allclose(tau, fd, rtol=0, atol=1e-7 * scale, err_msg=spec.name)


def test_packing_is_affine_in_every_parameter(uvms) -> None:
    """The second differences of the packed constants vanish (module model_at)."""
    cat = catalog(uvms)
    model = ParametrizedModel(uvms, list(cat.values()))
    values = {n: s.prior for n, s in cat.items()}
    for spec in _dynamic(cat):
        p, h = spec.prior, 0.2 * abs(spec.prior) or spec.typical
        c = [model.model_at({**values, spec.name: p + k * h}).core.constants for k in (0, 1, 2)]
        for field in ("joint_fluid", "strips", "lines", "damping"):
            a, b, d = (getattr(x, field) for x in c)
            scale = max(1.0, np.abs(a).max()) if a.size else 1.0
            np.testing.assert_allclose(d - 2 * b + a, 0.0, atol=1e-12 * scale,
                                       err_msg=f"{spec.name} {field}")


def test_residual_jacobian_equals_differences_of_whole_simulations() -> None:
    """Every parameter's column of the residual Jacobian (the trajectory sensitivity
    chained with the measurement) equals the central difference of whole simulations
    (h = 1e-5; agreement to 1e-5 of the column's size: the simulations' truncation in h^2)."""
    uvms = UVMS.from_urdf(ROV2, fluid=CURRENT)
    setups = [synthetic_setup(uvms, "s0", 4.0, seed=0)]
    names = list(catalog(uvms))
    problem = problem_for(uvms, names, setups)
    x = np.random.default_rng(5).uniform(-0.3, 0.3, len(names))
    _, J = problem.evaluate(x)
    h = 1e-5
    floor = 1e-3 * np.abs(J).max()  # a column the trials hardly excite (yaw terms)
    for j, name in enumerate(names):
        e = np.zeros(len(x))
        e[j] = h
        r_plus = np.concatenate([r.r for r in problem.simulate(x + e)])
        r_minus = np.concatenate([r.r for r in problem.simulate(x - e)])
        fd = (r_plus - r_minus) / (2 * h) / problem.sigma
        size = max(np.abs(fd).max(), floor)
        np.testing.assert_allclose(J[:, j], fd, rtol=0, atol=1e-5 * size, err_msg=name)


def test_jacobian_with_the_mocap_rows_equals_differences_of_whole_simulations() -> None:
    """A vendored pool trial with mocap: the IMU's rows then the mocap's (weight 0.5)."""
    from pathlib import Path

    from uvms_pin.identify.run import IdentifyConfig, Session
    from uvms_pin.studies.replay.config import ReplayConfig

    trial = Path(__file__).resolve().parents[1] / "data" / "hinsdale" / "traj_alt_002-0"
    config = IdentifyConfig(replay=ReplayConfig(), mocap_weight=0.5)
    session = Session(config, [str(trial)], [], workers=1)
    assert session.train[0].mocap_t is not None
    names = ["cob_z", "quadratic_damping_pitch", "imu_pitch", "clock_shift"]
    problem = session.problem([session.catalog[n] for n in names], session.train)
    x = np.array([0.4, 0.2, 0.3, -0.2])
    r, J = problem.evaluate(x)
    imu_rows = 2 * problem.simulate(x)[0].samples
    assert r.size > imu_rows  # the mocap's rows follow the IMU's
    h = 1e-5
    for j, name in enumerate(names):
        e = np.zeros(len(x))
        e[j] = h
        fd = (np.concatenate([q.r for q in problem.simulate(x + e)])
              - np.concatenate([q.r for q in problem.simulate(x - e)])) / (2 * h) / problem.sigma
        np.testing.assert_allclose(J[:, j], fd, rtol=0, atol=1e-5 * np.abs(fd).max(),
                                   err_msg=name)
