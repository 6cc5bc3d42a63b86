"""The expected model: the paper's two-phase variable spring-damper, its identification from a
human trial, its scaling to other masses and speeds, and which model a run gets (provenance).

May import: :mod:`astropark.trials`, :mod:`astropark.metrics`, :mod:`astropark.config`,
:mod:`astropark.errors`, :mod:`astropark.constants`, NumPy, SciPy.
"""

from .identification import FitResult, fit_expected_model
from .model import ExpectedModelParams, model_features, model_state, simulate
from .provenance import expected_model_for, fitted_model, load_human
from .scaling import limit_travel, scale_paper, scale_travel_limited, travel_m

__all__ = [
    "ExpectedModelParams",
    "FitResult",
    "expected_model_for",
    "fit_expected_model",
    "fitted_model",
    "limit_travel",
    "load_human",
    "model_features",
    "model_state",
    "scale_paper",
    "scale_travel_limited",
    "simulate",
    "travel_m",
]
