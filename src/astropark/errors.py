"""The package's small exception hierarchy.

Every error the package raises on purpose derives from :class:`AstroparkError`, so a caller
(and the CLI) can tell "bad input or impossible request" from a bug. The concrete classes also
derive from the matching built-in (``ValueError``) where that is what they are.
"""

from __future__ import annotations


class AstroparkError(Exception):
    """Base class for all errors raised deliberately by astropark."""


class ParameterError(AstroparkError, ValueError):
    """A parameter is impossible (negative mass, non-positive step, unknown option, ...).

    The message names the parameter and the offending value.
    """


class UnstableStepError(ParameterError):
    """A physics step beyond the stability limit of the explicit contact law; the message gives
    the step to use."""


class TrialFormatError(AstroparkError, ValueError):
    """A trial file is malformed: missing column, non-numeric value, non-increasing time, ..."""


class FeatureError(AstroparkError, ValueError):
    """A feature cannot be extracted from a signal (no contact found, no force peak, ...)."""


class FitError(AstroparkError, RuntimeError):
    """Identification of the expected model failed."""


class PhysicsError(AstroparkError, RuntimeError):
    """A simulation diverged: non-finite state, solver warning, or time not advancing."""


def show(value: object) -> str:
    """A value as an error message shows it: numbers to 6 significant digits (numpy scalars too),
    anything else as its repr."""
    import numbers

    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return f"{float(value):.6g}"
    return repr(value)


def require_positive(name: str, value: float) -> None:
    """Raise :class:`ParameterError` unless ``value`` is a finite number > 0."""
    import math

    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value) or value <= 0:
        raise ParameterError(f"{name} must be a finite number > 0, got {show(value)}")


def require_non_negative(name: str, value: float) -> None:
    """Raise :class:`ParameterError` unless ``value`` is a finite number >= 0."""
    import math

    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value) or value < 0:
        raise ParameterError(f"{name} must be a finite number >= 0, got {show(value)}")


def require_whole_multiple(name: str, period: float, step: float, step_name: str = "the physics step") -> int:
    """The whole number of ``step`` in ``period``; :class:`ParameterError` if it is not whole."""
    ratio = period / step
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-6 * ratio:
        raise ParameterError(f"{name}={show(period)} s is not a whole multiple of {step_name} {show(step)} s")
    return int(n)


def checked_replace(obj, label: str, **changes):
    """``dataclasses.replace`` that names unknown fields in a :class:`ParameterError` (the
    dataclass's own ``__post_init__`` validates the new values)."""
    import dataclasses

    unknown = set(changes) - {f.name for f in dataclasses.fields(obj)}
    if unknown:
        raise ParameterError(f"unknown {label} parameter(s): {', '.join(sorted(unknown))}")
    return dataclasses.replace(obj, **changes)
