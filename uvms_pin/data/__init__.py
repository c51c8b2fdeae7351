"""Recorded trials: read logs into time-aligned arrays (built-in formats, TOML mappings)."""

from uvms_pin.data.mapping import (
    FORMATS,
    HINSDALE_2023,
    LogMapping,
    StreamMapping,
    TrialDataError,
    get_mapping,
    load_mapping,
)
from uvms_pin.data.trial import Trial, read_trial, roll_pitch_deg, trial_name

__all__ = [
    "FORMATS",
    "HINSDALE_2023",
    "LogMapping",
    "StreamMapping",
    "Trial",
    "TrialDataError",
    "get_mapping",
    "load_mapping",
    "read_trial",
    "roll_pitch_deg",
    "trial_name",
]
