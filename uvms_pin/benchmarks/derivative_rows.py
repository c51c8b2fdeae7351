"""Benchmark rows of the derivatives (issue 17): ratios measured in the same run.

* ``UVMS.forward_dynamics_derivatives`` against ``pin.computeABADerivatives`` and
  ``UVMS.inverse_dynamics_derivatives`` against ``pin.computeRNEADerivatives`` on the
  same Pinocchio model (the rigid body only: Pinocchio has no fluid);
``python -m uvms_pin.benchmarks.derivative_rows`` runs these rows alone (the state and model of
``uvms bench``) and prints them as ``uvms bench`` does.

* ``forward_dynamics_derivatives`` and the step derivatives
  (:func:`uvms_pin.sim.rkmk4_step_derivatives`, one RKMK4 step, A and B) against
  MuJoCo's ``mjd_transitionFD`` (centered differences of one ``mj_step``, A and B) on
  the peer model of ``uvms_pin/benchmarks/mujoco_model.py`` with one motor per degree of freedom
  (so that MuJoCo's B is the derivative by the generalized force, as ours).
  ``mjd_transitionFD`` refuses MuJoCo's RK4 ("RK4 integrator is not supported"), so
  the peer steps with its default semi-implicit Euler: one dynamics evaluation per
  perturbed state where our RK4 step has four, which favours the peer.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from uvms_pin.sim import rkmk4_step_derivatives
from uvms_pin.system import UVMS

from .timing import Timing, time_call

__all__ = ["derivative_rows", "main", "STEP_DT", "MJD_EPS"]

STEP_DT = 0.005
"""Integrator step of the step-derivative rows [s] (the suite's simulation step)."""

MJD_EPS = 1e-6
"""Finite-difference step of ``mjd_transitionFD`` (MuJoCo's documented default scale)."""


def _row(name: str, ours: Timing, base: Timing, base_name: str, target: str,
         ratio_is: str) -> dict[str, Any]:
    return {"name": name, "us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6],
            "baseline": base_name, "baseline_us": base.us, "ratio": ours.median / base.median,
            "ratio_is": ratio_is, "target": target}


def _actuated_peer(uvms: UVMS, mujoco: Any) -> tuple[Any, Any]:
    """The peer model with a motor on each degree of freedom (6 on the free joint)."""
    from .mujoco_model import to_mjcf

    root = ET.fromstring(to_mjcf(uvms, timestep=STEP_DT, integrator="Euler"))
    actuators = ET.SubElement(root, "actuator")
    for k in range(6):
        gear = np.zeros(6)
        gear[k] = 1.0
        ET.SubElement(actuators, "general", joint="root", gear=" ".join(map(str, gear)))
    for joint in root.iter("joint"):
        ET.SubElement(actuators, "motor", joint=joint.get("name", ""), gear="1")
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    return model, mujoco.MjData(model)


def derivative_rows(uvms: UVMS, mujoco: Any, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                    tau: np.ndarray, *, repeat: int, target: float) -> list[dict[str, Any]]:
    """The rows (module docstring) at one state; ``mujoco`` is the module or None."""
    model = uvms.model
    data = model.createData()
    repeat_slow = max(3, repeat // 3)
    fd = time_call(lambda: uvms.forward_dynamics_derivatives(q, v, tau), repeat=repeat,
                   target=target)
    aba = time_call(lambda: pin.computeABADerivatives(model, data, q, v, tau), repeat=repeat,
                    target=target)
    rnea_ours = time_call(lambda: uvms.inverse_dynamics_derivatives(q, v, a), repeat=repeat,
                          target=target)
    rnea = time_call(lambda: pin.computeRNEADerivatives(model, data, q, v, a), repeat=repeat,
                     target=target)
    step = time_call(lambda: rkmk4_step_derivatives(uvms, q, v, tau, STEP_DT),
                     repeat=repeat_slow, target=target)
    rows = [
        _row("forward_dynamics_derivatives", fd, aba, "pin.computeABADerivatives", "<= 5x",
             "time of (da/dq, da/dv, da/dtau) with the fluid / Pinocchio's rigid ABA "
             "derivatives"),
        _row("inverse_dynamics_derivatives", rnea_ours, rnea, "pin.computeRNEADerivatives",
             "", "time of (dtau/dq, dtau/dv, M) with the fluid / Pinocchio's rigid RNEA "
                 "derivatives"),
    ]
    if mujoco is None:
        return rows
    mj_model, mj_data = _actuated_peer(uvms, mujoco)
    mj_data.qpos[:] = np.concatenate([q[:3], [q[6], q[3], q[4], q[5]], q[7:]])
    mj_data.qvel[:] = v
    mj_data.ctrl[:] = tau
    mujoco.mj_forward(mj_model, mj_data)
    n = 2 * mj_model.nv + mj_model.na
    A = np.zeros((n, n))
    B = np.zeros((n, mj_model.nu))
    transition = time_call(lambda: mujoco.mjd_transitionFD(mj_model, mj_data, MJD_EPS, True,
                                                           A, B, None, None),
                           repeat=repeat_slow, target=target)
    peer = f"mujoco.mjd_transitionFD (centered, Euler, dt {STEP_DT:g} s, A and B)"
    rows.append(_row("forward_dynamics_derivatives vs MuJoCo", fd, transition, peer,
                     "<= 1x", "time of forward_dynamics_derivatives / mjd_transitionFD"))
    rows.append(_row("step derivatives vs MuJoCo", step, transition, peer, "<= 1x",
                     "time of rkmk4_step_derivatives (one RK4 step, A and B) / "
                     "mjd_transitionFD"))
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """Print the rows at the suite's first state (bundled UVMS, current (0.5, 0, 0) m/s)."""
    import argparse

    from hydrodynamics import Fluid

    from .inputs import CURRENT, import_mujoco, random_states
    from .table import table_line, verdict
    from .targets import judge

    parser = argparse.ArgumentParser(prog="python -m uvms_pin.benchmarks.derivative_rows",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15,
                        help="timing batches per figure (default: %(default)s)")
    parser.add_argument("--target", type=float, default=0.02,
                        help="time per timing batch [s] (default: %(default)s)")
    args = parser.parse_args(argv)
    uvms = UVMS.from_urdf(fluid=Fluid(current=CURRENT))
    Q, V, A, TAU = random_states(uvms, 1)
    rows = derivative_rows(uvms, import_mujoco(), Q[0], V[0], A[0], TAU[0], repeat=args.repeat,
                           target=args.target)
    print(f"{'measurement':<42}{'ours':>12}{'baseline':>12}{'ratio':>9}  baseline / target")
    for row in rows:
        print(table_line(judge(row)) + verdict(row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
