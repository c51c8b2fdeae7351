"""Synthetic trials for the identification's tests: a known model, simulated, plus noise."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.identify.model_at import ParametrizedModel, own_center_of_mass
from uvms_pin.identify.parameters import parameter_catalog
from uvms_pin.identify.problem import Problem
from uvms_pin.identify.trials import TrialSetup
from uvms_pin.sim import SampledJointMotion

DATA = Path(__file__).resolve().parents[1] / "data"
ROV2 = DATA / "identify" / "rov2.urdf"
IMU_NOISE_DEG = 0.05
"""White noise of the synthetic IMU [deg] (a MEMS AHRS's attitude noise is 0.02-0.1 deg)."""


def catalog(uvms: Any) -> dict[str, Any]:
    vehicle = uvms.description.root_link
    return parameter_catalog(uvms, own_center_of_mass(uvms.description.source.text, vehicle))


def arm_motion(uvms: Any, duration: float, seed: int, still: float = 0.0) -> SampledJointMotion:
    """Smooth joint swings (sums of two sines per joint, within a third of the limits),
    after ``still`` seconds at rest, ramped in over 2 s."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + 0.05, 0.05)
    lo, hi = uvms.joint_lower_limits, uvms.joint_upper_limits
    mid, half = 0.5 * (lo + hi), 0.33 * 0.5 * (hi - lo)
    cols = []
    for j in range(uvms.nv - 6):
        f1, f2 = rng.uniform(0.1, 0.3), rng.uniform(0.3, 0.6)
        p1, p2 = rng.uniform(0, 2 * np.pi, 2)
        s = 0.6 * np.sin(2 * np.pi * f1 * t + p1) + 0.4 * np.sin(2 * np.pi * f2 * t + p2)
        ramp = np.clip((t - still) / 2.0, 0.0, 1.0)
        cols.append(mid[j] + half[j] * s * ramp ** 2 * (3.0 - 2.0 * ramp))
    return SampledJointMotion(t, np.array(cols).T, cutoff_hz=None)


def synthetic_setup(uvms: Any, name: str, duration: float, seed: int) -> TrialSetup:
    """A trial with the vehicle level at rest and an IMU at 20 Hz (filled by :func:`measure`)."""
    motion = arm_motion(uvms, duration, seed)
    imu_t = np.arange(0.0, motion.end, 0.05)
    return TrialSetup(name, motion, 0.0, float(motion.end), np.array([0.0, 0.0, 0.0, 1.0]),
                      (0.0, float(motion.end)), imu_t, np.zeros((imu_t.size, 2)))


def measure(problem: Problem, truth: dict[str, float], seed: int) -> list[TrialSetup]:
    """The problem's trials with the IMU reading the truth's simulation plus white noise."""
    rng = np.random.default_rng(seed)
    x_true = np.array([s.coordinate(truth[s.name]) for s in problem.fitted])
    out = []
    for setup, res in zip(problem.setups, problem.simulate(x_true)):
        m = res.samples
        simulated = np.stack([res.r[:m], res.r[m:]], axis=1) + res.measured
        noisy = simulated + rng.normal(scale=IMU_NOISE_DEG, size=simulated.shape)
        out.append(replace(setup, imu_deg=noisy))
    return out


def problem_for(uvms: Any, names: list[str], setups: list[TrialSetup]) -> Problem:
    cat = catalog(uvms)
    specs = [cat[n] for n in names]
    return Problem(ParametrizedModel(uvms, list(cat.values())), cat, specs, setups, dt=0.01,
                   output_dt=0.05, sigma_deg=IMU_NOISE_DEG, workers=1)
