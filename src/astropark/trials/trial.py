"""Human parking trials: the raw record as measured, and its readers (CSV and C3D).

A :class:`Trial` is what the instruments gave, on their own clock, before contact detection
and filtering (those live in :mod:`astropark.preprocess`).

CSV format (see README): a header row with ``time_s``, ``force_n``, ``position_m`` and
optionally ``velocity_m_s``; lines starting with ``#`` are comments, and ``# key: value``
comment lines carry metadata: ``mass_kg``, and optionally ``position_units`` (m, cm, mm) and
``force_units`` (N, kN) when the columns are not in SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ParameterError, TrialFormatError, require_positive, show

REQUIRED_COLUMNS = ("time_s", "force_n", "position_m")
OPTIONAL_COLUMNS = ("velocity_m_s",)
#: Fewest samples a trial may have (0.5 s at the minimum rate of 100 Hz).
MIN_SAMPLES = 50
#: Lowest accepted sampling rate, Hz.
MIN_RATE_HZ = 100.0


@dataclass(frozen=True, eq=False)
class Trial:
    """A measured parking trial, on the instrument clock.

    Attributes:
        time_s: strictly increasing sample times, s (any origin).
        force_n: total normal contact force on both hands, N.
        position_m: torso displacement along the wall normal (toward the wall positive), m.
        mass_kg: total moving mass (subject + sled), kg.
        velocity_m_s: measured torso normal velocity, m/s, or ``None``.
        metadata: the ``# key: value`` comment lines of the file.
        source: where the trial came from (file name or "reference").
    """

    time_s: np.ndarray
    force_n: np.ndarray
    position_m: np.ndarray
    mass_kg: float
    velocity_m_s: np.ndarray | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    source: str = "trial"

    def __post_init__(self) -> None:
        require_positive("mass_kg", self.mass_kg)
        cols = {"time_s": self.time_s, "force_n": self.force_n, "position_m": self.position_m}
        if self.velocity_m_s is not None:
            cols["velocity_m_s"] = self.velocity_m_s
        n = None
        for name, values in cols.items():
            arr = np.array(values, dtype=float)  # a copy: the caller's array stays writable
            if arr.ndim != 1:
                raise TrialFormatError(f"{self.source}: column {name} must be 1-D")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise TrialFormatError(
                    f"{self.source}: column {name} has a missing or non-finite value at sample {bad[0]}"
                )
            if n is None:
                n = arr.size
            elif arr.size != n:
                raise TrialFormatError(f"{self.source}: column {name} has {arr.size} samples, time_s has {n}")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        assert n is not None
        if n < MIN_SAMPLES:
            raise TrialFormatError(f"{self.source}: too few samples ({n}); at least {MIN_SAMPLES} are needed")
        dt = np.diff(self.time_s)
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            raise TrialFormatError(
                f"{self.source}: time_s is not strictly increasing at sample {bad[0] + 1} "
                f"({show(self.time_s[bad[0]])} then {show(self.time_s[bad[0] + 1])})"
            )
        rate = 1.0 / float(np.median(dt))
        if rate < MIN_RATE_HZ * 0.999:
            raise TrialFormatError(f"{self.source}: sampling rate {rate:.1f} Hz is below {MIN_RATE_HZ:.0f} Hz")

    @property
    def rate_hz(self) -> float:
        """Median sampling rate, Hz."""
        return 1.0 / float(np.median(np.diff(self.time_s)))

    def to_dataframe(self) -> pd.DataFrame:
        """The columns of the trial file."""
        d = {"time_s": self.time_s, "force_n": self.force_n, "position_m": self.position_m}
        if self.velocity_m_s is not None:
            d["velocity_m_s"] = self.velocity_m_s
        return pd.DataFrame(d)


def _parse_metadata(lines: list[str]) -> dict[str, str]:
    meta: dict[str, str] = {}
    for line in lines:
        body = line.lstrip("#").strip()
        if ":" in body:
            key, value = body.split(":", 1)
            key = key.strip()
            if key and " " not in key:
                meta[key] = value.strip()
    return meta


def _resolve_mass(meta: dict[str, str], mass_kg: float | None, source: str) -> float:
    if mass_kg is not None:
        require_positive("mass_kg", mass_kg)
        return float(mass_kg)
    if "mass_kg" not in meta:
        raise TrialFormatError(f"{source}: no mass given: add a '# mass_kg: ...' line or pass --mass-kg")
    try:
        m = float(meta["mass_kg"])
    except ValueError:
        raise TrialFormatError(f"{source}: metadata mass_kg is not a number: {meta['mass_kg']!r}") from None
    if not math.isfinite(m) or m <= 0:
        raise ParameterError(f"mass_kg must be a finite number > 0, got {m!r} (from {source})")
    return m


#: Length and force units a trial file may be in, to SI.
LENGTH_UNITS_M = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
FORCE_UNITS_N = {"N": 1.0, "kN": 1e3}


def _unit(meta: dict[str, str], key: str, given: str | None, table: dict[str, float], source: str) -> tuple[str, float]:
    """The unit of a column: the option if given, else the ``# key:`` metadata, else SI."""
    unit = given if given is not None else meta.get(key, "m" if table is LENGTH_UNITS_M else "N")
    if unit not in table:
        where = f"--{key.replace('_', '-')}" if given is not None else f"'# {key}:' in {source}"
        raise ParameterError(f"{where} must be one of {', '.join(table)}, got {unit!r}")
    return unit, table[unit]


def read_trial_csv(
    path: str | Path,
    *,
    mass_kg: float | None = None,
    position_units: str | None = None,
    force_units: str | None = None,
) -> Trial:
    """Read a trial CSV file (format in the module docstring); values are converted to SI.

    Args:
        path: the file.
        mass_kg: total moving mass, kg; overrides the file's ``# mass_kg:`` metadata.
        position_units: ``mm``, ``cm`` or ``m`` for ``position_m`` (and ``velocity_m_s`` per
            second); overrides ``# position_units:``; default m.
        force_units: ``N`` or ``kN`` for ``force_n``; overrides ``# force_units:``; default N.

    Raises:
        TrialFormatError: the file is missing, malformed or incomplete; the message names the
            column, line or value at fault.
        ParameterError: the mass is not positive.
    """
    p = Path(path)
    source = p.name
    try:
        text = p.read_text(encoding="utf-8-sig")  # a byte-order mark (Excel's UTF-8 export) is skipped
    except FileNotFoundError:
        raise TrialFormatError(f"trial file not found: {p}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TrialFormatError(f"cannot read trial file {p}: {exc}") from None
    lines = text.splitlines()
    comments = [ln for ln in lines if ln.lstrip().startswith("#")]
    body = [(i + 1, ln) for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not body:
        raise TrialFormatError(f"{source}: no header row and no data")
    header_line, header = body[0]
    names = [h.strip() for h in header.split(",")]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise TrialFormatError(f"{source}: duplicate column(s) {', '.join(dupes)} in the header (line {header_line})")
    missing = [c for c in REQUIRED_COLUMNS if c not in names]
    if missing:
        hint = ""
        for sep, what in ((";", "semicolons"), ("\t", "tabs"), ("|", "bars")):
            if len(names) == 1 and sep in header:
                hint = f"; the header is split by {what}, but trial files are comma-separated"
        raise TrialFormatError(
            f"{source}: missing required column(s) {', '.join(missing)}; header has {', '.join(names)}{hint}"
        )
    data: dict[str, list[float]] = {n: [] for n in names}
    for line_no, ln in body[1:]:
        cells = [c.strip() for c in ln.split(",")]
        if len(cells) != len(names):
            raise TrialFormatError(f"{source}: line {line_no} has {len(cells)} fields, the header has {len(names)}")
        for name, cell in zip(names, cells, strict=False):
            if name not in REQUIRED_COLUMNS and name not in OPTIONAL_COLUMNS:
                continue
            try:
                value = float(cell)
            except ValueError:
                raise TrialFormatError(f"{source}: line {line_no}, column {name}: not a number: {cell!r}") from None
            if not math.isfinite(value):
                raise TrialFormatError(f"{source}: line {line_no}, column {name}: value is {cell!r}")
            data[name].append(value)
    meta = _parse_metadata(comments)
    mass = _resolve_mass(meta, mass_kg, source)
    pos_unit, to_m = _unit(meta, "position_units", position_units, LENGTH_UNITS_M, source)
    force_unit, to_n = _unit(meta, "force_units", force_units, FORCE_UNITS_N, source)
    meta.pop("position_units", None)  # the values below are SI from here on
    meta.pop("force_units", None)
    if (pos_unit, force_unit) != ("m", "N"):
        meta["converted_from"] = f"position {pos_unit}, force {force_unit}"
    return Trial(
        time_s=np.array(data["time_s"]),
        force_n=np.array(data["force_n"]) * to_n,
        position_m=np.array(data["position_m"]) * to_m,
        velocity_m_s=np.array(data["velocity_m_s"]) * to_m if "velocity_m_s" in names else None,
        mass_kg=mass,
        metadata=meta,
        source=source,
    )


def write_trial_csv(trial: Trial, path: str | Path, *, comments: list[str] | None = None) -> Path:
    """Write ``trial`` in the CSV trial format, with its mass and metadata as comments."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    meta = dict(trial.metadata)
    meta["mass_kg"] = repr(float(trial.mass_kg))
    head = [f"# {c}" for c in (comments or [])] + [f"# {k}: {v}" for k, v in meta.items()]
    df = trial.to_dataframe()
    with p.open("w", encoding="utf-8", newline="\n") as fh:
        fh.write("\n".join(head) + "\n")
        df.to_csv(fh, index=False, float_format="%.9g", lineterminator="\n")
    return p


def read_trial(
    path: str | Path,
    *,
    mass_kg: float | None = None,
    force_channel: str | None = None,
    marker: str | None = None,
    axis: str = "x",
    force_platforms: tuple[int, ...] | None = None,
    force_scale_n: float = 1.0,
    position_units: str | None = None,
    force_units: str | None = None,
) -> Trial:
    """Read a trial file by its suffix: ``.c3d`` with ezc3d, anything else as CSV.

    For C3D, ``mass_kg``, ``marker`` and one force source (``force_channel`` or
    ``force_platforms``) are required, and the arguments are passed to
    :func:`astropark.trials.c3d.read_trial_c3d`. For CSV, ``mass_kg``, ``position_units`` and
    ``force_units`` apply; the C3D arguments must stay at their defaults.
    """
    p = Path(path)
    if p.suffix.lower() == ".c3d":
        from .c3d import read_trial_c3d

        if mass_kg is None:
            raise ParameterError("a C3D trial needs the moving mass (--mass-kg)")
        if marker is None:
            raise ParameterError("a C3D trial needs the torso marker (--marker)")
        if (force_channel is None) == (force_platforms is None):
            raise ParameterError(
                "a C3D trial needs its force from an analog channel (--force-channel) or from "
                "force platforms (--force-platform), one of the two"
            )
        if force_units is not None:
            raise ParameterError("--force-units applies to CSV trials; for C3D use --force-scale-n")
        return read_trial_c3d(
            p,
            force_channel=force_channel,
            force_platforms=force_platforms,
            marker=marker,
            axis=axis,
            mass_kg=mass_kg,
            force_scale_n=force_scale_n,
            position_units=position_units,
        )
    c3d_only = {"--force-channel": force_channel, "--force-platform": force_platforms, "--marker": marker}
    given = [k for k, v in c3d_only.items() if v is not None] + (["--axis"] if axis != "x" else [])
    given += ["--force-scale-n"] if force_scale_n != 1.0 else []
    if given:
        raise ParameterError(f"{', '.join(given)} apply to C3D trials only ({p.name} is read as CSV)")
    return read_trial_csv(p, mass_kg=mass_kg, position_units=position_units, force_units=force_units)
