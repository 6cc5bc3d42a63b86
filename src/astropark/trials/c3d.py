"""Trials from C3D motion-capture files (ezc3d): a torso marker and the hands' contact force.

The force comes either from one analog channel that already holds the normal force, or from
the file's force platforms (the ``FORCE_PLATFORM`` parameters: corners, origin, channels, and
the calibration matrix of type-4 platforms), through ezc3d's force-platform extraction, which
returns each platform's force in the lab frame. The hands' normal force is the sum of the
selected platforms' forces projected on the wall-normal lab axis; its sign is taken so that the
push on the wall is positive (the platforms report the force on them or its reaction depending
on the lab; the projection's largest value decides).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ParameterError, TrialFormatError, require_positive
from .trial import Trial

_AXES = {"x": 0, "y": 1, "z": 2}
_LENGTH_UNITS_M = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_FORCE_UNITS_N = {"N": 1.0, "kN": 1e3}


def _platform_force(c3d: dict, platforms: tuple[int, ...], ax: int, source: str) -> tuple[np.ndarray, str]:
    """Summed force of ``platforms`` (1-based) along lab axis ``ax``, N, and the unit it was in."""
    found = c3d["data"].get("platform", [])
    if not found:
        raise TrialFormatError(
            f"{source}: no force platforms (FORCE_PLATFORM:USED is 0 or missing); "
            "use --force-channel for an analog channel"
        )
    total = None
    units = set()
    for k in platforms:
        if not 1 <= k <= len(found):
            raise ParameterError(f"--force-platform {k}: the file has platforms 1..{len(found)}")
        p = found[k - 1]
        unit = str(p.get("unit_force", "N")).strip()
        if unit not in _FORCE_UNITS_N:
            raise TrialFormatError(
                f"{source}: platform {k} force unit {unit!r} is not one of {', '.join(_FORCE_UNITS_N)}"
            )
        units.add(unit)
        f = np.asarray(p["force"], dtype=float)[ax] * _FORCE_UNITS_N[unit]
        total = f if total is None else total + f
    assert total is not None
    return total, "/".join(sorted(units))


def _marker_position(
    c3d: dict, marker: str, sign: float, ax: str, position_units: str | None, source: str
) -> tuple[np.ndarray, float]:
    """The marker's signed coordinate along lab axis ``ax``, m, and the point rate, Hz."""
    params = c3d["parameters"]
    point_labels = [s.strip() for s in params["POINT"]["LABELS"]["value"]]
    if marker not in point_labels:
        raise TrialFormatError(f"{source}: no marker {marker!r}; markers are {', '.join(point_labels) or 'none'}")
    units = position_units
    if units is None:
        raw = params["POINT"].get("UNITS", {}).get("value", ["m"])
        units = str(raw[0]).strip() if len(raw) else ""
        if units == "":
            raise TrialFormatError(f"{source}: POINT:UNITS is empty; pass --position-units mm|cm|m")
    if units not in _LENGTH_UNITS_M:
        raise ParameterError(f"position units must be one of {', '.join(_LENGTH_UNITS_M)}, got {units!r}")
    pts = np.asarray(c3d["data"]["points"])
    pos = sign * pts[_AXES[ax], point_labels.index(marker), :] * _LENGTH_UNITS_M[units]
    return pos, float(c3d["header"]["points"]["frame_rate"])


def _analog_channel(c3d: dict, channel: str, source: str) -> np.ndarray:
    """One analog channel's samples, in its own units."""
    params = c3d["parameters"]
    labels = [s.strip() for s in params["ANALOG"]["LABELS"]["value"]] if "ANALOG" in params else []
    if channel not in labels:
        raise TrialFormatError(f"{source}: no analog channel {channel!r}; channels are {', '.join(labels) or 'none'}")
    return np.asarray(c3d["data"]["analogs"])[0, labels.index(channel), :]


def read_trial_c3d(
    path: str | Path,
    *,
    marker: str,
    mass_kg: float,
    axis: str = "x",
    force_channel: str | None = None,
    force_platforms: tuple[int, ...] | None = None,
    force_scale_n: float = 1.0,
    position_units: str | None = None,
) -> Trial:
    """Read a trial from a C3D motion-capture file with ezc3d.

    Args:
        path: the ``.c3d`` file.
        marker: label of the torso marker; its coordinate along ``axis`` is the displacement.
        mass_kg: total moving mass, kg.
        axis: wall-normal axis of the lab frame, optionally signed (``-y``) so that the motion
            toward the wall is positive.
        force_channel: label of an analog channel holding the normal force (times
            ``force_scale_n`` N per unit); or
        force_platforms: 1-based force platforms whose summed force along ``axis`` is the
            normal force (``force_scale_n`` multiplies it too).
        force_scale_n: newtons per unit of the force source.
        position_units: marker units (``mm``, ``cm``, ``m``); default: the file's POINT:UNITS.

    Marker data are linearly resampled onto the analog clock.
    """
    import ezc3d

    p = Path(path)
    source = p.name
    require_positive("mass_kg", mass_kg)
    require_positive("force_scale_n", force_scale_n)
    if (force_channel is None) == (force_platforms is None):
        raise ParameterError("give the force as an analog channel or as force platforms, one of the two")
    sign = -1.0 if axis.startswith("-") else 1.0
    ax = axis.lstrip("+-").lower()
    if ax not in _AXES:
        raise ParameterError(f"axis must be one of x, y, z (optionally signed), got {axis!r}")
    if not p.is_file():
        raise TrialFormatError(f"trial file not found: {p}")
    try:
        c3d = ezc3d.c3d(str(p), extract_forceplat_data=force_platforms is not None)
    except Exception as exc:  # ezc3d raises plain RuntimeError/ValueError on malformed files
        raise TrialFormatError(f"{source}: not a readable C3D file ({' '.join(str(exc).split())})") from None
    pos, point_rate = _marker_position(c3d, marker, sign, ax, position_units, source)
    analog_rate = float(c3d["header"]["analogs"]["frame_rate"])
    meta = {"format": "c3d", "marker": marker, "axis": axis}
    if force_channel is not None:
        force = _analog_channel(c3d, force_channel, source) * force_scale_n
        meta["force_channel"] = force_channel
    else:
        along, unit = _platform_force(c3d, tuple(force_platforms or ()), _AXES[ax], source)
        peak = along[int(np.argmax(np.abs(along)))] if along.size else 1.0
        force = np.sign(peak or 1.0) * along * force_scale_n
        meta |= {
            "force_platforms": ",".join(str(k) for k in force_platforms or ()),
            "force_unit": unit,
            "force_sign": "+" if peak >= 0 else "-",
        }
    t_points = np.arange(pos.size) / point_rate
    t_analog = np.arange(force.size) / analog_rate
    keep = t_analog <= t_points[-1]
    if np.any(~np.isfinite(pos)):
        raise TrialFormatError(f"{source}: marker {marker!r} has gaps (NaN frames); fill them before reading")
    return Trial(
        time_s=t_analog[keep],
        force_n=force[keep],
        position_m=np.interp(t_analog[keep], t_points, pos),
        mass_kg=float(mass_kg),
        metadata=meta,
        source=source,
    )
