"""Non-finite results are never returned: StateError naming the input, or a load error.

Issue 12, "Non-finite values": before the fix ``forward_dynamics`` with v[0] = 1e200
returned NaN, a position of 1e300 reported "the mass matrix is not positive-definite"
and a URDF whose products overflow (a vehicle mass of 1e308, a joint origin of
1e300) failed with "internal: the compiled core's model differs".
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from uvms_pin import UVMS, HydroModelError, StateError, URDFStructureError

import models

TOO_LARGE = "has entries too large for finite dynamics"


def _state(uvms, seed: int = 12):
    rng = np.random.default_rng(seed)
    q = uvms.neutral()
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    return q, rng.normal(size=uvms.nv), rng.normal(size=uvms.nv)


def _fast_calls(uvms):
    """Methods on the compiled path, as functions of (q, v, x)."""
    return {
        "forward_dynamics": uvms.forward_dynamics,
        "inverse_dynamics": uvms.inverse_dynamics,
        "nonlinear_effects": lambda q, v, x: uvms.nonlinear_effects(q, v),
        "mass_matrix_and_bias": lambda q, v, x: uvms.mass_matrix_and_bias(q, v),
        "hydro_generalized_forces": uvms.hydro_generalized_forces,
        "prescribed_joint_dynamics": lambda q, v, x: uvms.prescribed_joint_dynamics(
            q, v, x[6:], x[:6]),
        "kinetic_energy": lambda q, v, x: uvms.kinetic_energy(q, v),
        "body_wrenches": uvms.body_wrenches,
        "joint_external_forces": uvms.joint_external_forces,
        "reference_terms": uvms.reference_terms,
        "forward_dynamics_batch": lambda q, v, x: uvms.forward_dynamics_batch(
            q[None], v[None], x[None]),
        "inverse_dynamics_batch": lambda q, v, x: uvms.inverse_dynamics_batch(
            q[None], v[None], x[None]),
        "nonlinear_effects_batch": lambda q, v, x: uvms.nonlinear_effects_batch(
            q[None], v[None]),
    }


NAMES = [
    "forward_dynamics", "inverse_dynamics", "nonlinear_effects", "mass_matrix_and_bias",
    "hydro_generalized_forces", "prescribed_joint_dynamics", "kinetic_energy",
    "body_wrenches", "joint_external_forces", "reference_terms", "forward_dynamics_batch",
    "inverse_dynamics_batch", "nonlinear_effects_batch",
]


@pytest.mark.parametrize("name", NAMES)
def test_a_huge_speed_names_v(bundled, name):
    q, v, x = _state(bundled)
    v[0] = 1e200  # drag ~ |v|^2 overflows
    # (a batch names its argument V and the row)
    with pytest.raises(StateError, match="(?i)" + re.escape("v has entries too large for "
                                                            "finite dynamics: |v[0]| = 1e+200")):
        _fast_calls(bundled)[name](q, v, x)


@pytest.mark.parametrize("name", NAMES + ["mass_matrix", "mass_matrix_batch", "potential"])
def test_a_huge_position_gives_finite_results_or_names_q(bundled, name):
    # forming M (the world-frame Jacobian ~ |p|) overflows; paths that use LOCAL
    # quantities only (inverse dynamics, body wrenches) stay finite, and that is right
    q, v, x = _state(bundled)
    q[2] = 1e300
    calls = _fast_calls(bundled)
    calls["mass_matrix"] = lambda q, v, x: bundled.mass_matrix(q)
    calls["mass_matrix_batch"] = lambda q, v, x: bundled.mass_matrix_batch(q[None])
    calls["potential"] = lambda q, v, x: bundled.potential_energy(q)
    try:
        out = calls[name](q, v, x)
    except StateError as exc:
        assert re.search("(?i)" + re.escape("q has entries too large for finite dynamics: "
                                            "|q[2]| = 1e+300"), str(exc)), str(exc)
    else:
        assert all(np.all(np.isfinite(a)) for a in _numbers(out))


def _numbers(result) -> list[np.ndarray]:
    if isinstance(result, dict):
        return [x for value in result.values() for x in _numbers(value)]
    if isinstance(result, (tuple, list)):
        return [x for value in result for x in _numbers(value)]
    if hasattr(result, "vector"):
        return [np.asarray(result.vector)]
    if hasattr(result, "tau") and hasattr(result, "a"):
        return [result.a, result.tau]
    return [np.asarray(result, dtype=float)]


@pytest.mark.parametrize("name", ["forward_dynamics", "nonlinear_effects", "mass_matrix",
                                  "forward_dynamics_batch"])
def test_a_huge_position_is_not_reported_as_not_positive_definite(bundled, name):
    # the reported case: "the mass matrix is not positive-definite" for a 1e300 position.
    # The recursions of the compiled core work in the joints' local frames, where the
    # vehicle's position does not enter (a uniform current and gravity): the result is
    # the one at the origin, finite, to round-off
    q, v, x = _state(bundled)
    calls = _fast_calls(bundled)
    calls["mass_matrix"] = lambda q, v, x: bundled.mass_matrix(q)
    at_origin = np.asarray(calls[name](q, v, x), dtype=float)
    q[1] = 1e300
    far = np.asarray(calls[name](q, v, x), dtype=float)
    assert np.all(np.isfinite(far))
    np.testing.assert_allclose(far, at_origin, rtol=1e-12, atol=1e-12 * np.abs(at_origin).max())


def test_the_batch_names_the_row(bundled):
    q, v, x = _state(bundled)
    V = np.tile(v, (4, 1))
    V[2, 7] = -3e250
    with pytest.raises(StateError, match=re.escape("row 2 (of 1 such rows): V has entries too "
                                                   "large for finite dynamics: |V[7]| = 3e+250")):
        bundled.forward_dynamics_batch(np.tile(q, (4, 1)), V, np.tile(x, (4, 1)))


def test_integrate_overflow_names_the_input(bundled):
    q = bundled.neutral()
    q[0] = 1.5e308
    dv = np.zeros(bundled.nv)
    dv[0] = 1.5e308
    with pytest.raises(StateError, match=TOO_LARGE):
        bundled.integrate(q, dv)


def test_results_below_the_overflow_are_returned(bundled):
    q, v, x = _state(bundled)
    v[0] = 1e100  # large, but drag ~ 1e200 stays finite
    a = bundled.forward_dynamics(q, v, x)
    assert np.all(np.isfinite(a)) and abs(a[0]) > 1e150


def test_simulate_from_a_huge_speed_is_a_clear_error(bundled):
    from uvms_pin import SimulationError
    from uvms_pin.sim import simulate

    q, v, _ = _state(bundled)
    v[0] = 1e200
    with pytest.raises((StateError, SimulationError), match=TOO_LARGE):
        simulate(bundled, q, v, 0.01, dt=0.005, max_speed=1e300)


# ---------------------------------------------------------------- at load time
def _urdf_text(**replace: str) -> str:
    from uvms_pin.readers import read_urdf

    text = read_urdf(None).text
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


def _vehicle_mass() -> str:
    from uvms_pin.readers import read_urdf

    return re.search(r'<mass value="[^"]+"\s*/>', read_urdf(None).text).group(0)


def test_a_vehicle_mass_of_1e308_is_refused_at_load():
    old = _vehicle_mass()
    # refused by the description's load limits (robust-model), before any dynamics
    with pytest.raises(URDFStructureError, match="mass 1e\\+308 exceeds the limit"):
        UVMS.from_urdf_text(_urdf_text(**{old: '<mass value="1e308"/>'}))


def test_a_joint_origin_of_1e300_is_refused_at_load():
    from uvms_pin.readers import read_urdf

    text = read_urdf(None).text
    joint = re.search(r'<joint name="[^"]+" type="revolute">.*?<origin xyz="([^"]+)"', text,
                      re.S)
    old = f'<origin xyz="{joint.group(1)}"'
    start = joint.start()
    text = text[:start] + text[start:].replace(old, '<origin xyz="1e300 0 0"', 1)
    with pytest.raises(URDFStructureError, match="exceeds the limit"):
        UVMS.from_urdf_text(text)


def test_hydrodynamic_values_that_overflow_are_refused_at_load(bundled):
    import dataclasses

    from uvms_pin.dynamics.fast import FastDynamics

    arrays = bundled.body_arrays
    with np.errstate(over="ignore"):
        huge = arrays.added_mass_L * 1e307
    with pytest.raises(HydroModelError, match="model values too large for finite dynamics"):
        FastDynamics(bundled.model, dataclasses.replace(arrays, added_mass_L=huge),
                     bundled.fluid, bundled.hydro)


# ------------------------------------------------------------------- the Kane path
@pytest.fixture(scope="module")
def kane():

    return models.kane()


@pytest.mark.parametrize("name", ["forward_dynamics", "inverse_dynamics", "nonlinear_effects",
                                  "generalized_forces", "kane_forces"])
def test_kane_a_huge_speed_names_v(kane, name):
    # before: NaN returned, or scipy's "array must not contain infs or NaNs"
    q = kane.neutral()
    v = np.zeros(kane.nv)
    v[0] = 1e200
    call = getattr(kane, name)
    with pytest.raises(StateError, match=re.escape("v has entries too large for finite "
                                                   "dynamics: |v[0]| = 1e+200")):
        call(q, v, np.zeros(kane.nv)) if name != "nonlinear_effects" else call(q, v)


def test_huge_forces_and_accelerations_name_tau_and_a(bundled):
    q, v = bundled.neutral(), np.zeros(bundled.nv)
    x = np.full(bundled.nv, 1.7e308)
    x[1::2] *= -1.0  # M^-1 x and M x overflow
    with pytest.raises(StateError, match=re.escape("tau has entries too large for finite "
                                                   "dynamics: |tau[0]| = 1.7e+308")):
        bundled.forward_dynamics(q, v, x)
    with pytest.raises(StateError, match=re.escape("a has entries too large for finite "
                                                   "dynamics: |a[0]| = 1.7e+308")):
        bundled.inverse_dynamics(q, v, x)
    with pytest.raises(StateError, match="joint_accelerations has entries too large"):
        bundled.prescribed_joint_dynamics(q, v, x[6:], x[:6])
