"""Replay recorded pool trials on a model, run as ``uvms replay TRIAL...``.

``uvms replay --sample`` replays the sample trial installed with the package
(:func:`uvms_pin.data.sample_trial`); without a trial or ``--sample`` the command says
how to name one.

Per trial (a path prefix, e.g. ``tests/data/hinsdale/traj_alt_002-0``): read the
logs (:func:`uvms_pin.data.read_trial`), start the vehicle at rest at the measured
attitude (IMU quaternion averaged over ``rest_window`` seconds from the start, turned by
the IMU's mounting when the model's ``<measurement>`` gives one:
:func:`~uvms_pin.studies.replay.setup.replay_setup`), make
the joints follow the measured positions (:class:`uvms_pin.sim.SampledJointMotion`,
partial dynamics), let the vehicle float (no thrust) and compare the simulated roll
and pitch with the IMU (and the mocap where present) over the window: from the start
of the simulation to the end of the joint data, unless ``--window`` says otherwise.

Output in ``--out DIR``: per trial ``<trial>.png`` (measured vs simulated roll and
pitch, and the joint angles) and ``<trial>.csv``; ``summary.json`` (per trial under
``trials``: ``pitch_rmse_deg``, ``roll_rmse_deg`` against the IMU, the same against
the mocap, the window, the time shift and where it came from (``time_shift_source``),
the IMU's mounting (``imu_link``, ``imu_rotation_B``), the resting attitude against the model's
equilibrium; and the means); ``report.md`` built from ``summary.json``. Trials run in
parallel (processes, or ``--dask``), each saved as it finishes in ``DIR/cases``; an
interrupted run resumes. The physics is the library's; this package sets up cases
(:mod:`~uvms_pin.studies.replay.config`), runs them through
:func:`uvms_pin.sweep.run_sweep` (:mod:`~uvms_pin.studies.replay.trial`) and writes files
(:mod:`~uvms_pin.studies.replay.report`); :mod:`uvms_pin.cli.replay` parses the options.
"""

from uvms_pin.studies.replay import trial
from uvms_pin.studies.replay.config import PUBLISHED_PITCH_RMSE_DEG, ReplayConfig, ReplayError
from uvms_pin.studies.replay.report import write_report, write_summary
from uvms_pin.studies.replay.setup import ReplaySetup, imu_roll_pitch_deg, replay_setup
from uvms_pin.studies.replay.trial import (
    attitude_errors,
    load_model,
    run_case,
    run_replay,
    simulate_trial,
)

__all__ = ["PUBLISHED_PITCH_RMSE_DEG", "ReplayConfig", "ReplayError", "ReplaySetup",
           "attitude_errors", "imu_roll_pitch_deg", "load_model", "replay_setup", "run_case",
           "run_replay", "simulate_trial", "trial", "write_report", "write_summary"]
