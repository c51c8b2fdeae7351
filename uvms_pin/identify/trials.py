"""The trials of an identification: read as ``uvms replay`` reads them, and their residuals.

:func:`prepare_trial` reads one trial into a :class:`TrialSetup` (the joint motion on
the simulation clock, the IMU's rest attitude, the comparison window, the IMU
samples), exactly as :func:`uvms_pin.studies.replay.trial.simulate_trial` does.
:func:`trial_residuals` compares a simulation with the IMU: for each IMU sample in
the window, the simulated roll and pitch (of ``R_WB R_BI``, interpolated linearly
between the simulation's samples at ``t_meas - shift`` as the replay's RMSE does)
minus the measured ones, in degrees; with the sensitivities of the run, their
Jacobian with respect to the fit coordinates (:mod:`uvms_pin.identify.measurement`
for the angles' derivatives; the clock shift's column is minus the interpolant's
slope, exact for the piecewise-linear interpolation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.identify.measurement import (
    initial_attitude_derivative,
    interpolation,
    roll_pitch_derivatives,
    rotation_rpy,
)
from uvms_pin.identify.parameters import IdentifyError
from uvms_pin.sim.trajectory import quaternion_to_rotation

__all__ = ["TrialSetup", "prepare_trial", "initial_state", "trial_residuals", "Residuals",
           "MIN_SAMPLES"]

FloatArray = NDArray[np.float64]

MIN_SAMPLES = 20
"""Fewest IMU samples in a trial's window that an identification accepts."""


@dataclass(frozen=True)
class TrialSetup:
    """One trial, ready to simulate and compare.

    Attributes:
        name: Trial name.
        motion: Joint motion on the simulation clock (time 0 = ``t0``).
        t0: Trial-clock time of the simulation's start [s].
        duration: Simulated time [s].
        rest_quat_xyzw: The IMU's mean attitude over the rest window (x, y, z, w).
        window: (start, end) of the comparison on the trial clock [s].
        imu_t: IMU sample times [s] on the trial clock.
        imu_deg: IMU (roll, pitch) [deg], shape (N, 2).
        mocap_t: Mocap sample times [s] on the trial clock, or None (no mocap).
        mocap_deg: Mocap (roll, pitch) [deg] of the vehicle body, (Nm, 2), or None.
    """

    name: str
    motion: Any
    t0: float
    duration: float
    rest_quat_xyzw: FloatArray
    window: tuple[float, float]
    imu_t: FloatArray
    imu_deg: FloatArray
    mocap_t: FloatArray | None = None
    mocap_deg: FloatArray | None = None


def prepare_trial(trial: Any, config: Any, uvms: Any) -> TrialSetup:
    """A read trial (:func:`uvms_pin.data.read_trial`) set up as the replay sets it up.

    Raises:
        IdentifyError: when the trial is too short (fewer than :data:`MIN_SAMPLES` IMU
            samples in its window) or its logs are not finite.
    """
    from uvms_pin.studies.replay.setup import mean_quaternion, replay_setup

    setup = replay_setup(trial, config, uvms)
    rest_quat = mean_quaternion(trial.imu_quat_xyzw[setup.rest])
    roll, pitch = trial.imu_roll_pitch_deg
    imu = np.stack([roll, pitch], axis=1)
    if not (np.all(np.isfinite(imu)) and np.all(np.isfinite(trial.imu_times))):
        raise IdentifyError(f"trial {trial.name}: the IMU log has values that are not finite")
    window = setup.window
    inside = (trial.imu_times >= window[0]) & (trial.imu_times <= window[1])
    if inside.sum() < MIN_SAMPLES or setup.duration < 10 * config.output_dt:
        raise IdentifyError(f"trial {trial.name} is too short: {int(inside.sum())} IMU samples "
                            f"in its window {window[0]:.3g}-{window[1]:.3g} s, over "
                            f"{setup.duration:.3g} s of joint motion (an identification needs "
                            f">= {MIN_SAMPLES} samples and {10 * config.output_dt:g} s)")
    mocap = trial.mocap_roll_pitch_deg
    return TrialSetup(trial.name, setup.motion, float(setup.t0), float(setup.duration),
                      np.asarray(rest_quat, dtype=np.float64), tuple(window),
                      np.asarray(trial.imu_times, dtype=np.float64), imu,
                      None if mocap is None else np.asarray(trial.mocap_times, dtype=np.float64),
                      None if mocap is None else np.stack(mocap, axis=1))


def initial_state(setup: TrialSetup, uvms: Any, rpy: FloatArray
                  ) -> tuple[FloatArray, FloatArray]:
    """(q0, d delta_0 / d rpy (3, 3)) of a trial at the IMU mounting ``rpy``.

    The vehicle at the IMU's rest attitude through the mounting ``R_BI(rpy)``, the joints
    at the motion's start (as :func:`uvms_pin.studies.replay.setup.replay_setup`).
    """
    from hydrodynamics.conventions import matrix_to_quaternion

    q0 = uvms.neutral()
    if np.any(rpy != 0.0):  # as replay_setup: R_WB0 = R_WI,rest R_BI^T
        q0[3:7] = matrix_to_quaternion(quaternion_to_rotation(setup.rest_quat_xyzw)
                                       @ rotation_rpy(rpy).T)
    else:  # the IMU is the body: its rest quaternion, unchanged (as replay_setup)
        q0[3:7] = setup.rest_quat_xyzw
    q0[7:] = setup.motion.positions(0.0)
    return q0, initial_attitude_derivative(rpy)


@dataclass(frozen=True)
class Residuals:
    """One trial's residuals and their derivatives (:func:`trial_residuals`).

    Attributes:
        r: Simulated minus measured angle [deg], roll of every sample then pitch, (2 M,).
        d_state: d r / d(the run's P sensitivity columns), (2 M, P), or None.
        d_mounting: d r / d(roll, pitch, yaw of the mounting) through the compared
            angles (not through the initial state: that is in the run's columns), (2 M, 3).
        d_shift: d r / d(clock shift) [deg/s], (2 M,).
        samples: M.
        t: The compared IMU samples' times on the trial clock [s], (M,).
        measured: Their measured (roll, pitch) [deg], (M, 2).
    """

    r: FloatArray
    d_state: FloatArray | None
    d_mounting: FloatArray
    d_shift: FloatArray
    samples: int
    t: FloatArray
    measured: FloatArray


def _compare(t_trial: FloatArray, angles: FloatArray, d_delta: FloatArray, d_rpy: FloatArray,
             t_meas: FloatArray, measured: FloatArray, window: tuple[float, float],
             shift: float, shift_range: tuple[float, float] | None, dq: FloatArray | None,
             what: str) -> tuple[FloatArray, FloatArray | None, FloatArray, FloatArray,
                                 NDArray[np.bool_]]:
    """(r, d_state, d_mounting, d_shift, inside) of one sensor against the simulation."""
    t = t_meas - shift
    lo, hi = max(window[0], t_trial[0]), min(window[1], t_trial[-1])
    if shift_range is None:
        inside = (t >= lo) & (t <= hi)
    else:
        inside = (t_meas >= lo + shift_range[1]) & (t_meas <= hi + shift_range[0])
    if inside.sum() < 2:
        raise IdentifyError(f"fewer than 2 {what} samples in the window at the clock shift "
                            f"{shift:.3g} s")
    k, w = interpolation(t_trial, t[inside])
    deg = 180.0 / math.pi

    def along(y: FloatArray) -> FloatArray:  # (N, 2, ...) -> (2 M, ...), roll rows first
        wk = w.reshape((-1,) + (1,) * (y.ndim - 1))
        z = ((1 - wk) * y[k] + wk * y[k + 1]) * deg
        return np.swapaxes(z, 0, 1).reshape((2 * k.size,) + y.shape[2:])

    r = along(angles) - measured[inside].T.reshape(-1)
    slope = (angles[k + 1] - angles[k]) / (t_trial[k + 1] - t_trial[k])[:, None] * deg
    d_state = (None if dq is None
               else along(np.einsum("nac,ncp->nap", d_delta, dq[:, 3:6, :])))
    return r, d_state, along(d_rpy), -slope.T.reshape(-1), inside


def trial_residuals(setup: TrialSetup, t_sim: FloatArray, q: FloatArray, rpy: FloatArray,
                    shift: float, dq: FloatArray | None = None,
                    shift_range: tuple[float, float] | None = None,
                    mocap_weight: float = 0.0) -> Residuals:
    """The trial's residuals against the IMU (and the mocap), and their derivatives.

    Args:
        setup: The trial.
        t_sim: The simulation's sample times [s] (simulation clock).
        q: Its configurations (N, nq).
        rpy: The IMU mounting angles [rad].
        shift: The IMU's (and mocap's) clock delay [s].
        dq: The run's vehicle-tangent sensitivities (N, 6, P) (None: no Jacobian).
        shift_range: (lowest, highest) clock shift a fit may try [s]: the samples
            compared are then those inside the window at every shift of the range, the
            same at every evaluation (a least-squares problem has a fixed number of
            residuals). None: the samples inside at ``shift`` (the replay's RMSE).
        mocap_weight: Weight of the mocap's roll and pitch (of the vehicle body, as the
            replay compares them) against the IMU's; 0 (default) or no mocap: none. Its
            rows follow the IMU's.

    Raises:
        IdentifyError: when fewer than 2 IMU samples fall in the window.
    """
    t_trial = t_sim + setup.t0
    R_WB = quaternion_to_rotation(q[:, 3:7])
    angles, d_delta, d_rpy = roll_pitch_derivatives(R_WB, rpy)
    angles[:, 0] = np.unwrap(angles[:, 0])
    try:
        r, d_state, d_mount, d_shift, inside = _compare(
            t_trial, angles, d_delta, d_rpy, setup.imu_t, setup.imu_deg, setup.window, shift,
            shift_range, dq, "IMU")
    except IdentifyError as exc:
        raise IdentifyError(f"trial {setup.name}: {exc}") from None
    out = Residuals(r, d_state, d_mount, d_shift, int(inside.sum()), setup.imu_t[inside],
                    setup.imu_deg[inside])
    if mocap_weight <= 0.0 or setup.mocap_t is None or setup.mocap_deg is None:
        return out
    body, b_delta, b_rpy = roll_pitch_derivatives(R_WB, np.zeros(3))
    body[:, 0] = np.unwrap(body[:, 0])
    try:
        m_r, m_state, _, m_shift, _ = _compare(
            t_trial, body, b_delta, b_rpy, setup.mocap_t, setup.mocap_deg, setup.window,
            shift, shift_range, dq, "mocap")
    except IdentifyError as exc:
        raise IdentifyError(f"trial {setup.name}: {exc}") from None
    state = (None if d_state is None or m_state is None
             else np.vstack([d_state, mocap_weight * m_state]))
    return replace(out, r=np.concatenate([r, mocap_weight * m_r]), d_state=state,
                   d_mounting=np.vstack([d_mount, np.zeros((m_r.size, 3))]),
                   d_shift=np.concatenate([d_shift, mocap_weight * m_shift]))
