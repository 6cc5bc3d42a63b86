"""astropark: humanoid parking of a robot astronaut.

Implements "Stable Parking Control of a Robot Astronaut in a Space Station Based on Human
Dynamics": human trials, the two-phase spring-damper expected model, the parking score, and
(next) the MuJoCo robot and its controller. SI units throughout.
"""

from __future__ import annotations

import os as _os

# Offscreen rendering only (no windows): MuJoCo picks its GL back end when it is imported, so
# the default is set here, before anything imports mujoco. EGL works on CPU-only machines with
# Mesa (llvmpipe); set MUJOCO_GL=osmesa to use OSMesa instead.
_os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"

from .errors import (  # noqa: E402
    AstroparkError,
    FeatureError,
    FitError,
    ParameterError,
    PhysicsError,
    TrialFormatError,
)
from .expected_model import ExpectedModelParams, model_features, simulate  # noqa: E402
from .features import Features, StopThresholds, extract_features  # noqa: E402
from .identification import FitResult, fit_expected_model  # noqa: E402
from .preprocess import PreparedTrial, PreprocessOptions, prepare_trial  # noqa: E402
from .record import ParkingRecord  # noqa: E402
from .reference import reference_trial  # noqa: E402
from .scaling import SCALINGS, scale, scale_paper  # noqa: E402
from .score import ParkingScore, score, score_features  # noqa: E402
from .trial import Trial, read_trial, read_trial_c3d, read_trial_csv, write_trial_csv  # noqa: E402

__all__ = [
    "AstroparkError", "ExpectedModelParams", "FeatureError", "Features", "FitError", "FitResult",
    "ParameterError", "ParkingRecord", "ParkingScore", "PhysicsError", "PreparedTrial", "PreprocessOptions",
    "SCALINGS", "StopThresholds", "Trial", "TrialFormatError", "extract_features", "fit_expected_model",
    "model_features", "prepare_trial", "read_trial", "read_trial_c3d", "read_trial_csv", "reference_trial",
    "scale", "scale_paper", "score", "score_features", "simulate", "write_trial_csv",
]
