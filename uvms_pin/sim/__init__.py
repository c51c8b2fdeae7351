"""Simulation: integrators, prescribed motions, runs, rollouts, trajectories, derivatives."""

from uvms_pin.sim.joint_limits import JOINT_LIMIT_MODES, JointLimitError, JointLimitEvent
from uvms_pin.sim.motion import JointMotion, MotionError, QuinticWaypoints
from uvms_pin.sim.replay import model_for_trajectory
from uvms_pin.sim.rollout import rollout
from uvms_pin.sim.sampled_motion import SampledJointMotion
from uvms_pin.sim.sensitivities import (
    ParameterDirection,
    SensitivityRun,
    replay_sensitivities,
    replay_sensitivities_reference,
)
from uvms_pin.sim.sensors import Noise, SensorConfig, SensorReading, Sensors
from uvms_pin.sim.simulate import METHODS, SimulationInterrupted, simulate
from uvms_pin.sim.simulator import Simulator
from uvms_pin.sim.step_derivatives import (
    StepDerivatives,
    control_period_derivatives,
    rkmk4_step_derivatives,
)
from uvms_pin.sim.trajectory import (
    Trajectory,
    TrajectoryFileError,
    euler_zyx,
    quaternion_to_rotation,
    tilt_angle,
)

__all__ = [
    "JOINT_LIMIT_MODES",
    "JointLimitError",
    "JointLimitEvent",
    "Noise",
    "ParameterDirection",
    "SensitivityRun",
    "SensorConfig",
    "SensorReading",
    "Sensors",
    "Simulator",
    "StepDerivatives",
    "control_period_derivatives",
    "rkmk4_step_derivatives",
    "METHODS",
    "JointMotion",
    "MotionError",
    "QuinticWaypoints",
    "SampledJointMotion",
    "SimulationInterrupted",
    "Trajectory",
    "TrajectoryFileError",
    "euler_zyx",
    "model_for_trajectory",
    "quaternion_to_rotation",
    "replay_sensitivities",
    "replay_sensitivities_reference",
    "rollout",
    "simulate",
    "tilt_angle",
]
