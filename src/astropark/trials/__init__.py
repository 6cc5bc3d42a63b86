"""Human parking trials: reading (CSV, C3D), cleaning, the common record, features, and the
synthetic reference human.

May import: :mod:`astropark.errors`, :mod:`astropark.constants`, NumPy, SciPy, pandas, ezc3d.
"""

from .c3d import read_trial_c3d
from .features import Features, StopThresholds, extract_features
from .preprocess import PreparedTrial, PreprocessOptions, prepare_trial
from .record import ParkingRecord
from .reference import reference_trial
from .trial import Trial, read_trial, read_trial_csv, write_trial_csv

__all__ = [
    "Features",
    "ParkingRecord",
    "PreparedTrial",
    "PreprocessOptions",
    "StopThresholds",
    "Trial",
    "extract_features",
    "prepare_trial",
    "read_trial",
    "read_trial_c3d",
    "read_trial_csv",
    "reference_trial",
    "write_trial_csv",
]
