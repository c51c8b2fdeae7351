"""Benchmark rows of the constrained step (issue 31): ratios measured in the same run.

The bundled ``bluerov2_heavy_alpha5`` (arm locked) in a light fluid (``rho = 500``, so it
sinks) at rest on four skids (``PlaneContact("vehicle", SKIDS, ...)``, mu 0.5), the setup
of tests/contact/test_contact_stepping.py:

* one ``Simulator`` step with the four contacts against one unconstrained ``Simulator``
  step of the same model and dt (the compiled RKMK4); issue 31's target <= 3x;
* the same constrained step against MuJoCo's ``mj_step`` (Euler, the same dt) on the peer
  model (:mod:`uvms_pin.benchmarks.mujoco_model`) with four small spheres at the skid
  points and a plane, at rest on the plane (four contacts). Without MuJoCo it is absent;
* for reference, the Python step (:class:`~uvms_pin.sim.constrained.ConstrainedStepper`,
  the specification) against the compiled one
  (:class:`~uvms_pin.sim.compiled_constrained.CompiledConstrainedStepper`, cold as the
  Python step: the same ADMM iterations), both ``step`` with the forces from the settled
  state. Without the compiled step it is absent.

Both ratios are of medians of interleaved runs of :data:`STEPS` steps each
(:func:`~uvms_pin.benchmarks.timing.median_of_interleaved_runs`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from typing import Any

import numpy as np

from hydrodynamics import Fluid
from uvms_pin.contact import PlaneContact
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.sim import Simulator
from uvms_pin.sim.compiled_constrained import CompiledConstrainedStepper
from uvms_pin.sim.constrained import ConstrainedStepper
from uvms_pin.system import UVMS

from .inputs import import_mujoco
from .timing import Timing, median_of_interleaved_runs

__all__ = ["contact_rows", "step_parts", "SKIDS", "STEPS"]

DT = 0.005
"""The step of both rows [s] (the stepping tests')."""

STEPS = 200
"""Steps per timed run."""

ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(0.2, 0.15, -0.15), (0.2, -0.15, -0.15), (-0.2, 0.15, -0.15),
                  (-0.2, -0.15, -0.15)])
"""The four skid points in the vehicle frame [m]."""

SKID_RADIUS = 0.01
"""Radius of the peer's skid spheres [m] (its plane lowered by it)."""


def _per_step(t: Timing) -> Timing:
    return Timing(t.median / STEPS, t.low / STEPS, t.high / STEPS, STEPS, t.batches)


def _steps(step: Callable[[], object]) -> Callable[[], None]:
    def run() -> None:
        for _ in range(STEPS):
            step()
    return run


def _mujoco_peer(uvms: UVMS, plane: float, q0: np.ndarray) -> tuple[Any, Any]:
    """The peer with skid spheres and a plane, settled on it: ``(model, data)``."""
    import mujoco

    from .mujoco_model import to_mjcf

    root = ET.fromstring(to_mjcf(uvms, timestep=DT, integrator="Euler"))
    vehicle = root.find(".//body[@name='vehicle']")
    assert vehicle is not None
    for k, p in enumerate(SKIDS):
        ET.SubElement(vehicle, "geom", name=f"skid{k}", type="sphere",
                      size=repr(SKID_RADIUS), pos=" ".join(map(repr, p.tolist())),
                      mass="0", contype="1", conaffinity="1", condim="3",
                      friction="0.5 0.005 0.0001", fluidshape="none")
    ET.SubElement(root.find("worldbody"), "geom", name="floor", type="plane",  # type: ignore[arg-type]
                  size="5 5 0.1", pos=f"0 0 {float(plane) - SKID_RADIUS!r}", contype="1",
                  conaffinity="1", condim="3", friction="0.5 0.005 0.0001")
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    data = mujoco.MjData(model)
    data.qpos[:3] = q0[:3]
    data.qpos[3:7] = [q0[6], q0[3], q0[4], q0[5]]
    for _ in range(round(2.0 / DT)):  # 2 s: onto the skids and at rest
        mujoco.mj_step(model, data)
    return model, data


def _settled() -> tuple[UVMS, np.ndarray, float, list[PlaneContact], Simulator]:
    """The model, q0, the plane's offset, the contacts and a Simulator settled on them."""
    uvms = UVMS.from_urdf(bundled_urdf_path("bluerov2_heavy_alpha5"), fluid=Fluid(rho=500.0),
                          locked_joints=ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    plane = q0[2] - 0.15  # the skids on the plane
    contacts = [PlaneContact("vehicle", SKIDS, offset=plane, mu=0.5)]
    constrained = Simulator(uvms, dt=DT, q0=q0, record_every=0, contacts=contacts)
    for _ in range(round(1.0 / DT)):  # settled on the four skids
        constrained.step()
    return uvms, q0, plane, contacts, constrained


def step_parts(runs: int = 15) -> dict[str, float]:
    """Where a constrained Simulator step goes, at rest [us per call, medians]."""
    uvms, q0, _, contacts, sim = _settled()
    q, v, tau = sim.q, sim.v, np.zeros(uvms.nv)
    q1, v1, M, h = np.zeros(uvms.nq), np.zeros(uvms.nv), np.zeros((6, 6)), np.zeros(6)
    warm = CompiledConstrainedStepper(uvms, contacts, q0, warm_start=True)
    warm.step(q, v, tau, DT)  # its start: this state's impulse
    core = uvms.core.core
    parts: dict[str, Callable[[], object]] = {
        "Simulator.step": sim.step,
        "step_into, warm (the compiled step and its Python call)":
            lambda: warm.step_into(q, v, tau, DT, q1, v1),
        "step, warm, with the forces": lambda: warm.step(q, v, tau, DT),
        "_core mass_matrix": lambda: core.mass_matrix(q, M, True, True),
        "_core bias": lambda: core.bias(q, v, h)}
    timings = median_of_interleaved_runs([_steps(f) for f in parts.values()], runs)
    return {name: t.median / STEPS * 1e6 for name, t in zip(parts, timings, strict=True)}


def contact_rows(*, quick: bool) -> list[dict[str, Any]]:
    """The rows (module docstring)."""
    runs = 5 if quick else 15
    uvms, q0, plane, contacts, constrained = _settled()
    free = Simulator(uvms, dt=DT, q0=q0, record_every=0)
    fns = [_steps(constrained.step), _steps(free.step)]
    mujoco = import_mujoco()
    mj = None
    if mujoco is not None:
        mj = _mujoco_peer(uvms, plane, q0)
        fns.append(_steps(lambda m=mj[0], d=mj[1]: mujoco.mj_step(m, d)))
    state = (constrained.q, constrained.v, np.zeros(uvms.nv), DT)
    for cls in (ConstrainedStepper, CompiledConstrainedStepper):  # from the settled state
        stepper = cls(uvms, contacts, q0)
        fns.append(_steps(lambda s=stepper: s.step(*state)))
    timings = [_per_step(t) for t in median_of_interleaved_runs(fns, runs)]
    ours, base = timings[0], timings[1]
    common = {"us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6], "dt": DT,
              "contacts": len(SKIDS)}
    rows = [{"name": "Simulator.step, four contacts", **common,
             "baseline": "Simulator.step without contacts (compiled RKMK4)",
             "baseline_us": base.us, "ratio": ours.median / base.median,
             "ratio_is": "constrained step / unconstrained step, same model and dt",
             "target": "<= 3x"}]
    if mj is not None:
        peer = timings[2]
        rows.append({"name": "Simulator.step, four contacts vs MuJoCo", **common,
                     "baseline": "mujoco.mj_step (Euler, four contacts)",
                     "baseline_us": peer.us, "ratio": ours.median / peer.median,
                     "ratio_is": "constrained step / mj_step on the same contacts",
                     "target": "compared (issue 31 sets no bound)",
                     "mujoco_contacts": int(mj[1].ncon)})
    python, compiled = timings[-2], timings[-1]
    rows.append({"name": "ConstrainedStepper.step, four contacts (Python reference)",
                 "us": python.us, "spread_us": [python.low * 1e6, python.high * 1e6],
                 "dt": DT, "contacts": len(SKIDS),
                 "baseline": "CompiledConstrainedStepper.step (cold, with its forces)",
                 "baseline_us": compiled.us, "ratio": python.median / compiled.median,
                 "ratio_is": "Python step / compiled step, same state",
                 "target": "(reference)"})
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the rows (``python -m uvms_pin.benchmarks.contact_rows [--quick]``)."""
    import argparse

    from .targets import judge

    parser = argparse.ArgumentParser(
        description="Benchmark rows of the constrained step (docs/performance.md).",
        epilog="example: python -m uvms_pin.benchmarks.contact_rows")
    parser.add_argument("--quick", action="store_true", help="fewer runs (a smoke test)")
    parser.add_argument("--parts", action="store_true",
                        help="where the constrained step's microseconds go, instead")
    args = parser.parse_args(argv)
    if args.parts:
        for name, us in step_parts(5 if args.quick else 15).items():
            print(f"{name}: {us:.2f} us")
        return 0
    for row in contact_rows(quick=args.quick):
        row = judge(row)
        verdict = "" if row.get("met") is None else (
            f" (target {row['target']}: {'met' if row['met'] else 'not met'})")
        print(f"{row['name']}: {row['us']:.1f} us [{row['spread_us'][0]:.1f}-"
              f"{row['spread_us'][1]:.1f}], {row['baseline']} {row['baseline_us']:.1f} us, "
              f"ratio {row['ratio']:.2f}{verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
