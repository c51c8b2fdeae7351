"""The benchmark suite: every figure a ratio to a baseline measured in the same run.

Measured on the bundled UVMS with all terms on and a 0.5 m/s current:

* ``forward_dynamics``, ``inverse_dynamics``, ``mass_matrix``, ``nonlinear_effects``
  against bare ``pin.aba``, ``pin.rnea``, ``pin.crba``, ``pin.nonLinearEffects`` on the
  same Pinocchio model;
* ``forward_dynamics`` against MuJoCo's ``mj_forward`` with its ellipsoid fluid model
  on an equivalent model (``uvms_pin/benchmarks/mujoco_model.py``; needs the ``bench`` extra);
* the Kane path against the Pinocchio path;
* the batch API over N random states, per state, against the single call, and its
  throughput on 2 threads against twice that on 1 (``threads=``);
* RK4 steps per second of ``simulate`` against ``mj_step`` with MuJoCo's RK4, and
  ``simulate`` recording every step against recording only the end;
* batch rollouts (:func:`uvms_pin.sim.rollout`) against ``mujoco.rollout`` with the
  same runs, steps and threads;
* the controller loop (``uvms_pin/benchmarks/controller_loop.py``): ``Simulator.step`` with a
  Python controller against the compiled loop, ``mj_step`` in a Python loop as the
  peer, and the thrust allocation per call;
* the derivatives (``uvms_pin/benchmarks/derivative_rows.py``) against Pinocchio's rigid ABA and
  RNEA derivatives and MuJoCo's ``mjd_transitionFD``;
* the identification (``uvms_pin/benchmarks/identify_rows.py``): one residual + Jacobian
  evaluation against the plain replay of the same trials, and the compiled sensitivity
  run per step against the compiled replay;
* the MPC (``uvms_pin/benchmarks/mpc_row.py``): its solve p50 / p95 / max at 50 Hz on the
  reach, against the 20 ms period;
* the constrained step (``uvms_pin/benchmarks/contact_rows.py``): four contacts against
  the unconstrained step and MuJoCo's ``mj_step`` on the same contacts, and the Python
  step (the reference) against the compiled one;
* cost against the number of links (generated chains) and the quadrature order;
* the wall time of ``uvms paper`` with its defaults.

Rows with a target of issue 13 carry it, its moonshot and whether they meet it
(``uvms_pin/benchmarks/targets.py``). ``pip install .`` and the first ``uvms paper`` after it are
measured by ``uvms_pin/benchmarks/install_time.sh`` (a fresh venv), not here.

``python -m uvms_pin.benchmarks [--quick] [-o FILE.json]`` or ``uvms bench``
(:mod:`uvms_pin.cli.bench` parses the options).
"""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np
import pinocchio as pin

from hydrodynamics import Fluid
from uvms_pin import __version__ as uvms_pin_version
from uvms_pin._threads import max_threads
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.sim import rollout, simulate
from uvms_pin.system import UVMS

from .chains import chain_urdf
from .contact_rows import contact_rows
from .controller_loop import controller_loop_rows
from .derivative_rows import derivative_rows
from .identify_rows import identify_rows
from .inputs import CURRENT, import_mujoco, random_states
from .mpc_row import mpc_rows
from .ocp import ocp_rows
from .table import format_table
from .targets import judge
from .timing import Timing, median_of_runs, time_call

__all__ = ["CHAIN_LINKS", "format_table", "run_suite"]


CHAIN_LINKS = (4, 8, 16, 32, 64)
"""Links of the generated chains (the quick run: the first two)."""


THREADS = 2
"""Threads of the batch and rollout rows: the issue's "both cores" (fewer on a 1-core host)."""


def _row(name: str, ours: Timing, base: Timing | None, base_name: str, target: str = ""
         ) -> dict[str, Any]:
    row = {"name": name, "us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6]}
    if base is not None:
        row.update(baseline=base_name, baseline_us=base.us, ratio=ours.median / base.median)
    row["target"] = target
    return row


def _batch_threads_row(uvms: UVMS, Q: np.ndarray, V: np.ndarray, TAU: np.ndarray,
                       threads: int, runs: int) -> dict[str, Any]:
    """``forward_dynamics_batch`` on ``threads`` threads against ``threads`` x one thread."""
    name = "forward_dynamics_batch threads"
    one = median_of_runs(lambda: uvms.forward_dynamics_batch(Q, V, TAU, threads=1), runs)
    row: dict[str, Any] = {"name": name, "states": len(Q), "threads": threads,
                           "single_thread_states_per_s": len(Q) / one.median}
    if threads < 2:
        row["note"] = "one core: nothing to compare"
        return row
    many = median_of_runs(lambda: uvms.forward_dynamics_batch(Q, V, TAU, threads=threads), runs)
    row.update(states_per_s=len(Q) / many.median,
               ratio=one.median / (threads * many.median),
               ratio_is=f"throughput on {threads} threads / ({threads} x throughput on 1)",
               baseline=f"{threads} x forward_dynamics_batch(threads=1)")
    return row


def _recording_row(uvms: UVMS, q0: np.ndarray, v0: np.ndarray, duration: float, dt: float,
                   runs: int) -> dict[str, Any]:
    """``simulate`` sampled every step (``output_dt = dt``) against sampled at the end only.

    The two are timed alternately, ``runs`` times each after a warm-up of each; the
    medians are compared (one run of each is too noisy on a shared machine).
    """
    every_step, end_only = [], []
    for k in range(runs + 1):
        for output_dt, times in ((dt, every_step), (duration, end_only)):
            start = time.perf_counter()
            simulate(uvms, q0, v0, duration, dt=dt, output_dt=output_dt,
                     joint_limits="ignore")  # the MuJoCo peer's joints are unlimited
            if k:  # the first of each is the warm-up
                times.append(time.perf_counter() - start)
    rate = duration / dt / statistics.median(every_step)
    plain = duration / dt / statistics.median(end_only)
    return {"name": "simulate recording every step", "steps_per_s": rate, "runs": runs,
            "baseline": "simulate recording the end only", "baseline_steps_per_s": plain,
            "ratio": rate / plain,
            "ratio_is": "median steps/s with output_dt = dt / with output_dt = duration"}


def _rollout_starts(uvms: UVMS, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` start states and constant forces that do not diverge within a second."""
    Q, V, _, TAU = random_states(uvms, n, seed=13)
    TAU[:, 6:] *= 0.01  # the light arm links: joint torques of 0.1 N m
    return Q, 0.2 * V, TAU


def _rollout_row(uvms: UVMS, mujoco: Any, mj: Any, dt: float, threads: int, quick: bool
                 ) -> dict[str, Any]:
    """``uvms_pin.sim.rollout`` against ``mujoco.rollout``: same runs, steps, threads, RK4 step."""
    runs, n_steps = (4 * threads, 20) if quick else (16 * threads, 200)
    Q0, V0, TAU = _rollout_starts(uvms, runs)
    ours = median_of_runs(lambda: rollout(uvms, Q0, V0, TAU, dt, n_steps, threads=threads),
                    2 if quick else 3)
    row: dict[str, Any] = {"name": "rollout vs mujoco.rollout", "runs": runs,
                           "steps": n_steps, "threads": threads,
                           "steps_per_s": runs * n_steps / ours.median}
    if mj is None:
        return row
    from mujoco import rollout as mj_rollout

    mj_model, _ = mj
    mj_model.opt.timestep = dt
    mj_model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    datas = [mujoco.MjData(mj_model) for _ in range(threads)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty((runs, mujoco.mj_stateSize(mj_model, spec)))
    for b in range(runs):
        d = datas[0]
        d.qpos[:] = np.concatenate([Q0[b, :3], Q0[b, [6, 3, 4, 5]], Q0[b, 7:]])
        d.qvel[:] = V0[b]
        mujoco.mj_getState(mj_model, d, state[b], spec)
    control = np.repeat(TAU[:, None, :], n_steps, axis=1)
    theirs = median_of_runs(lambda: mj_rollout.rollout(
        mj_model, datas, state, control, control_spec=mujoco.mjtState.mjSTATE_QFRC_APPLIED,
        nstep=n_steps), 2 if quick else 3)
    mj_rate = runs * n_steps / theirs.median
    row.update(baseline=f"mujoco.rollout (RK4, {threads} MjData)", baseline_steps_per_s=mj_rate,
               ratio=row["steps_per_s"] / mj_rate,
               ratio_is="steps/s of uvms_pin.sim.rollout / steps/s of mujoco.rollout")
    return row


def _pinocchio_rows(uvms: UVMS, q: Any, v: Any, a: Any, tau: Any, repeat: int,
                    target: float) -> tuple[list[dict[str, Any]], dict[str, Timing]]:
    """The four per-call rows against bare Pinocchio, and our timings by name."""
    model = uvms.model
    data = model.createData()
    pairs = [
        ("forward_dynamics", lambda: uvms.forward_dynamics(q, v, tau),
         lambda: pin.aba(model, data, q, v, tau), "pin.aba", "<= 5x"),
        ("inverse_dynamics", lambda: uvms.inverse_dynamics(q, v, a),
         lambda: pin.rnea(model, data, q, v, a), "pin.rnea", "<= 5x"),
        ("mass_matrix", lambda: uvms.mass_matrix(q),
         lambda: pin.crba(model, data, q), "pin.crba", ""),
        ("nonlinear_effects", lambda: uvms.nonlinear_effects(q, v),
         lambda: pin.nonLinearEffects(model, data, q, v), "pin.nonLinearEffects", ""),
    ]
    rows, singles = [], {}
    for name, ours, base, base_name, goal in pairs:
        t_ours = time_call(ours, repeat=repeat, target=target)
        t_base = time_call(base, repeat=repeat, target=target)
        singles[name] = t_ours
        rows.append(_row(name, t_ours, t_base, base_name, goal))
    return rows, singles


def _mujoco_peer(uvms: UVMS, mujoco: Any, q: Any, v: Any, fd: Timing, repeat: int,
                 target: float) -> tuple[dict[str, Any], tuple[Any, Any]]:
    """``forward_dynamics`` against ``mj_forward``, and the MuJoCo (model, data)."""
    from .mujoco_model import load_mujoco

    mj_model, mj_data = load_mujoco(uvms)
    mj_data.qpos[:] = np.concatenate([q[:3], [q[6], q[3], q[4], q[5]], q[7:]])
    mj_data.qvel[:] = v
    t_mj = time_call(lambda: mujoco.mj_forward(mj_model, mj_data), repeat=repeat,
                     target=target)
    return (_row("forward_dynamics vs MuJoCo", fd, t_mj,
                 "mujoco.mj_forward (ellipsoid fluid model)", "<= 1x"), (mj_model, mj_data))


def _kane_row(q: Any, v: Any, tau: Any, fd: Timing, repeat: int,
              target: float) -> dict[str, Any]:
    """The Kane path's ``forward_dynamics`` against the Pinocchio path's."""
    from uvms_pin.kane import KaneUVMS

    kane = KaneUVMS.from_urdf(fluid=Fluid(current=CURRENT))
    t_kane = time_call(lambda: kane.forward_dynamics(q, v, tau), repeat=max(3, repeat // 3),
                       target=target)
    return _row("Kane forward_dynamics", t_kane, fd, "UVMS.forward_dynamics", "reference path")


def _batch_row(uvms: UVMS, Q: Any, V: Any, TAU: Any, fd: Timing,
               quick: bool) -> dict[str, Any]:
    """The batch API per state against the single call."""
    uvms.forward_dynamics_batch(Q[:100], V[:100], TAU[:100])  # warm-up (threads, compile)
    runs = []
    for _ in range(3 if quick else 5):
        start = time.perf_counter()
        uvms.forward_dynamics_batch(Q, V, TAU)
        runs.append((time.perf_counter() - start) / len(Q))
    per_state = float(np.median(runs))
    t_batch = Timing(per_state, min(runs), max(runs), len(Q), len(runs))
    return _row("forward_dynamics_batch (per state)", t_batch, fd, "UVMS.forward_dynamics",
                "<= 0.2x")


def _simulate_row(uvms: UVMS, mujoco: Any, mj: tuple[Any, Any] | None, q0: Any, v0: Any,
                  duration: float, dt: float) -> dict[str, Any]:
    """RK4 steps per second of ``simulate`` against ``mj_step`` with MuJoCo's RK4."""
    simulate(uvms, q0, v0, 0.05, dt=dt, joint_limits="ignore")
    start = time.perf_counter()
    simulate(uvms, q0, v0, duration, dt=dt, output_dt=duration, joint_limits="ignore")
    steps_per_s = duration / dt / (time.perf_counter() - start)
    sim_row: dict[str, Any] = {"name": "simulate RK4 steps/s", "steps_per_s": steps_per_s,
                               "target": ">= MuJoCo"}
    if mj is not None:
        mj_model, mj_data = mj
        mj_model.opt.timestep = dt
        mj_model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        n_steps = int(duration / dt)
        for _ in range(50):
            mujoco.mj_step(mj_model, mj_data)
        start = time.perf_counter()
        for _ in range(n_steps):
            mujoco.mj_step(mj_model, mj_data)
        mj_rate = n_steps / (time.perf_counter() - start)
        sim_row.update(baseline="mujoco.mj_step (RK4)", baseline_steps_per_s=mj_rate,
                       ratio=steps_per_s / mj_rate)
    return sim_row


def _chain_scaling(quick: bool, repeat: int,
                   target: float) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Cost against the number of links (generated chains): the sizes and their row."""
    scaling = []
    for n_links in CHAIN_LINKS[:2] if quick else CHAIN_LINKS:
        chain = UVMS.from_urdf_text(chain_urdf(n_links), fluid=Fluid(current=CURRENT))
        Qc, Vc, _, TAUc = random_states(chain, 1, seed=n_links)
        dc = chain.model.createData()
        t_c = time_call(lambda c=chain, x=Qc[0], y=Vc[0], z=TAUc[0]: c.forward_dynamics(x, y, z),
                        repeat=repeat, target=target)
        t_a = time_call(lambda c=chain, d=dc, x=Qc[0], y=Vc[0], z=TAUc[0]:
                        pin.aba(c.model, d, x, y, z), repeat=repeat, target=target)
        scaling.append({"links": n_links, "nv": chain.nv, "forward_dynamics_us": t_c.us,
                        "aba_us": t_a.us, "ratio": t_c.median / t_a.median})
    ratios = [s["ratio"] for s in scaling]
    row = {"name": "forward_dynamics / pin.aba across chains",
           "ratio": max(ratios) / min(ratios),
           "ratio_is": "largest over smallest forward_dynamics / pin.aba of the chains "
                       f"of {', '.join(str(s['links']) for s in scaling)} links",
           "links": [s["links"] for s in scaling]}
    return scaling, row


def _quadrature_scaling(q: Any, v: Any, tau: Any, aba_us: float, quick: bool, repeat: int,
                        target: float) -> list[dict[str, Any]]:
    """Cost against the drag quadrature order (``aba_us``: ``pin.aba`` [us])."""
    orders = []
    # every strip by Gauss-Legendre (the vehicle's lines too), then the default: the
    # two-axis lines in closed form and the cylinders at the default order
    cases = [(order, False) for order in ((2, 8, 32) if quick else (2, 4, 8, 16, 32, 64))]
    for order, exact in [*cases, (HydroOptions().drag_order, True)]:
        u = UVMS.from_urdf(fluid=Fluid(current=CURRENT),
                           hydro=HydroOptions(drag_order=order, exact_line_drag=exact))
        t_o = time_call(lambda u=u: u.forward_dynamics(q, v, tau), repeat=repeat, target=target)
        orders.append({"drag_order": order, "exact_line_drag": exact,
                       "strips": int(len(u.body_arrays.strips)),
                       "segments": int(len(u.body_arrays.segments)),
                       "forward_dynamics_us": t_o.us,
                       "ratio_to_aba": t_o.median / aba_us * 1e6})
    return orders


def _paper_wall_time() -> float:
    """Wall time [s] of ``uvms paper`` with its defaults (a subprocess)."""
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "uvms_pin.cli", "paper", "--out", tmp,
                        "--quiet"], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - start


def _machine(mujoco: Any) -> dict[str, Any]:
    """The machine and the versions the results were measured with."""
    return {"platform": platform.platform(), "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(), "pinocchio": pin.__version__,
            "mujoco": getattr(mujoco, "__version__", None) if mujoco else None,
            "numpy": np.__version__, "uvms_pin": uvms_pin_version}


def run_suite(*, repeat: int = 15, target: float = 0.02, batch: int = 10_000,
              quick: bool = False, paper: bool = True, progress: bool = True) -> dict[str, Any]:
    """Run every measurement and return the results (JSON-serializable).

    Args:
        repeat: Timing batches per figure (the median is reported).
        target: Seconds per timing batch.
        batch: Number of states of the batch-API measurement.
        quick: Fewer chain sizes and quadrature orders, short simulations (smoke runs).
        paper: Also time ``uvms paper`` with its defaults (a minute or so).
        progress: Print what is being measured on stderr.
    """
    def say(text: str) -> None:
        if progress:
            print(f"bench: {text}", file=sys.stderr, flush=True)

    uvms = UVMS.from_urdf(fluid=Fluid(current=CURRENT))
    Q, V, A, TAU = random_states(uvms, max(batch, 1))
    q, v, a, tau = Q[0], V[0], A[0], TAU[0]

    say("per call against bare Pinocchio")
    rows, singles = _pinocchio_rows(uvms, q, v, a, tau, repeat, target)
    fd = singles["forward_dynamics"]
    mujoco = import_mujoco()
    mj = None
    if mujoco is not None:
        say("MuJoCo peer")
        mj_row, mj = _mujoco_peer(uvms, mujoco, q, v, fd, repeat, target)
        rows.append(mj_row)
    else:
        say("MuJoCo not installed (pip install 'uvms-pin[bench]'): peer rows skipped")
    say("Kane path")
    rows.append(_kane_row(q, v, tau, fd, repeat, target))
    say(f"batch API over {len(Q)} states")
    rows.append(_batch_row(uvms, Q, V, TAU, fd, quick))
    threads = min(THREADS, max_threads())
    say(f"batch of {len(Q)} states on 1 and {threads} threads")
    rows.append(_batch_threads_row(uvms, Q, V, TAU, threads, 3 if quick else 5))

    say("simulation throughput")
    duration, dt = (1.0 if quick else 5.0), 0.005
    q0, v0 = uvms.neutral(), 0.2 * np.ones(uvms.nv)
    rows.append(_simulate_row(uvms, mujoco, mj, q0, v0, duration, dt))
    rows.append(_recording_row(uvms, q0, v0, duration, dt, 3 if quick else 7))
    say(f"batch rollouts on {threads} threads")
    rows.append(_rollout_row(uvms, mujoco, mj, dt, threads, quick))
    say("controller loop (Simulator.step, allocation)")
    rows.extend(controller_loop_rows(uvms, mj, quick=quick, repeat=repeat, target=target))
    say("derivatives (Pinocchio's rigid derivatives, mjd_transitionFD)")
    rows.extend(derivative_rows(uvms, mujoco, q, v, a, tau, repeat=repeat, target=target))
    say("optimal control (FDDP on the reach of uvms plan)")
    rows.extend(ocp_rows(quick=quick))
    rows.extend(mpc_rows(quick=quick))
    rows.extend(identify_rows(quick=quick))
    say("constrained step (four contacts, mj_step on the same contacts, the Python step)")
    rows.extend(contact_rows(quick=quick))

    say("scaling with the number of links")
    scaling, chain_row = _chain_scaling(quick, repeat, target)
    rows.append(chain_row)
    say("scaling with the quadrature order")
    orders = _quadrature_scaling(q, v, tau, rows[0]["baseline_us"], quick, repeat, target)
    paper_s = None
    if paper:
        say("uvms paper with its defaults (about a minute)")
        paper_s = _paper_wall_time()
    return {
        "machine": _machine(mujoco),
        "settings": {"repeat": repeat, "target_s": target, "batch": len(Q), "quick": quick,
                     "model": "bundled UVMS, all terms on, current (0.5, 0, 0) m/s"},
        "rows": [judge(row) for row in rows],
        "scaling_links": scaling,
        "scaling_quadrature": orders,
        "uvms_paper_wall_s": paper_s,
    }
