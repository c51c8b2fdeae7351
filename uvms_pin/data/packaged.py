"""The sample trial installed with the package (``uvms replay --sample``).

``uvms_pin/data/sample/`` holds a 5.5 s excerpt of Kolano et al.'s Hinsdale 2023 trial
``traj_alt_002-0`` (MIT licence, ``LICENSE`` and ``README.md`` beside the files): the
three CSV streams and the metadata file of the ``hinsdale-2023`` format. It ships in the
wheel as package data, so a non-editable install can replay it.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from uvms_pin.data.mapping import TrialDataError

__all__ = ["SAMPLE_NAME", "SAMPLE_FILES", "SAMPLE_ORIGIN", "sample_trial"]

SAMPLE_NAME = "sample_alt_002-0"
"""The sample trial's name (its files' prefix)."""

SAMPLE_FILES = (f"{SAMPLE_NAME}_joint_states.csv", f"{SAMPLE_NAME}_imu.csv",
                f"{SAMPLE_NAME}_mocap.csv", f"metadata_{SAMPLE_NAME}.yml", "LICENSE",
                "README.md")
"""The files of ``uvms_pin/data/sample/``."""

SAMPLE_ORIGIN = (
    "Kolano et al.'s Hinsdale 2023 pool trial traj_alt_002-0 (BlueROV2 Heavy + Alpha 5 "
    "arm), t = 2.0-7.5 s, MIT licence, from github.com/hkolano/UVMS-SysID-with-EAs "
    "(data/hinsdale-data-2023, commit 18d9b2f); installed with the package in "
    "uvms_pin/data/sample/")
"""What the sample is and where it came from, as ``uvms replay --sample`` says it."""


def sample_trial() -> Path:
    """The path prefix of the sample trial (``.../uvms_pin/data/sample/sample_alt_002-0``).

    Raises:
        TrialDataError: when the installed package lacks the sample's files (a broken
            install), naming the first one missing.
    """
    folder = resources.files("uvms_pin.data") / "sample"
    for name in SAMPLE_FILES:
        if not (folder / name).is_file():
            raise TrialDataError(f"the sample trial's file {name} is not installed (in "
                                 f"{folder}); reinstall uvms-pin")
    if not isinstance(folder, Path):  # a zipped install: no file system path to read
        raise TrialDataError(f"the sample trial is installed in {folder}, not in a folder "
                             "on disk; install uvms-pin unzipped to replay it")
    return folder / SAMPLE_NAME
