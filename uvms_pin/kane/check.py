"""``uvms check``: the Pinocchio path against the Kane path on random states.

For N random states (positions, attitudes including pitch near +-90 degrees,
joint angles within and beyond their limits, velocities of several m/s and rad/s,
a current of up to 2 m/s) and for each option set — all environment terms on, and
each term alone — the mass matrix, the nonlinear effects, the accelerations of
``forward_dynamics`` and each term's generalized force are computed by
:class:`uvms_pin.system.UVMS` and by :class:`uvms_pin.kane.KaneUVMS` and compared
entry by entry with the rule of :mod:`uvms_pin.kane.tolerance`. The report gives,
per option set and quantity, the worst relative difference, the state and the
entry where it occurred.

This is the one module of :mod:`uvms_pin.kane` that uses the Pinocchio path (it
compares both); it imports it, and the Kane system, inside :func:`run_check`, so
that importing the package stays free of Pinocchio and registering the command
(:mod:`uvms_pin.cli.check`) costs next to nothing. The package's ``__init__`` does
not import this module.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin.dynamics.options import TERMS, HydroOptions
from uvms_pin.errors import UVMSError
from uvms_pin.kane.rotations import euler_zyx_to_quaternion
from uvms_pin.kane.tolerance import DEFAULT_RTOL, acceleration_scale, relative_differences

if TYPE_CHECKING:  # pragma: no cover
    from uvms_pin.kane.system import KaneUVMS
    from uvms_pin.system import UVMS

__all__ = [
    "CheckError",
    "CheckState",
    "CheckRow",
    "CheckReport",
    "random_states",
    "run_check",
]

FloatArray = NDArray[np.float64]

VEHICLE_SPEEDS = ("u", "v", "w", "p", "q", "r")
MAX_STATES = 10_000
"""Largest number of random states ``uvms check --states`` accepts."""
MAX_CURRENT = 2.0
"""Largest current speed of the random states [m/s]."""


class CheckError(UVMSError, ValueError):
    """Invalid arguments of :func:`run_check`."""


@dataclass(frozen=True)
class CheckState:
    """One random state of the check.

    Attributes:
        q: Configuration (nq,): position [m], quaternion x y z w, joints [rad or m].
        v: Generalized velocity (nv,) [m/s, rad/s].
        a: Generalized acceleration for the term forces (nv,) [m/s^2, rad/s^2].
        tau: Generalized force for ``forward_dynamics`` (nv,) [N, N m].
        current_W: Current (3,) [m/s], world frame.
    """

    q: FloatArray
    v: FloatArray
    a: FloatArray
    tau: FloatArray
    current_W: FloatArray


@dataclass(frozen=True)
class CheckRow:
    """Worst agreement of one quantity under one option set.

    Attributes:
        terms: The option set: ``"all"`` or the name of the one term that is on.
        quantity: ``mass_matrix``, ``nonlinear_effects``, ``forward_dynamics`` or a
            term's generalized force (``added_mass``, ..., ``total``).
        worst: Worst relative difference over the states and entries.
        state: Index of the state where it occurred.
        entry: Name of the entry (generalized speed, or ``row/column`` for M).
    """

    terms: str
    quantity: str
    worst: float
    state: int
    entry: str


@dataclass(frozen=True)
class CheckReport:
    """Result of :func:`run_check`.

    Attributes:
        label: The URDF compared.
        n_states: Number of random states.
        seed: Seed of the random generator.
        tolerance: Largest accepted relative difference.
        speed_names: Names of the generalized speeds (u v w p q r, joints).
        rows: One row per option set and quantity.
        states: The random states.
    """

    label: str
    n_states: int
    seed: int
    tolerance: float
    speed_names: tuple[str, ...]
    rows: tuple[CheckRow, ...]
    states: tuple[CheckState, ...]

    @property
    def worst(self) -> CheckRow:
        """The row with the largest difference."""
        return max(self.rows, key=lambda row: row.worst)

    @property
    def passed(self) -> bool:
        """True when every difference is within the tolerance."""
        return all(row.worst <= self.tolerance for row in self.rows)

    def format_table(self) -> str:
        """The report as a text table."""
        lines = [
            f"uvms check: {self.label}",
            f"Pinocchio (uvms_pin.system) vs Kane (uvms_pin.kane) on {self.n_states} random "
            f"states, seed {self.seed}, tolerance {self.tolerance:.1e}",
            "relative difference per entry: |x_pin - x_kane| / (|x_kane| + S), S = the sizes "
            "of the entry's contributions (docs/kane.md)",
            "",
            f"{'terms on':<12}{'quantity':<20}{'worst':>10}  {'state':>5}  {'entry':<28}",
        ]
        for row in self.rows:
            flag = "" if row.worst <= self.tolerance else "  FAIL"
            lines.append(
                f"{row.terms:<12}{row.quantity:<20}{row.worst:>10.2e}  {row.state:>5}  "
                f"{row.entry:<28}{flag}"
            )
        worst = self.worst
        verdict = "PASS" if self.passed else "FAIL"
        lines += [
            "",
            f"{verdict}: worst {worst.worst:.2e} ({worst.terms}, {worst.quantity}, state "
            f"{worst.state}, {worst.entry}); tolerance {self.tolerance:.1e}",
        ]
        state = self.states[worst.state]
        lines.append(f"  q   = {np.array2string(state.q, precision=6, max_line_width=200)}")
        lines.append(f"  v   = {np.array2string(state.v, precision=6, max_line_width=200)}")
        lines.append(
            f"  v_c = {np.array2string(state.current_W, precision=6, max_line_width=200)}"
        )
        return "\n".join(lines)


def _joint_range(lower: float, upper: float) -> tuple[float, float]:
    """Sampling range of a joint: its limits widened by 1 (beyond the limits too)."""
    lower, upper = float(lower), float(upper)  # Python floats: inf, no overflow warning
    if math.isfinite(lower) and math.isfinite(upper) and math.isfinite(upper - lower + 2.0):
        return lower - 1.0, upper + 1.0
    return -4.0 * math.pi, 4.0 * math.pi  # unbounded, or too wide to sample uniformly


def random_states(kane: KaneUVMS, rng: np.random.Generator, n: int) -> tuple[CheckState, ...]:
    """N random states for the check.

    Positions within 20 m of W's origin; every third attitude has a pitch within
    1e-3 rad of +-90 degrees (the ZYX singularity), the others are uniform; joint
    positions within their limits widened by 1 rad (or m), unbounded joints within
    +-4 pi; speeds up to 3 m/s and 3 rad/s; currents up to 2 m/s.

    Args:
        kane: The system (for sizes and joint limits).
        rng: Random generator.
        n: Number of states.
    """
    lo, hi = np.array(
        [_joint_range(a, b) for a, b in zip(kane.joint_lower_limits, kane.joint_upper_limits)]
    ).reshape(-1, 2).T
    states = []
    for i in range(n):
        q = kane.neutral()
        q[:3] = rng.uniform(-20.0, 20.0, 3)
        if i % 3 == 2:
            pitch = rng.choice([-1.0, 1.0]) * (0.5 * math.pi + rng.uniform(-1e-3, 1e-3))
            q[3:7] = euler_zyx_to_quaternion(rng.uniform(-math.pi, math.pi), pitch,
                                             rng.uniform(-math.pi, math.pi))
        else:
            quat = rng.normal(size=4)
            q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(lo, hi)
        v = rng.uniform(-3.0, 3.0, kane.nv)
        a = rng.uniform(-5.0, 5.0, kane.nv)
        tau = rng.uniform(-50.0, 50.0, kane.nv)
        direction = rng.normal(size=3)
        current = rng.uniform(0.0, MAX_CURRENT) * direction / np.linalg.norm(direction)
        states.append(CheckState(q, v, a, tau, current))
    return tuple(states)


def _option_sets(base: HydroOptions) -> list[tuple[str, HydroOptions]]:
    sets = [("all", base.replace(**{t: True for t in TERMS}))]
    sets += [(t, base.replace(**{s: s == t for s in TERMS})) for t in TERMS]
    return sets


def _quantities(label: str) -> tuple[str, ...]:
    forces = (*TERMS, "total") if label == "all" else (label,)
    return ("mass_matrix", "nonlinear_effects", "forward_dynamics", *forces)


def _compare_state(pin_uvms: UVMS, kane: KaneUVMS, state: CheckState,
                   quantities: tuple[str, ...]) -> dict[str, FloatArray]:
    """Relative differences of every quantity at one state (arrays, entrywise)."""
    q, v, a, tau = state.q, state.v, state.a, state.tau
    M = kane.mass_matrix_with_scale(q)
    h = kane.nonlinear_effects_with_scale(q, v)
    acc = kane.forward_dynamics(q, v, tau)
    forces = kane.kane_forces(q, v, a)
    pin_forces = pin_uvms.hydro_generalized_forces(q, v, a)
    out = {
        "mass_matrix": relative_differences(pin_uvms.mass_matrix(q), M.value, M.scale),
        "nonlinear_effects": relative_differences(
            pin_uvms.nonlinear_effects(q, v), h.value, h.scale
        ),
        "forward_dynamics": relative_differences(
            pin_uvms.forward_dynamics(q, v, tau),
            acc,
            acceleration_scale(M.value, M.scale, acc, tau, h.value, h.scale),
        ),
    }
    total = forces.total
    for term in (*TERMS, "total"):
        if term in quantities:
            kane_term = total if term == "total" else forces.terms[term]
            out[term] = relative_differences(pin_forces[term], kane_term.value, kane_term.scale)
    return out


def _check_arguments(n_states: object, tolerance: object) -> None:
    """Refuse a state count below 1 and a negative or non-finite tolerance (CheckError)."""
    if isinstance(n_states, bool) or not isinstance(n_states, int) or n_states < 1:
        raise CheckError(f"the number of states must be an integer >= 1, got {n_states!r}")
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance)
            and tolerance >= 0.0):
        raise CheckError(f"the tolerance must be a finite number >= 0, got {tolerance!r}")


def run_check(
    path: str | Path | None = None,
    n_states: int = 50,
    seed: int = 0,
    tolerance: float = DEFAULT_RTOL,
    *,
    keep_claw: bool = False,
    locked_joints: Sequence[str] | None = None,
    fluid: Fluid | None = None,
    hydro: HydroOptions | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
    mesh_volume: str = "mesh",
    xacro_args: Mapping[str, str] | None = None,
    continuous_unlimited: bool = False,
    allow_massless: bool = False,
    trust_xacro: bool = False,
) -> CheckReport:
    """Compare the Pinocchio path with the Kane path on random states.

    Args:
        path: URDF file; None for the bundled model.
        n_states: Number of random states (>= 1).
        seed: Seed of the random generator (the states are reproducible).
        tolerance: Largest accepted relative difference (>= 0), rule of
            :mod:`uvms_pin.kane.tolerance`.
        keep_claw: Do not lock the default locked joints (the claw): ``locked_joints=()``.
        locked_joints: Joints to lock, as ``UVMS.from_urdf``'s (None: the defaults).
        fluid: Density and gravity (its current is replaced by each state's);
            default: the URDF's plugin blocks' density, else ``Fluid()``
            (:mod:`uvms_pin.fluid_choice`).
        hydro: Drag quadrature order and cuboid method (the term switches are set
            by the check); default ``HydroOptions()``.
        package_paths: Package roots for ``package://`` mesh files, name -> folder.
        mesh_volume: ``"mesh"`` (closed meshes) or ``"hull"`` (convex hulls).
        xacro_args: Arguments of a ``.xacro`` file, name -> value.
        continuous_unlimited: Read a revolute joint without ``<limit>`` as continuous.
        allow_massless: Accept a body with a shape in the water and no mass.
        trust_xacro: Evaluate a ``.xacro`` file's expressions with Python (any code).

    Returns:
        The report.

    Raises:
        CheckError: for n_states < 1 or a negative or non-finite tolerance.
        URDFError: for a missing, unsafe or invalid file.
    """
    from uvms_pin.kane.system import KaneUVMS
    from uvms_pin.system import UVMS  # the Pinocchio path, imported only here

    _check_arguments(n_states, tolerance)
    hydro = HydroOptions() if hydro is None else hydro
    locked = () if keep_claw and locked_joints is None else locked_joints
    files = {"package_paths": package_paths, "mesh_volume": mesh_volume,
             "xacro_args": xacro_args, "continuous_unlimited": continuous_unlimited,
             "allow_massless": allow_massless, "trust_xacro": trust_xacro}
    kane_base = KaneUVMS.from_urdf(path, fluid=fluid, hydro=hydro, locked_joints=locked, **files)
    pin_base = UVMS.from_urdf(path, fluid=fluid, hydro=hydro, locked_joints=locked, **files)
    fluid = pin_base.fluid
    if kane_base.fluid != fluid:
        raise CheckError(f"the two paths chose different fluids: Pinocchio {fluid}, Kane "
                         f"{kane_base.fluid}")
    if tuple(pin_base.joint_names) != kane_base.joint_names:
        raise CheckError(
            f"the two paths order the joints differently: Pinocchio {pin_base.joint_names}, "
            f"Kane {kane_base.joint_names}"
        )
    names = (*VEHICLE_SPEEDS, *kane_base.joint_names)
    states = random_states(kane_base, np.random.default_rng(seed), n_states)
    rows = []
    for label, options in _option_sets(hydro):
        quantities = _quantities(label)
        worst = {name: (-1.0, 0, "") for name in quantities}
        kane_opt = kane_base.with_options(hydro=options)
        pin_opt = pin_base.with_options(hydro=options)
        for index, state in enumerate(states):
            state_fluid = fluid.with_current(state.current_W)
            kane = kane_opt.with_options(fluid=state_fluid)
            pin_uvms = pin_opt.with_options(fluid=state_fluid)
            diffs = _compare_state(pin_uvms, kane, state, quantities)
            for name in quantities:
                rel = diffs[name]
                flat = int(np.argmax(rel))
                if rel.flat[flat] > worst[name][0]:
                    if rel.ndim == 2:
                        r, c = np.unravel_index(flat, rel.shape)
                        entry = f"{names[r]}/{names[c]}"
                    else:
                        entry = names[flat]
                    worst[name] = (float(rel.flat[flat]), index, entry)
        rows += [CheckRow(label, name, *worst[name]) for name in quantities]
    return CheckReport(
        label=str(kane_base.path) if kane_base.path is not None else "<string>",
        n_states=n_states,
        seed=seed,
        tolerance=float(tolerance),
        speed_names=names,
        rows=tuple(rows),
        states=states,
    )
