"""Trial files: CSV round trip, every kind of bad input, and a C3D fixture written with ezc3d."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from astropark.errors import ParameterError, TrialFormatError
from astropark.trials.c3d import read_trial_c3d
from astropark.trials.preprocess import prepare_trial
from astropark.trials.reference import generate_trial
from astropark.trials.trial import Trial, read_trial, read_trial_csv, write_trial_csv


def _write(tmp_path: Path, text: str, name: str = "t.csv") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _good_rows(n: int = 200) -> list[str]:
    t = np.arange(n) * 1e-3
    return [f"{ti:.4f},{100 * np.sin(np.pi * ti / t[-1]):.4f},{ti:.5f}" for ti in t]


def test_round_trip(tmp_path):
    trial = generate_trial(seed=1)
    p = write_trial_csv(trial, tmp_path / "trial.csv", comments=["hello"])
    back = read_trial_csv(p)
    assert back.mass_kg == trial.mass_kg
    assert back.metadata["seed"] == "1"
    np.testing.assert_allclose(back.force_n, trial.force_n, rtol=1e-8)


def test_mass_override(tmp_path):
    p = _write(tmp_path, "# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(_good_rows()))
    assert read_trial_csv(p).mass_kg == 80.0
    assert read_trial_csv(p, mass_kg=65.5).mass_kg == 65.5


BAD = {
    "missing column": (
        "# mass_kg: 80\ntime_s,force_n\n" + "\n".join(r.rsplit(",", 1)[0] for r in _good_rows()),
        "missing required column.*position_m",
    ),
    "duplicate column": (
        "# mass_kg: 80\ntime_s,force_n,position_m,force_n\n" + "\n".join(r + ",1" for r in _good_rows()),
        "duplicate column",
    ),
    "text in column": (
        "# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(_good_rows()) + "\n0.3,abc,0.1",
        "line 203, column force_n: not a number",
    ),
    "nan in column": (
        "# mass_kg: 80\ntime_s,force_n,position_m\n0.0,nan,0\n" + "\n".join(_good_rows()[1:]),
        "column force_n: value is 'nan'",
    ),
    "non-increasing time": (
        "# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(_good_rows()) + "\n0.1,1,1",
        "not strictly increasing",
    ),
    "too few samples": ("# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(_good_rows(10)), "too few samples"),
    "no mass": ("time_s,force_n,position_m\n" + "\n".join(_good_rows()), "no mass given"),
    "ragged line": ("# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(_good_rows()) + "\n1,2", "has 2 fields"),
    "empty": ("# only comments\n", "no header row"),
    "semicolons": (
        "# mass_kg: 80\ntime_s;force_n;position_m\n" + "\n".join(r.replace(",", ";") for r in _good_rows()),
        "split by semicolons, but trial files are comma-separated",
    ),
    "low rate": (
        "# mass_kg: 80\ntime_s,force_n,position_m\n" + "\n".join(f"{i * 0.02},{i},{i}" for i in range(100)),
        "below 100 Hz",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_csv_is_named(tmp_path, case):
    text, match = BAD[case]
    with pytest.raises(TrialFormatError, match=match):
        read_trial_csv(_write(tmp_path, text))


@pytest.mark.parametrize("mass", ["-5", "0"])
def test_non_positive_mass(tmp_path, mass):
    p = _write(tmp_path, f"# mass_kg: {mass}\ntime_s,force_n,position_m\n" + "\n".join(_good_rows()))
    with pytest.raises(ParameterError, match="mass_kg"):
        read_trial_csv(p)
    with pytest.raises(ParameterError, match="mass_kg"):
        read_trial_csv(p, mass_kg=-1.0)


def test_missing_file():
    with pytest.raises(TrialFormatError, match="not found"):
        read_trial("/nonexistent/trial.csv")


def _write_c3d(path: Path, trial, *, point_rate=200.0, analog_rate=1000.0, units="mm"):
    import ezc3d

    c3d = ezc3d.c3d()
    n_an = trial.time_s.size
    ratio = int(analog_rate / point_rate)
    n_pt = n_an // ratio
    t_pt = np.arange(n_pt) / point_rate
    t_an = np.arange(n_pt * ratio) / analog_rate
    x_m = np.interp(t_pt, trial.time_s - trial.time_s[0], trial.position_m)
    pts = np.zeros((4, 2, n_pt))
    pts[1, 0, :] = -x_m * 1000.0 if units == "mm" else -x_m  # wall normal is -y in this lab
    pts[2, 0, :] = 1.1
    pts[0, 1, :] = 0.3
    pts[3, :, :] = 1.0
    c3d["parameters"]["POINT"]["RATE"]["value"] = [point_rate]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("STERNUM", "OTHER")
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [units]
    c3d["data"]["points"] = pts
    an = np.zeros((1, 2, n_pt * ratio))
    an[0, 0, :] = np.interp(t_an, trial.time_s - trial.time_s[0], trial.force_n) / 10.0  # 10 N per volt
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [analog_rate]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ("FX_HANDS", "EMG")
    c3d["data"]["analogs"] = an
    c3d.write(str(path))


def test_c3d_fixture_round_trip(tmp_path):
    trial = generate_trial(seed=2)
    path = tmp_path / "trial.c3d"
    _write_c3d(path, trial)
    back = read_trial_c3d(path, force_channel="FX_HANDS", marker="STERNUM", axis="-y", mass_kg=80.0, force_scale_n=10.0)
    assert back.rate_hz == pytest.approx(1000.0)
    n = back.time_s.size
    np.testing.assert_allclose(back.force_n[:n:5], trial.force_n[:n:5], atol=1e-3)
    a = prepare_trial(back).features
    b = prepare_trial(trial).features
    assert a.peak_force_n == pytest.approx(b.peak_force_n, rel=1e-3)
    assert a.parking_distance_m == pytest.approx(b.parking_distance_m, rel=5e-3)
    assert (
        read_trial(
            path, mass_kg=80.0, force_channel="FX_HANDS", marker="STERNUM", axis="-y", force_scale_n=10.0
        ).mass_kg
        == 80.0
    )


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"force_channel": "FZ"}, "no analog channel 'FZ'"),
        ({"marker": "HEAD"}, "no marker 'HEAD'"),
        ({"axis": "w"}, "axis must be"),
        ({"mass_kg": -80.0}, "mass_kg"),
    ],
)
def test_c3d_bad_options(tmp_path, kwargs, match):
    path = tmp_path / "trial.c3d"
    _write_c3d(path, generate_trial(seed=2))
    args = {"force_channel": "FX_HANDS", "marker": "STERNUM", "axis": "-y", "mass_kg": 80.0} | kwargs
    with pytest.raises((TrialFormatError, ParameterError), match=match):
        read_trial_c3d(path, **args)


def test_c3d_garbage_file(tmp_path):
    p = _write(tmp_path, "not a c3d", name="bad.c3d")
    with pytest.raises(TrialFormatError, match="not a readable C3D"):
        read_trial_c3d(p, force_channel="F", marker="M", mass_kg=80.0)


def test_caller_arrays_stay_writable():
    import numpy as np

    from astropark.trials.record import ParkingRecord

    t = np.arange(100) / 1000.0
    f, x = np.ones(100), t.copy()
    tr = Trial(time_s=t, force_n=f, position_m=x, mass_kg=80.0)
    rec = ParkingRecord(time_s=t, force_n=f, position_m=x, velocity_m_s=x, acceleration_m_s2=x, mass_kg=80.0)
    assert t.flags.writeable
    assert f.flags.writeable
    assert x.flags.writeable
    assert not tr.time_s.flags.writeable
    assert not rec.force_n.flags.writeable  # the objects' own copies are frozen
    f[0] = 5.0
    assert tr.force_n[0] == 1.0
    assert rec.force_n[0] == 1.0


def _add_int_parameter(c3d, group: str, name: str, values, shape) -> None:
    """ezc3d's Python writer stores integer lists as floats; FORCE_PLATFORM needs INT parameters."""
    from ezc3d import ezc3d as core

    param = core.Parameter(name, "")
    param.set(core.VecInt([int(v) for v in values]), [int(s) for s in shape])
    c3d._storage["parameters"].add_parameter(group, param)


def _write_c3d_force_platforms(path: Path, trial, *, point_rate=200.0, analog_rate=1000.0):
    """Both hands on two wall-mounted force platforms (type 2 and type 4), the wall normal -y."""
    import ezc3d

    c3d = ezc3d.c3d()
    ratio = int(analog_rate / point_rate)
    n_pt = trial.time_s.size // ratio
    t_pt = np.arange(n_pt) / point_rate
    t_an = np.arange(n_pt * ratio) / analog_rate
    pts = np.zeros((4, 1, n_pt))
    pts[1, 0, :] = -np.interp(t_pt, trial.time_s - trial.time_s[0], trial.position_m) * 1000.0
    pts[3] = 1.0
    c3d["parameters"]["POINT"]["RATE"]["value"] = [point_rate]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("STERNUM",)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c3d["data"]["points"] = pts
    f = np.interp(t_an, trial.time_s - trial.time_s[0], trial.force_n)
    an = np.zeros((1, 12, t_an.size))
    an[0, 1, :] = -0.6 * f  # platform 1 (type 2): the left hand's push on the wall, along -y, in N
    an[0, 7, :] = -0.4 * f / 2.0  # platform 2 (type 4): raw units, the calibration matrix doubles them
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [analog_rate]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(
        f"{q}{k}" for k in (1, 2) for q in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
    )
    c3d["data"]["analogs"] = an
    _add_int_parameter(c3d, "FORCE_PLATFORM", "USED", [2], [1])
    _add_int_parameter(c3d, "FORCE_PLATFORM", "TYPE", [2, 4], [2])
    _add_int_parameter(c3d, "FORCE_PLATFORM", "ZERO", [1, 0], [2])
    corners = np.array([[300, 200, 0], [-300, 200, 0], [-300, -200, 0], [300, -200, 0]], dtype=float).T
    c3d.add_parameter("FORCE_PLATFORM", "CORNERS", np.stack([corners, corners], axis=2))
    c3d.add_parameter("FORCE_PLATFORM", "ORIGIN", np.zeros((3, 2)))
    _add_int_parameter(c3d, "FORCE_PLATFORM", "CHANNEL", range(1, 13), [6, 2])
    cal = np.zeros((6, 6, 2))
    cal[:, :, 0] = np.eye(6)
    cal[:, :, 1] = 2.0 * np.eye(6)
    c3d.add_parameter("FORCE_PLATFORM", "CAL_MATRIX", cal)
    c3d.write(str(path))


def test_c3d_force_platforms_type_2_and_4(tmp_path):
    trial = generate_trial(seed=2)
    path = tmp_path / "plates.c3d"
    _write_c3d_force_platforms(path, trial)
    both = read_trial_c3d(path, force_platforms=(1, 2), marker="STERNUM", axis="-y", mass_kg=80.0)
    n = both.time_s.size
    np.testing.assert_allclose(both.force_n[:n:5], trial.force_n[:n:5], atol=1e-3)
    assert both.metadata["force_platforms"] == "1,2"
    assert both.metadata["force_sign"] == "-"
    left = read_trial_c3d(path, force_platforms=(1,), marker="STERNUM", axis="-y", mass_kg=80.0)
    right = read_trial_c3d(path, force_platforms=(2,), marker="STERNUM", axis="-y", mass_kg=80.0)
    i = int(np.argmax(both.force_n))
    assert left.force_n[i] / both.force_n[i] == pytest.approx(0.6, rel=1e-6)  # type 2: channels in N
    assert right.force_n[i] / both.force_n[i] == pytest.approx(0.4, rel=1e-6)  # type 4: calibrated
    a, b = prepare_trial(both).features, prepare_trial(trial).features
    assert a.peak_force_n == pytest.approx(b.peak_force_n, rel=1e-3)
    assert a.parking_distance_m == pytest.approx(b.parking_distance_m, rel=5e-3)


def test_c3d_force_platform_errors(tmp_path):
    path = tmp_path / "plates.c3d"
    _write_c3d_force_platforms(path, generate_trial(seed=2))
    with pytest.raises(ParameterError, match="platforms 1..2"):
        read_trial_c3d(path, force_platforms=(3,), marker="STERNUM", axis="-y", mass_kg=80.0)
    with pytest.raises(ParameterError, match="one of the two"):
        read_trial_c3d(path, force_platforms=(1,), force_channel="Fy1", marker="STERNUM", mass_kg=80.0)
    plain = tmp_path / "plain.c3d"
    _write_c3d(plain, generate_trial(seed=2))
    with pytest.raises(TrialFormatError, match="no force platforms"):
        read_trial_c3d(plain, force_platforms=(1,), marker="STERNUM", axis="-y", mass_kg=80.0)


def test_fit_cli_reads_force_platforms(tmp_path, capsys):
    from astropark.cli import main

    path = tmp_path / "plates.c3d"
    _write_c3d_force_platforms(path, generate_trial(seed=2))
    with pytest.raises(SystemExit) as exc:
        main(
            [
                "fit",
                str(path),
                "--marker",
                "STERNUM",
                "--axis",
                "-y",
                "--mass-kg",
                "80",
                "--force-platform",
                "1",
                "--force-platform",
                "2",
                "--method",
                "paper",
                "--json",
            ]
        )
    assert exc.value.code == 0
    import json

    assert json.loads(capsys.readouterr().out)["trial"]["peak_force_n"] == pytest.approx(247.0, rel=0.01)
