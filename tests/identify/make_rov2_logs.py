"""Write the rov2 demo logs of docs/identification.md (tests/data/identify/rov2_demo_*.csv).

The 'true' vehicle is tests/data/identify/rov2.urdf with four values changed (TRUTH);
its arm rests 2 s, then swings (tests/identify/synthetic.py, seeds 21 and 22); the
joints are logged at 20 Hz in degrees, the AHRS at 25 Hz with 0.05 deg of white noise
(seed 5) on roll and pitch, the vehicle starting at rest in its equilibrium attitude.
Run from the repository: ``python tests/identify/make_rov2_logs.py``.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from uvms_pin import UVMS
from uvms_pin.identify.model_at import ParametrizedModel, own_center_of_mass
from uvms_pin.identify.parameters import parameter_catalog
from uvms_pin.sim import simulate
from uvms_pin.sim.trajectory import euler_zyx

HERE = Path(__file__).resolve().parent
DATA = HERE.parent / "data" / "identify"
TRUTH = {"cob_z": 0.042, "added_inertia_pitch": 0.6, "linear_damping_pitch": 0.3,
         "drag_upper": 1.6}


def _quaternion_wxyz(roll: float, pitch: float, yaw: float) -> list[float]:
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]


def write_trial(name: str, seed: int, rng: np.random.Generator) -> None:
    import sys

    sys.path.insert(0, str(HERE))
    from synthetic import arm_motion

    base = UVMS.from_urdf(DATA / "rov2.urdf")
    catalog = parameter_catalog(base, own_center_of_mass(base.description.source.text, "hull"))
    truth = ParametrizedModel(base, list(catalog.values())).model_at(
        {**{n: s.prior for n, s in catalog.items()}, **TRUTH})
    motion = arm_motion(base, 30.0, seed, still=2.0)
    t_joint = np.arange(0.0, motion.end, 0.05)
    from uvms_pin.trim import equilibrium

    eq = equilibrium(truth, motion.positions(0.0))  # logs start with the vehicle at rest
    q0 = truth.neutral()
    q0[3:7] = np.roll(_quaternion_wxyz(eq.roll, eq.pitch, 0.0), -1)  # x, y, z, w
    q0[7:] = motion.positions(0.0)
    traj = simulate(truth, q0, None, motion.end, motion=motion, dt=0.005, output_dt=0.04,
                    progress=False)
    angles = euler_zyx(traj.R_WB)
    with open(DATA / f"{name}_arm.csv", "w", newline="") as f:  # noqa: PTH123
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["stamp_ms", "shoulder_deg", "elbow_deg"])
        for t in t_joint:
            w.writerow([f"{1000 * t:.1f}", *(f"{math.degrees(a):.5f}"
                                             for a in motion.positions(t))])
    noise = rng.normal(scale=math.radians(0.05), size=(traj.t.size, 2))
    with open(DATA / f"{name}_ahrs.csv", "w", newline="") as f:  # noqa: PTH123
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["stamp_ms", "qw", "qx", "qy", "qz"])
        for t, (r, p, y), (nr, npi) in zip(traj.t, angles, noise):
            w.writerow([f"{1000 * t:.1f}", *(f"{c:.9f}" for c in
                                             _quaternion_wxyz(r + nr, p + npi, y))])


if __name__ == "__main__":
    rng = np.random.default_rng(5)
    for k, name in enumerate(("rov2_demo-0", "rov2_demo-1")):
        write_trial(name, 21 + k, rng)
