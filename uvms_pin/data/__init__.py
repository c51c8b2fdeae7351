"""Recorded trials: read logs into time-aligned arrays (built-in formats, TOML mappings)."""

from uvms_pin.data.mapping import (
    FORMATS,
    HINSDALE_2023,
    LogMapping,
    StreamMapping,
    TrialDataError,
    TrialDataWarning,
    get_mapping,
    load_mapping,
)
from uvms_pin.data.packaged import SAMPLE_NAME, sample_trial
from uvms_pin.data.trial import Trial, read_trial, roll_pitch_deg, trial_name

__all__ = [
    "FORMATS",
    "HINSDALE_2023",
    "LogMapping",
    "SAMPLE_NAME",
    "StreamMapping",
    "Trial",
    "TrialDataError",
    "TrialDataWarning",
    "get_mapping",
    "load_mapping",
    "read_trial",
    "roll_pitch_deg",
    "sample_trial",
    "trial_name",
]
