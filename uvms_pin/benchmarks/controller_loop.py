"""Benchmark rows of the controller loop (issue 16): ratios measured in the same run.

* ``Simulator.step`` with a Python PD controller at ``control_dt = 10 dt`` and at
  ``control_dt = dt``, in integrator steps per second, against the compiled RKMK4
  loop without a controller (``FastDynamics.rk4_run``, same model, same dt);
* the peer: MuJoCo's ``mj_step`` (RK4, same dt) in a Python loop with the same PD law
  written into ``qfrc_applied`` every step;
* ``allocate`` for the BlueROV2 Heavy's 8 thrusters, per call, for a wrench within
  the limits and for one that saturates.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from uvms_pin.control import allocate
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.sim import Simulator
from uvms_pin.system import UVMS

from .timing import time_call

__all__ = ["controller_loop_rows"]

DT = 0.001
"""Integrator step of the loop rows [s] (the issue's example)."""


def controller_loop_rows(uvms: UVMS, mj: tuple[Any, Any] | None, *, quick: bool,
                         repeat: int, target: float) -> list[dict[str, Any]]:
    """The rows (see the module docstring); ``mj`` is (model, data) of the peer or None."""
    duration = 0.2 if quick else 1.0
    runs = 3 if quick else 7
    n_steps = round(duration / DT)
    q_hold = uvms.neutral()
    q_hold[7:] = 0.5 * (np.maximum(uvms.joint_lower_limits, -1.0)
                        + np.minimum(uvms.joint_upper_limits, 1.0))
    # a PD scaled by the diagonal of M (natural frequency 10 rad/s, damping 1): stable
    # under the hold at both control periods
    inertia = np.diag(uvms.mass_matrix(q_hold))
    kp, kd = 100.0 * inertia[6:], 20.0 * inertia

    def pd(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        tau = -kd * v
        tau[6:] += kp * (q_hold[7:] - q[7:])
        return tau

    def compiled_loop() -> int:
        q, v = q_hold.copy(), np.zeros(uvms.nv)
        uvms.core.rk4_run(q, v, 0, DT, n_steps, np.zeros(uvms.nv), np.zeros(6),
                           np.zeros(0), np.zeros((0, uvms.nv - 6)), 1e3)
        return n_steps

    def stepped(substeps: int) -> Callable[[], int]:
        def run() -> int:
            sim = Simulator(uvms, dt=DT, control_dt=substeps * DT, q0=q_hold, record_every=0)
            for _ in range(n_steps // substeps):
                sim.step(pd(sim.t, sim.q, sim.v))
            return n_steps
        return run

    runners: dict[str, Callable[[], int]] = {
        "compiled": compiled_loop, "step10": stepped(10), "step1": stepped(1)}
    if mj is not None:
        import mujoco

        mj_model, mj_data = mj
        mj_model.opt.timestep = DT
        mj_model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4

        def mj_loop() -> int:
            mujoco.mj_resetData(mj_model, mj_data)
            mj_data.qpos[7:] = q_hold[7:]
            for _ in range(n_steps):
                mj_data.qfrc_applied[:] = -kd * mj_data.qvel
                mj_data.qfrc_applied[6:] += kp * (q_hold[7:] - mj_data.qpos[7:])
                mujoco.mj_step(mj_model, mj_data)
            return n_steps

        runners["mujoco"] = mj_loop
    for run in runners.values():  # warm-up (compilation, caches)
        run()
    # interleaved, so that a shared machine's load falls on all alike
    samples: dict[str, list[float]] = {name: [] for name in runners}
    for _ in range(runs):
        for name, run in runners.items():
            start = time.perf_counter()
            steps = run()
            samples[name].append(steps / (time.perf_counter() - start))
    rate = {name: float(np.median(x)) for name, x in samples.items()}
    rows: list[dict[str, Any]] = []
    for substeps, goal in ((10, ">= 0.7x"), (1, ">= 0.3x")):
        ours = samples[f"step{substeps}"]
        row: dict[str, Any] = {
            "name": f"Simulator.step, Python PD, control_dt = {substeps} dt",
            "steps_per_s": rate[f"step{substeps}"],
            "spread_steps_per_s": [min(ours), max(ours)],
            "baseline": "compiled rk4_run, no controller",
            "baseline_steps_per_s": rate["compiled"],
            "ratio": rate[f"step{substeps}"] / rate["compiled"], "target": goal, "dt": DT,
        }
        if "mujoco" in rate:
            row.update(peer="mujoco.mj_step (RK4) + Python PD per step",
                       peer_steps_per_s=rate["mujoco"],
                       ratio_to_peer=rate[f"step{substeps}"] / rate["mujoco"])
        rows.append(row)

    rov = UVMS.from_urdf(bundled_urdf_path("bluerov2_heavy_alpha5"))
    inside = np.array([20.0, -10.0, 15.0, 1.0, -0.5, 2.0])
    outside = np.array([400.0, 200.0, -300.0, 20.0, 10.0, 30.0])
    model = uvms.model
    data = model.createData()
    v, tau = np.zeros(uvms.nv), np.zeros(uvms.nv)
    for label, wrench in (("within limits", inside), ("saturated", outside)):
        allocate(rov, wrench)
        t = time_call(lambda w=wrench: allocate(rov, w), repeat=repeat, target=target)
        # pin.aba timed right after, as a yardstick of the machine's speed at that moment
        aba = time_call(lambda: pin.aba(model, data, q_hold, v, tau), repeat=repeat,
                        target=target)
        rows.append({"name": f"allocate, 8 thrusters, {label}", "us": t.us,
                     "spread_us": [t.low * 1e6, t.high * 1e6], "baseline": "pin.aba",
                     "baseline_us": aba.us, "ratio": t.median / aba.median,
                     "target": "<= 20 us"})
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the controller-loop rows (``python -m uvms_pin.benchmarks.controller_loop``)."""
    import argparse

    from hydrodynamics import Fluid

    parser = argparse.ArgumentParser(
        description="Benchmark rows of the controller loop (docs/performance.md).",
        epilog="example: python -m uvms_pin.benchmarks.controller_loop --quick")
    parser.add_argument("--quick", action="store_true", help="short runs (a smoke test)")
    parser.add_argument("--repeat", type=int, default=15,
                        help="timing batches of the allocation rows [-] (default: %(default)s)")
    args = parser.parse_args(argv)
    uvms = UVMS.from_urdf(fluid=Fluid(current=(0.5, 0.0, 0.0)))
    mj = None
    try:
        from .mujoco_model import load_mujoco

        mj = load_mujoco(uvms)
    except ImportError:
        pass
    for row in controller_loop_rows(uvms, mj, quick=args.quick, repeat=args.repeat,
                                    target=0.02):
        if "steps_per_s" in row:
            peer = (f"; peer {row['peer_steps_per_s']:.0f}/s (ratio {row['ratio_to_peer']:.2f})"
                    if "peer_steps_per_s" in row else "")
            print(f"{row['name']}: {row['steps_per_s']:.0f} steps/s, compiled loop "
                  f"{row['baseline_steps_per_s']:.0f}/s, ratio {row['ratio']:.2f} "
                  f"(target {row['target']}){peer}")
        else:
            print(f"{row['name']}: {row['us']:.1f} us, {row['ratio']:.1f}x pin.aba "
                  f"({row['baseline_us']:.2f} us in the same run) (target {row['target']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
