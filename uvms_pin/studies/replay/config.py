"""A replay's assumptions: :class:`ReplayConfig` (model, locks, format, window, clock, step)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from uvms_pin.errors import UVMSError
from uvms_pin.studies.locks import locked_joint_names

__all__ = ["PUBLISHED_PITCH_RMSE_DEG", "ReplayError", "ReplayConfig"]


PUBLISHED_PITCH_RMSE_DEG = 2.44
"""Kolano et al.'s own simulations of the 13 ``traj_alt_*`` trials
(``data/sim_trajs/``): mean pitch RMSE against the IMU over the IMU span [deg]."""


class ReplayError(UVMSError, ValueError):
    """A replay cannot run (bad option, model without a joint map...)."""


@dataclass(frozen=True)
class ReplayConfig:
    """Every option of a replay (SI units; the defaults are the documented ones).

    Attributes:
        model: Bundled model name or URDF path (default ``bluerov2_heavy_alpha5``).
        mapping: Trial format name (``hinsdale-2023``) or TOML mapping file.
        window: (start, end) of the comparison [s] on the trial clock, or None for
            the start of the simulation to the end of the joint data.
        time_shift: Delay of the IMU/mocap clock behind the joint clock [s], or
            ``"auto"``: the shift in [-1, 1] s that minimizes the pitch RMSE; None
            (default, no ``--time-shift``): the model's ``<measurement><clock_shift>``,
            else 0 (:func:`uvms_pin.studies.replay.setup.replay_setup`).
        cutoff_hz: Smoothing cutoff of the measured joint positions [Hz].
        rest_window: Duration averaged for the initial attitude [s].
        dt: RK4 step [s].
        output_dt: Sampling interval of the simulation [s].
        package_paths: ``(NAME, DIR)`` pairs of the model's ``package://`` meshes and
            ``$(find NAME)`` (``--package-path``).
        xacro_args: ``(name, value)`` arguments of a ``.xacro`` model (``--arg``).
        trust_xacro: Evaluate a ``.xacro`` model's expressions with Python
            (``--trust-xacro``; default: the safe evaluator).
        locked_joints: Joints to lock (``--lock``), held at 0 clipped into their limits
            whatever the trial's joint columns say, besides the file's own locks; None
            (default) for the default locks (:func:`uvms_pin.readers.resolve_locked_joints`).
    """

    model: str = "bluerov2_heavy_alpha5"
    mapping: str = "hinsdale-2023"
    window: tuple[float, float] | None = None
    time_shift: float | str | None = None
    cutoff_hz: float = 2.0
    rest_window: float = 0.5
    dt: float = 0.01
    output_dt: float = 0.05
    package_paths: tuple[tuple[str, str], ...] = ()
    xacro_args: tuple[tuple[str, str], ...] = ()
    trust_xacro: bool = False
    locked_joints: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        for name in ("package_paths", "xacro_args"):  # lists when read back from JSON
            object.__setattr__(self, name, tuple((str(k), str(v))
                                                 for k, v in getattr(self, name)))
        object.__setattr__(self, "locked_joints",
                           locked_joint_names(self.locked_joints, ReplayError))
        if self.window is not None:
            lo, hi = (float(x) for x in self.window)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ReplayError(f"--window needs START < END, got {self.window!r}")
            object.__setattr__(self, "window", (lo, hi))
        if isinstance(self.time_shift, str):
            if self.time_shift != "auto":
                try:
                    object.__setattr__(self, "time_shift", float(self.time_shift))
                except ValueError:
                    raise ReplayError("--time-shift must be 'auto' or a number of seconds, "
                                      f"got {self.time_shift!r}") from None
        if (self.time_shift is not None and not isinstance(self.time_shift, str)
                and not math.isfinite(self.time_shift)):
            raise ReplayError(f"--time-shift must be finite, got {self.time_shift!r}")
        for name in ("cutoff_hz", "rest_window", "dt", "output_dt"):
            x = float(getattr(self, name))
            if not (math.isfinite(x) and x > 0.0):
                raise ReplayError(f"{name} must be finite and > 0, got {x!r}")
