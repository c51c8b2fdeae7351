"""A reach planned with Crocoddyl, closed by MPC in the simulator: ``uvms plan``.

The task (issue 17): the Alpha 5 arm's jaw tip reaches a point ``target_offset`` from
its start (default 0.4 m ahead and 0.4 m below, in the world frame) while the
vehicle holds its station within ``station_tolerance`` (5 cm) in a current
(default 0.3 m/s from ahead), with minimum thrust and torque, over a horizon
(3 s, 100 knots), solved by FDDP on :class:`uvms_pin.control.crocoddyl.
DifferentialActionModelUVMS` with Crocoddyl's RK4.

The model is the bundled ``bluerov2_heavy_alpha5``: its 8 thrusters (4 vectored
horizontal, 4 vertical) act in all six vehicle directions, so the vehicle can hold
its station against a current from any direction and against the arm's reaction;
the paper's vehicle has no published thrusters and its assumed 4-thruster layout
cannot push sideways or pitch (docs/control.md).

Three runs follow the plan:

* **open-loop replay**: the planned forces, turned into thruster commands through the
  inverse thrust curves, and the joint torques are held over each knot by
  :func:`uvms_pin.sim.simulate` (compiled RKMK4) with the current; once with one
  RKMK4 step per knot (the step of Crocoddyl's RK4) and once with ``sim_dt``. The jaw
  tip's distance from the planned one is reported;
* **MPC with the current unknown**: at ``mpc_rate`` the controller re-solves a
  shorter problem (``mpc_horizon``, knots of one control period) from the measured
  state, warm started with its previous solution shifted by one period, on a model
  without the current, tracking the planned tip path and the station; the plant has
  the current;
* **MPC without the current**: the same, with a plant in still water (the
  controller's model is then exact).

Every number of the report comes from ``summary.json`` written by the run
(:mod:`uvms_pin.studies.plan.report`). The physics is the library's; this package builds
the problems (:mod:`~uvms_pin.studies.plan.config`, :mod:`~uvms_pin.studies.plan.problem`),
runs them (:mod:`~uvms_pin.studies.plan.closed_loop`, :mod:`~uvms_pin.studies.plan.run`)
and writes files; :mod:`uvms_pin.cli.plan` parses the options.
"""

from uvms_pin.studies.plan.closed_loop import MPCRun, replay_open_loop, run_mpc
from uvms_pin.studies.plan.config import INTEGRATORS, MODEL, QUICK, TIP_NAME, PlanConfig, PlanError
from uvms_pin.studies.plan.problem import (
    PlanSolution,
    ReachProblem,
    build_plant,
    initial_guess,
    solve_plan,
    start_state,
    tip_positions,
)
from uvms_pin.studies.plan.run import run_plan

__all__ = ["INTEGRATORS", "MODEL", "QUICK", "TIP_NAME", "MPCRun", "PlanConfig", "PlanError",
           "PlanSolution", "ReachProblem", "build_plant", "initial_guess", "replay_open_loop",
           "run_mpc", "run_plan", "solve_plan", "start_state", "tip_positions"]
