"""The targets of issues 13 ([core]), 17 ([mpc]), 30 ([realtime]) and 31 ([contact]) per row.

Each target compares the row's ``ratio`` (its definition is the row's ``ratio_is``) with
a bound: ``"<="`` for a cost ratio (ours over the peer's time), ``">="`` for a rate or an
efficiency. The moonshot is the issue's stretch bound, where it gives one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Target", "TARGETS", "judge"]


@dataclass(frozen=True)
class Target:
    """One line of the issue's target table.

    Attributes:
        sense: ``"<="`` (the ratio must not exceed the bound) or ``">="``.
        bound: The target [ratio, dimensionless].
        moonshot: The stretch bound [ratio], or None.
        issue_line: The line of the issue's table, as written there.
    """

    sense: str
    bound: float
    moonshot: float | None
    issue_line: str

    def __post_init__(self) -> None:
        if self.sense not in ("<=", ">="):
            raise ValueError(f"sense must be '<=' or '>=', got {self.sense!r}")

    def meets(self, ratio: float, bound: float) -> bool:
        """True when ``ratio`` is on the good side of ``bound``."""
        return ratio <= bound if self.sense == "<=" else ratio >= bound

    def text(self, bound: float | None = None) -> str:
        """The bound as the table prints it, e.g. ``<= 2x``."""
        return f"{self.sense} {self.bound if bound is None else bound:g}x"


TARGETS: dict[str, Target] = {
    "forward_dynamics": Target("<=", 2.0, 1.5, "`forward_dynamics` / `pin.aba`"),
    "inverse_dynamics": Target("<=", 2.0, None, "`inverse_dynamics` / `pin.rnea`"),
    "mass_matrix": Target("<=", 2.5, None, "`mass_matrix` / `pin.crba`"),
    "forward_dynamics vs MuJoCo": Target("<=", 1.0, 0.7,
                                         "`forward_dynamics` / `mj_forward` (ellipsoid fluid)"),
    "simulate RK4 steps/s": Target(">=", 1.2, 2.0, "`simulate` RK4 steps/s / `mj_step` RK4"),
    "simulate recording every step": Target(
        ">=", 0.8, None, "`simulate` recording every step (`output_dt = dt`) / not recording"),
    "forward_dynamics_batch threads": Target(
        ">=", 0.8, None,
        "batch of 10,000 states, both cores: throughput / (2 x single-thread throughput)"),
    "rollout vs mujoco.rollout": Target(
        ">=", 1.0, None, "batch rollouts vs `mujoco.rollout` with the same threads and steps"),
    "forward_dynamics / pin.aba across chains": Target(
        "<=", 1.3, None, "`forward_dynamics` / `pin.aba` on chains of 4-64 links: flat "
                         "within 1.3x (largest over smallest ratio)"),
    "forward_dynamics_derivatives": Target(
        "<=", 5.0, 3.0, "`forward_dynamics_derivatives` / `pin.computeABADerivatives` "
                        "(issue 17)"),
    "forward_dynamics_derivatives vs MuJoCo": Target(
        "<=", 1.0, None, "`forward_dynamics_derivatives` faster than `mjd_transitionFD` "
                         "(centered; issue 17)"),
    "FDDP iteration, reach 3 s / 100 knots": Target(
        "<=", 2.0, 1.5, "issue 30: one FDDP iteration of the reach with the fluid <= 2.0x "
                        "Crocoddyl's compiled rigid FreeFwdDynamics (the target 1.5x)"),
    "FDDP iterations to converge, reach": Target(
        "<=", 1.0, None, "issue 17: the reach problem converges in <= 50 FDDP iterations "
                         "(iterations / 50)"),
    "MPC solve at 50 Hz, reach": Target(
        "<=", 1.0, None, "issue 30: MPC at 50 Hz on the reach, solve p95 within the 20 ms "
                         "period (p95 / period)"),
    "Simulator.step, four contacts": Target(
        "<=", 3.0, None, "issue 31: one constrained step with four contacts <= 3x an "
                         "unconstrained step on the bundled model"),
    "pip install": Target("<=", 180.0, None, "`pip install .` on a fresh machine [s]"),
    "first uvms paper": Target("<=", 15.0, None, "first `uvms paper` after install [s]"),
}
"""Issue 13's target table and issue 17's derivative targets, keyed by benchmark row name
(``pip install`` and ``first uvms paper``: install_time.sh)."""


def judge(row: dict[str, Any]) -> dict[str, Any]:
    """``row`` with ``target``, ``moonshot``, ``met`` and ``moonshot_met`` from :data:`TARGETS`.

    Rows without an issue-13 target, or without a ratio (the peer is missing), keep
    their own ``target`` text and get ``met = None``.
    """
    goal = TARGETS.get(row["name"])
    if goal is None:
        row.setdefault("met", None)
        return row
    ratio = row.get("ratio")
    row["target"] = goal.text()
    row["moonshot"] = goal.text(goal.moonshot) if goal.moonshot is not None else ""
    row["met"] = None if ratio is None else goal.meets(ratio, goal.bound)
    row["moonshot_met"] = (None if ratio is None or goal.moonshot is None
                           else goal.meets(ratio, goal.moonshot))
    return row
