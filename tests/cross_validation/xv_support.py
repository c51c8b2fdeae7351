"""Shared pieces of the cross-validation suite: models, option sets, random states, comparison.

The comparison rule (also in docs/kane.md and uvms_pin/kane/tolerance.py): every
entry r of a quantity x must satisfy

    |x_pin,r - x_kane,r| <= RTOL * (|x_kane,r| + S_r),        RTOL = 1e-9,

where S_r is the size of entry r's round-off: Kane's sum for that entry evaluated
with the norms of all its factors (the sum of |V_r| |R| + |Omega_r| |T| over every
elementary contribution; for M_rs the same over the terms of M_rs; for the
accelerations the scales of tau, h and M propagated through |M^-1|). S_r only
contains the bodies that speed r moves, so the wrist's entries are held to
wrist-sized numbers, not to the vehicle's.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from hydrodynamics import Fluid
from uvms_pin.dynamics.options import TERMS, HydroOptions
from uvms_pin.kane import KaneUVMS
from uvms_pin.kane.rotations import euler_zyx_to_quaternion
from uvms_pin.kane.tolerance import acceleration_scale, relative_differences
from uvms_pin.system import UVMS

from conftest import TEST_URDFS

RTOL = 1e-9
VEHICLE_SPEEDS = ("u", "v", "w", "p", "q", "r")


@dataclass(frozen=True)
class Variant:
    """A model to compare: a URDF and how it is loaded."""

    id: str
    path: Path | None
    locked_joints: tuple[str, ...] | None = None
    lock_positions: tuple[tuple[str, float], ...] = ()
    cuboid_drag: str = "two_axis"
    exact_line_drag: bool = True

    def load_kwargs(self) -> dict:
        out: dict = {"locked_joints": self.locked_joints}
        if self.lock_positions:
            out["lock_positions"] = dict(self.lock_positions)
        return out


MODELS = {
    "bundled": Variant("bundled", None),
    "arm6": Variant("arm6", TEST_URDFS["arm6"]),
    "branched": Variant("branched", TEST_URDFS["branched"]),
    "shapes": Variant("shapes", TEST_URDFS["shapes"]),
    "damped": Variant("damped", TEST_URDFS["damped"]),
    "bundled_claw_kept": Variant("bundled_claw_kept", None, locked_joints=()),
    "bundled_claw_at_0.5": Variant("bundled_claw_at_0.5", None, locked_joints=("claw",),
                                   lock_positions=(("claw", 0.5),)),
    "branched_locked": Variant("branched_locked", TEST_URDFS["branched"],
                               locked_joints=("left_extend", "right_roll"),
                               lock_positions=(("left_extend", 0.1), ("right_roll", 1.3))),
}
FACE_INTEGRAL = {
    name: Variant(f"{name}_face_integral", MODELS[name].path, cuboid_drag="face_integral")
    for name in ("bundled", "arm6", "branched", "shapes")
}
GAUSS_LINES = {  # the two-axis lines by Gauss-Legendre strips instead of in closed form
    name: Variant(f"{name}_gauss_lines", MODELS[name].path, exact_line_drag=False)
    for name in ("bundled", "shapes")
}

OPTION_SETS = {
    "all": HydroOptions(),
    **{term: HydroOptions.only(term) for term in TERMS},
    "still_water": HydroOptions(current=False),
}


@functools.cache
def systems(variant: Variant, options: str) -> tuple[UVMS, KaneUVMS]:
    """Both paths for a model and an option set (still fluid; set the current per state)."""
    hydro = OPTION_SETS[options].replace(cuboid_drag=variant.cuboid_drag,
                                         exact_line_drag=variant.exact_line_drag)
    kwargs = variant.load_kwargs()
    return (UVMS.from_urdf(variant.path, hydro=hydro, **kwargs),
            KaneUVMS.from_urdf(variant.path, hydro=hydro, **kwargs))


@dataclass(frozen=True)
class State:
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    tau: np.ndarray
    current: np.ndarray


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


@st.composite
def states(draw, lower: tuple[float, ...], upper: tuple[float, ...]) -> State:
    """Random states: positions within 100 m, any attitude or one near +-90 deg pitch,
    joints within and beyond their limits, speeds up to 4 m/s and 4 rad/s, currents
    up to 2 m/s."""
    n = len(lower)
    position = [draw(_floats(-100.0, 100.0)) for _ in range(3)]
    if draw(st.booleans()):
        pitch = draw(st.sampled_from([-0.5 * math.pi, 0.5 * math.pi])) + draw(
            st.one_of(st.just(0.0), _floats(-1e-3, 1e-3)))
        quat = euler_zyx_to_quaternion(draw(_floats(-math.pi, math.pi)), pitch,
                                       draw(_floats(-math.pi, math.pi)))
    else:
        quat = np.array([draw(_floats(-1.0, 1.0)) for _ in range(4)])
        norm = float(np.linalg.norm(quat))
        quat = quat / norm if norm > 1e-3 else np.array([0.0, 0.0, 0.0, 1.0])
    joints = []
    for lo, hi in zip(lower, upper):
        if math.isfinite(lo) and math.isfinite(hi):
            joints.append(draw(_floats(lo - 1.0, hi + 1.0)))
        else:
            joints.append(draw(_floats(-20.0, 20.0)))
    q = np.concatenate([position, quat, joints])
    v = np.array([draw(_floats(-4.0, 4.0)) for _ in range(6 + n)])
    a = np.array([draw(_floats(-5.0, 5.0)) for _ in range(6 + n)])
    tau = np.array([draw(_floats(-100.0, 100.0)) for _ in range(6 + n)])
    direction = np.array([draw(_floats(-1.0, 1.0)) for _ in range(3)])
    norm = float(np.linalg.norm(direction))
    direction = direction / norm if norm > 1e-3 else np.array([1.0, 0.0, 0.0])
    current = draw(_floats(0.0, 2.0)) * direction
    return State(q, v, a, tau, current)


def states_for(variant: Variant) -> st.SearchStrategy[State]:
    _, kane = systems(variant, "all")
    return states(tuple(kane.joint_lower_limits), tuple(kane.joint_upper_limits))


def _entry_name(names: tuple[str, ...], index: tuple[int, ...]) -> str:
    return "/".join(names[i] for i in index)


def assert_agree(quantity: str, x_pin, x_kane, scale, names: tuple[str, ...]) -> float:
    """Assert the rule on every entry; return the worst relative difference."""
    rel = relative_differences(x_pin, x_kane, scale)
    worst = float(rel.max()) if rel.size else 0.0
    if not worst <= RTOL:
        index = np.unravel_index(int(np.argmax(rel)), rel.shape)
        raise AssertionError(
            f"{quantity}: entry {_entry_name(names, index)} differs by "
            f"{worst:.3e} > {RTOL:g} relative: pinocchio {np.asarray(x_pin)[index]!r}, "
            f"kane {np.asarray(x_kane)[index]!r}, scale {np.asarray(scale)[index]!r}"
        )
    return worst


def compare(variant: Variant, options: str, state: State) -> dict[str, float]:
    """Compare M, h, forward dynamics and each term at one state; return the worst
    relative difference per quantity (raises AssertionError above RTOL)."""
    pin_base, kane_base = systems(variant, options)
    fluid = Fluid(current=state.current)
    pin_uvms = pin_base.with_options(fluid=fluid)
    kane = kane_base.with_options(fluid=fluid)
    assert tuple(pin_uvms.joint_names) == kane.joint_names
    names = (*VEHICLE_SPEEDS, *kane.joint_names)
    q, v, a, tau = state.q, state.v, state.a, state.tau
    worst = {}
    M = kane.mass_matrix_with_scale(q)
    worst["mass_matrix"] = assert_agree("mass matrix", pin_uvms.mass_matrix(q), M.value,
                                        M.scale, names)
    h = kane.nonlinear_effects_with_scale(q, v)
    worst["nonlinear_effects"] = assert_agree("h", pin_uvms.nonlinear_effects(q, v), h.value,
                                              h.scale, names)
    acc = kane.forward_dynamics(q, v, tau)
    worst["forward_dynamics"] = assert_agree(
        "forward dynamics", pin_uvms.forward_dynamics(q, v, tau), acc,
        acceleration_scale(M.value, M.scale, acc, tau, h.value, h.scale), names)
    pin_forces = pin_uvms.hydro_generalized_forces(q, v, a)
    forces = kane.kane_forces(q, v, a)
    for term in TERMS:
        worst[term] = assert_agree(term, pin_forces[term], forces.terms[term].value,
                                   forces.terms[term].scale, names)
    total = forces.total
    worst["total"] = assert_agree("total", pin_forces["total"], total.value, total.scale, names)
    api = kane.generalized_forces(q, v, a)
    for key in (*TERMS, "total"):
        expected = total.value if key == "total" else forces.terms[key].value
        np.testing.assert_array_equal(api[key], expected)
    return worst
