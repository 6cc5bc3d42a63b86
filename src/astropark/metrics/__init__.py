"""Judging a parking: the score Gamma (eqs. 24-28), typed failures, the run summary and the
quality bar.

May import: :mod:`astropark.trials`, :mod:`astropark.errors`, :mod:`astropark.constants`, NumPy.
"""

from .failure import Failure, FailureKind
from .quality import Check, passed, quality_checks
from .score import ParkingScore, score, score_features
from .summary import RunSummary

__all__ = [
    "Check",
    "Failure",
    "FailureKind",
    "ParkingScore",
    "RunSummary",
    "passed",
    "quality_checks",
    "score",
    "score_features",
]
