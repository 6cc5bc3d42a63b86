"""Experiments: one parking end to end, the paper's studies, and parameter sweeps.

May import: every stage below it (:mod:`astropark.config`, :mod:`astropark.trials`,
:mod:`astropark.metrics`, :mod:`astropark.expected`, :mod:`astropark.control`,
:mod:`astropark.simulation`), joblib, Dask and Ray (the last two only when asked for).
"""

from .parking import ParkingResult, run_parking
from .studies import Case, Study, StudyFormatError, builtin_studies, load_study, resolve_studies, run_case, run_studies
from .sweep import execute_run, outcome, run_sweep, summarize
from .sweep_spec import SweepSpec, SweepSpecError, load_spec
from .sweep_store import read_results, stored_keys

__all__ = [
    "Case",
    "ParkingResult",
    "Study",
    "StudyFormatError",
    "SweepSpec",
    "SweepSpecError",
    "builtin_studies",
    "execute_run",
    "load_spec",
    "load_study",
    "outcome",
    "read_results",
    "resolve_studies",
    "run_case",
    "run_parking",
    "run_studies",
    "run_sweep",
    "stored_keys",
    "summarize",
]
