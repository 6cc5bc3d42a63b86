"""astropark: humanoid parking of a robot astronaut.

Implements "Stable Parking Control of a Robot Astronaut in a Space Station Based on Human
Dynamics": human trials, the two-phase spring-damper expected model, the MuJoCo robot with the
paper's contact law, the humanoid controller, the parking score, the paper's studies and
parameter sweeps. SI units throughout.

The package follows the data flow, one subpackage per stage:

- :mod:`astropark.config`: the run configuration tree (:class:`ParkingConfig`).
- :mod:`astropark.trials`: human trials, cleaning, features, the synthetic reference human.
- :mod:`astropark.metrics`: the score Gamma, typed failures, the run summary, the quality bar.
- :mod:`astropark.expected`: the expected model, its fit, scaling and provenance.
- :mod:`astropark.control`: the controller (no MuJoCo).
- :mod:`astropark.simulation`: the MuJoCo robot, contact law and loop.
- :mod:`astropark.experiments`: one parking, the studies, sweeps.
- :mod:`astropark.reporting`: figures, the HTML report, animations.
- :mod:`astropark.cli`: the ``astropark`` command.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError as _NotInstalled
from importlib.metadata import version as _version

try:  # one source of the version: the installed package's metadata (pyproject.toml)
    __version__ = _version("astropark")
except _NotInstalled:  # a source tree on sys.path, not installed
    __version__ = "0+unknown"

from .config import ContactParams, ParkingConfig  # noqa: E402
from .errors import (  # noqa: E402
    AstroparkError,
    FeatureError,
    FitError,
    ParameterError,
    PhysicsError,
    TrialFormatError,
)
from .expected import ExpectedModelParams, FitResult, fit_expected_model, model_features, scale_paper, simulate  # noqa: E402
from .metrics import Failure, FailureKind, ParkingScore, RunSummary, quality_checks, score, score_features  # noqa: E402
from .trials import (  # noqa: E402
    Features,
    ParkingRecord,
    PreparedTrial,
    PreprocessOptions,
    StopThresholds,
    Trial,
    extract_features,
    prepare_trial,
    read_trial,
    read_trial_c3d,
    read_trial_csv,
    reference_trial,
    write_trial_csv,
)

#: Names that need MuJoCo, loaded on first use so that ``import astropark`` (and commands that do
#: not simulate, such as ``astropark --help`` or ``fit``) work without it.
_LAZY = {
    "ParkingResult": "experiments",
    "Study": "experiments",
    "SweepSpec": "experiments",
    "builtin_studies": "experiments",
    "load_spec": "experiments",
    "load_study": "experiments",
    "read_results": "experiments",
    "run_parking": "experiments",
    "run_studies": "experiments",
    "run_sweep": "experiments",
    "summarize": "experiments",
    "friction_coefficient": "simulation.contact",
}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "AstroparkError",
    "ContactParams",
    "ExpectedModelParams",
    "Failure",
    "FailureKind",
    "FeatureError",
    "Features",
    "FitError",
    "FitResult",
    "ParameterError",
    "ParkingConfig",
    "ParkingRecord",
    "ParkingResult",
    "ParkingScore",
    "PhysicsError",
    "PreparedTrial",
    "PreprocessOptions",
    "RunSummary",
    "StopThresholds",
    "Study",
    "SweepSpec",
    "Trial",
    "TrialFormatError",
    "builtin_studies",
    "extract_features",
    "fit_expected_model",
    "friction_coefficient",
    "load_spec",
    "load_study",
    "model_features",
    "prepare_trial",
    "quality_checks",
    "read_results",
    "read_trial",
    "read_trial_c3d",
    "read_trial_csv",
    "reference_trial",
    "run_parking",
    "run_studies",
    "run_sweep",
    "scale_paper",
    "score",
    "score_features",
    "simulate",
    "summarize",
    "write_trial_csv",
]

del annotations  # the __future__ import, not part of the API
