"""A trial set up for a replay or a fit: start, motion, window, the IMU's mounting, the clocks.

:func:`replay_setup` is the one function that turns a recorded trial and a model into
what a simulation of it needs (:class:`ReplaySetup`); ``uvms replay``
(:mod:`uvms_pin.studies.replay.trial`) and the identification use it, so that a replay
of an identified model reproduces the fit's numbers. :func:`imu_roll_pitch_deg` gives
the attitude the IMU would read on a simulated vehicle, the one compared with the log.

The model's ``<measurement>`` element (:mod:`uvms_pin.readers.measurement`) is applied:

* the IMU's mounting: the IMU frame I is fixed to the vehicle's body B (the root link,
  or a link fixed to it; its placement composed), ``R_BI = R_BL R_LI``; the IMU reads
  ``R_WI = R_WB R_BI``. So the initial attitude from the IMU's rest quaternion is
  ``R_WB0 = R_WI_rest R_BI^T``, and the simulated roll and pitch compared with the IMU
  are those of ``R_WB(t) R_BI`` (ZYX Euler angles). The mocap, which tracks the body,
  is compared with the body's own attitude ``R_WB(t)``;
* the clock shift: without ``time_shift`` in the configuration (``--time-shift``), the
  model's ``<clock_shift>`` is used, else 0; a given shift (a number or ``"auto"``)
  wins. :attr:`ReplaySetup.time_shift_source` says which.

A model without the element is replayed as before: the initial attitude is the rest
quaternion itself (also with a mounting that is exactly the identity) and the compared
angles the body's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.conventions import matrix_to_quaternion
from uvms_pin.readers.measurement import MeasurementSpec
from uvms_pin.readers.rpy import rpy_to_matrix
from uvms_pin.sim.trajectory import euler_zyx, quaternion_to_rotation
from uvms_pin.studies.replay.config import ReplayConfig, ReplayError

__all__ = ["ReplaySetup", "equilibrium_roll_pitch_deg", "imu_roll_pitch_deg",
           "imu_rotation_in_body", "joint_map", "mean_quaternion", "replay_setup"]

FloatArray = NDArray[np.float64]

SOURCE_GIVEN = "given (--time-shift, ReplayConfig.time_shift)"
SOURCE_AUTO = ("auto (--time-shift auto: the shift in [-1, 1] s with the smallest pitch RMSE "
               "against the IMU)")
SOURCE_DEFAULT = ("default (0: no --time-shift, and the model has no "
                  "<measurement><clock_shift>)")


@dataclass(frozen=True, eq=False)
class ReplaySetup:
    """What a simulation of one trial on one model needs.

    Attributes:
        q0: Initial configuration, shape (nq,): the vehicle at the origin at rest, its
            attitude from the IMU's rest quaternion and the IMU's mounting
            (``R_WB0 = R_WI_rest R_BI^T``), the joints where the motion starts.
        motion: The joints' prescribed motion (:class:`uvms_pin.sim.SampledJointMotion`)
            on the simulation clock: simulation time 0 is trial time :attr:`t0`.
        t0: Trial-clock time of the simulation's start [s]: the later of the joint
            data's first sample and the IMU's.
        duration: Simulated time [s] (to the end of the joint data).
        window: (start, end) of the comparison on the trial clock [s].
        rest: Which IMU samples lie in the rest window ``[t0, t0 + rest_window]``,
            boolean, shape (Ni,).
        R_BI: The IMU frame's axes in the vehicle's body frame (the root link), shape
            (3, 3); the identity without a ``<measurement><imu>``.
        imu_link: The link the model's ``<imu>`` names, or None.
        time_shift: The IMU/mocap clock's delay behind the joint log [s], or ``"auto"``
            (chosen after the simulation, :func:`uvms_pin.studies.replay.trial.run_case`).
        time_shift_source: Where :attr:`time_shift` came from (module docstring).
    """

    q0: FloatArray
    motion: Any
    t0: float
    duration: float
    window: tuple[float, float]
    rest: NDArray[np.bool_]
    R_BI: FloatArray
    imu_link: str | None
    time_shift: float | str
    time_shift_source: str

    @property
    def has_imu_rotation(self) -> bool:
        """True when the model gives the IMU's mounting (``<measurement><imu>``)."""
        return self.imu_link is not None


def joint_map(uvms: Any, mapping: Any) -> dict[str, tuple[str, float]]:
    """Joint name -> (log column, offset [rad]) of a trial format for a model.

    The mapping's own ``[joints.map]``, else the Hinsdale map when the model's joints
    are among its joints.

    Raises:
        ReplayError: when there is neither.
    """
    from uvms_pin.presets.bluerov2_alpha5 import HINSDALE_JOINT_MAP

    if mapping.joint_map is not None:
        return dict(mapping.joint_map)
    if set(uvms.joint_names) <= set(HINSDALE_JOINT_MAP):
        return HINSDALE_JOINT_MAP
    raise ReplayError(f"no column-to-joint map for the joints {list(uvms.joint_names)}: give "
                      "one in the TOML mapping file ([joints.map])")


def mean_quaternion(quat: FloatArray) -> FloatArray:
    """Average of nearby unit quaternions (x, y, z, w): sign-aligned mean, normalized."""
    signs = np.sign(quat @ quat[0])
    mean = (quat * signs[:, None]).mean(axis=0)
    return mean / np.linalg.norm(mean)


def imu_rotation_in_body(uvms: Any, measurement: MeasurementSpec) -> FloatArray:
    """``R_BI``: the IMU's axes in the vehicle's body frame, shape (3, 3).

    The identity without an ``<imu>``; else ``R_BL R_LI`` with ``R_BL`` the placement of
    the IMU's link in the body of the free-flyer joint (the root link): the root link
    itself, or a link fixed (or locked) to it.

    Raises:
        ReplayError: when the IMU's link is not in the model, or moves relative to the
            vehicle (a free joint lies between it and the root link).
    """
    import pinocchio as pin

    if measurement.imu_link is None:
        return np.eye(3)
    model = uvms.model
    link = measurement.imu_link
    if not model.existFrame(link, pin.FrameType.BODY):
        raise ReplayError(f"the IMU's link {link!r} (<measurement><imu>) is not a link of "
                          "the model")
    frame = model.frames[model.getFrameId(link, pin.FrameType.BODY)]
    if frame.parentJoint != 1:  # 1: the free flyer, the vehicle's body
        raise ReplayError(
            f"the IMU's link {link!r} (<measurement><imu>) moves relative to the vehicle "
            f"(joint {model.names[frame.parentJoint]!r} lies between them); the IMU must be "
            "on the vehicle's body (its root link, or a link fixed to it)")
    return np.asarray(frame.placement.rotation) @ measurement.imu_rotation


def imu_roll_pitch_deg(q: ArrayLike, R_BI: ArrayLike | None = None
                       ) -> tuple[FloatArray, FloatArray]:
    """Roll and pitch [deg] the IMU reads on a simulated vehicle: those of ``R_WB R_BI``.

    ZYX Euler angles, the roll unwrapped, as :attr:`uvms_pin.sim.Trajectory.euler_zyx`
    (which they equal, bit for bit, with ``R_BI`` None).

    Args:
        q: Configurations, shape (N, nq) (the vehicle's quaternion x, y, z, w in
            ``q[:, 3:7]``).
        R_BI: The IMU's axes in the vehicle's body frame, shape (3, 3)
            (:attr:`ReplaySetup.R_BI`), or None for the body's own attitude.

    Returns:
        ``(roll_deg, pitch_deg)``, each shape (N,).
    """
    R = quaternion_to_rotation(np.asarray(q, dtype=np.float64)[:, 3:7])
    if R_BI is not None:
        R = R @ np.asarray(R_BI, dtype=np.float64)
    angles = euler_zyx(R)
    return np.degrees(np.unwrap(angles[:, 0])), np.degrees(angles[:, 1])


def equilibrium_roll_pitch_deg(roll: float, pitch: float, R_BI: ArrayLike | None = None
                               ) -> tuple[float, float]:
    """Roll and pitch [deg] the IMU reads when the body is at roll, pitch [rad].

    The yaw does not change the roll and pitch of ``R_WB R_BI`` (a rotation about the
    vertical on the left), so 0 is taken.
    """
    if R_BI is None:
        return float(np.degrees(roll)), float(np.degrees(pitch))
    angles = euler_zyx(rpy_to_matrix((roll, pitch, 0.0)) @ np.asarray(R_BI, dtype=np.float64))
    return float(np.degrees(angles[0])), float(np.degrees(angles[1]))


def _time_shift(config: ReplayConfig, measurement: MeasurementSpec, label: str
                ) -> tuple[float | str, str]:
    """The shift to use and where it came from (module docstring)."""
    if config.time_shift == "auto":
        return "auto", SOURCE_AUTO
    if config.time_shift is not None:
        return float(config.time_shift), SOURCE_GIVEN
    if measurement.clock_shift is not None:
        return measurement.clock_shift, f"model (<measurement><clock_shift> of {label})"
    return 0.0, SOURCE_DEFAULT


def replay_setup(trial: Any, config: ReplayConfig, uvms: Any, *,
                 measurement: MeasurementSpec | None = None) -> ReplaySetup:
    """Set up ``trial`` for a simulation on ``uvms`` (module docstring).

    Args:
        trial: The recorded trial (:class:`uvms_pin.data.Trial`).
        config: The replay's options: ``mapping`` (the joint map), ``cutoff_hz``,
            ``rest_window``, ``window``, ``time_shift``.
        uvms: The model (its joints, and its ``<measurement>``).
        measurement: The IMU's mounting and the clock shift to use instead of the
            model's (e.g. a fit's candidate values); default ``uvms.measurement``.

    Raises:
        ReplayError: when the IMU does not cover the start of the joint data, the model
            has no joint map for the trial format, or the IMU's link moves relative to
            the vehicle.
    """
    from uvms_pin.data import get_mapping
    from uvms_pin.sim import SampledJointMotion

    spec = uvms.measurement if measurement is None else measurement
    columns = joint_map(uvms, get_mapping(config.mapping))
    motion = SampledJointMotion.from_columns(trial.joint_times, trial.joint_columns, columns,
                                             uvms.joint_names, cutoff_hz=config.cutoff_hz)
    t0 = max(motion.start, float(trial.imu_times[0]))
    rest = (trial.imu_times >= t0) & (trial.imu_times <= t0 + config.rest_window)
    if not rest.any():
        raise ReplayError(f"trial {trial.name}: no IMU sample in the rest window "
                          f"[{t0:.3g}, {t0 + config.rest_window:.3g}] s")
    R_BI = imu_rotation_in_body(uvms, spec)
    q0 = uvms.neutral()
    q_WI_rest = mean_quaternion(trial.imu_quat_xyzw[rest])
    if np.array_equal(R_BI, np.eye(3)):  # no mounting (or none to apply): as before
        q0[3:7] = q_WI_rest
    else:
        R_WB0 = quaternion_to_rotation(q_WI_rest) @ R_BI.T
        q0[3:7] = matrix_to_quaternion(R_WB0)
    # the motion's clock starts at t0: shift its breaks so that simulation time 0 = t0
    motion = SampledJointMotion.from_columns(trial.joint_times - t0, trial.joint_columns,
                                             columns, uvms.joint_names,
                                             cutoff_hz=config.cutoff_hz)
    q0[7:] = motion.positions(0.0)
    label = str(uvms.path) if uvms.path is not None else "the model"
    shift, source = _time_shift(config, spec, label)
    window = config.window or (t0, t0 + motion.end)
    return ReplaySetup(q0, motion, t0, float(motion.end), window, rest, R_BI, spec.imu_link,
                       shift, source)
