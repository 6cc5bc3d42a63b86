"""The paper's simulation studies (Table III) as data: TOML files, loading and running.

A study file (``astropark/studies/*.toml`` or your own) holds::

    [study]
    name = "B.2"
    title = "Parking with different velocities"

    [[case]]
    name = "2.0m_s"
    mass_kg = 80.0
    v_x_m_s = 2.0
    v_y_m_s = 0.0      # optional
    yaw_rad = 0.0      # optional
    duration_s = 1.2   # optional

Every case runs with each scaling in ``scalings`` (default: ``paper`` and ``travel-limited``).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..errors import AstroparkError, ParameterError, PhysicsError, require_positive
from .parking import SCALING_NAMES, ParkingResult, Scenario, reference_human, run_parking
from ..trials.preprocess import PreparedTrial
from ..expected.scaling import travel_m

CASE_KEYS = {"name": str, "mass_kg": float, "v_x_m_s": float, "v_y_m_s": float, "yaw_rad": float, "duration_s": float}
REQUIRED_CASE_KEYS = ("name", "mass_kg", "v_x_m_s")


class StudyFormatError(AstroparkError, ValueError):
    """A study file is malformed; the message names the file, case and key."""


@dataclass(frozen=True)
class Case:
    study: str
    name: str
    mass_kg: float
    v_x_m_s: float
    v_y_m_s: float = 0.0
    yaw_rad: float = 0.0
    duration_s: float = 1.2

    def scenario(self, scaling: str) -> Scenario:
        return Scenario(mass_kg=self.mass_kg, v0_m_s=self.v_x_m_s, v_y_m_s=self.v_y_m_s, yaw_rad=self.yaw_rad,
                        duration_s=self.duration_s, scaling=scaling)


@dataclass(frozen=True)
class Study:
    name: str
    title: str
    cases: tuple[Case, ...]


def load_study(path: str | Path) -> Study:
    """Load and validate one study TOML file."""
    p = Path(path)
    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise StudyFormatError(f"study file not found: {p}") from None
    except tomllib.TOMLDecodeError as exc:
        raise StudyFormatError(f"{p.name}: not valid TOML ({exc})") from None
    head = doc.get("study")
    if not isinstance(head, dict) or not isinstance(head.get("name"), str):
        raise StudyFormatError(f"{p.name}: needs a [study] table with a string 'name'")
    unknown_top = set(doc) - {"study", "case"}
    if unknown_top:
        raise StudyFormatError(f"{p.name}: unknown table(s) {', '.join(sorted(unknown_top))}")
    raw_cases = doc.get("case")
    if not isinstance(raw_cases, list) or not raw_cases:
        raise StudyFormatError(f"{p.name}: needs at least one [[case]]")
    cases = []
    for i, raw in enumerate(raw_cases):
        where = f"{p.name}: case {i + 1}"
        unknown = set(raw) - set(CASE_KEYS)
        if unknown:
            raise StudyFormatError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; known: {', '.join(CASE_KEYS)}")
        missing = [k for k in REQUIRED_CASE_KEYS if k not in raw]
        if missing:
            raise StudyFormatError(f"{where}: missing key(s) {', '.join(missing)}")
        values = {}
        for key, value in raw.items():
            want = CASE_KEYS[key]
            if want is float and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            if not isinstance(value, want) or isinstance(value, bool):
                raise StudyFormatError(f"{where}: {key} must be a {want.__name__}, got {value!r}")
            values[key] = value
        try:
            for key in ("mass_kg", "v_x_m_s", "duration_s"):
                if key in values:
                    require_positive(key, values[key])
        except ParameterError as exc:
            raise StudyFormatError(f"{where}: {exc}") from None
        cases.append(Case(study=head["name"], **values))
    return Study(head["name"], str(head.get("title", head["name"])), tuple(cases))


def builtin_studies() -> dict[str, Study]:
    """The paper's B.1-B.4, shipped with the package."""
    out = {}
    for res in sorted(resources.files("astropark.experiments").joinpath("studies").iterdir(), key=lambda r: r.name):
        if res.name.endswith(".toml"):
            with resources.as_file(res) as path:
                st = load_study(path)
            out[st.name] = st
    return out


def resolve_studies(name: str) -> list[Study]:
    """``all``, a built-in study name (``B.2``), or a path to a TOML file."""
    studies = builtin_studies()
    if name == "all":
        return list(studies.values())
    if name in studies:
        return [studies[name]]
    if name.endswith(".toml"):
        return [load_study(name)]
    raise ParameterError(f"unknown study {name!r}; built-in: {', '.join(studies)}, 'all', or a .toml file")


def run_case(case: Case, scaling: str, human: PreparedTrial | None = None) -> dict[str, object]:
    """Run one case with one scaling; a diverged or failed run is reported, never hidden."""
    return run_case_full(case, scaling, human)[0]


def run_case_full(
    case: Case, scaling: str, human: PreparedTrial | None = None
) -> tuple[dict[str, object], ParkingResult | None]:
    """:func:`run_case` plus the full result (``None`` if the simulation diverged)."""
    hp = human or reference_human()
    row: dict[str, object] = {"study": case.study, "case": case.name, "scaling": scaling,
                              "mass_kg": case.mass_kg, "v_x_m_s": case.v_x_m_s, "v_y_m_s": case.v_y_m_s}
    try:
        res = run_parking(case.scenario(scaling), human=hp)
    except PhysicsError as exc:
        row.update({"robot": None, "expected": None, "gamma": None, "failed": True,
                    "reason": f"diverged: {exc}", "final_yaw_deg": None, "final_vy_m_s": None})
        return row, None
    summary = res.summary()
    robot = summary["robot"]
    assert isinstance(robot, dict)
    expected_travel = travel_m(res.expected_params)
    reason = res.robot_score.reason
    if expected_travel >= res.s_max_m:
        note = (f"the expected model asks for {expected_travel:.3f} m of travel, beyond the arm's "
                f"s_max = {res.s_max_m:.3f} m")
        reason = f"{reason}; {note}" if reason else note
    feats = {k: robot[k] for k in res.robot_features.to_json_dict()}
    left, right = res.trajectory.column("fn_left_n"), res.trajectory.column("fn_right_n")
    row.update({
        "robot": feats,
        "expected": res.expected_features.to_json_dict(),
        "expected_parameters": res.expected_params.to_json_dict(),
        "expected_travel_m": expected_travel,
        "s_max_m": res.s_max_m,
        "gamma": robot["gamma"],
        "failed": bool(res.robot_score.failed),
        "reason": reason,
        "final_yaw_deg": robot["final_yaw_deg"],
        "final_vy_m_s": robot["final_vy_m_s"],
        "hand_slip_m": robot["hand_slip_m"],
        "final_gap_m": robot["final_gap_m"],
        "mean_normal_force_left_n": float(left.mean()),
        "mean_normal_force_right_n": float(right.mean()),
        "touchdown_peak_force_n": robot["touchdown_peak_force_n"],
    })
    return row, res


def run_studies(studies: list[Study], *, scalings: tuple[str, ...] = SCALING_NAMES, n_jobs: int = 1) -> list[dict[str, object]]:
    """All cases of ``studies`` x ``scalings``, in order; ``n_jobs`` > 1 runs them with joblib."""
    for s in scalings:
        if s not in SCALING_NAMES:
            raise ParameterError(f"scaling must be one of {', '.join(SCALING_NAMES)}, got {s!r}")
    jobs = [(c, s) for st in studies for c in st.cases for s in scalings]
    if n_jobs == 1:
        hp = reference_human()
        return [run_case(c, s, hp) for c, s in jobs]
    from joblib import Parallel, delayed

    return list(Parallel(n_jobs=n_jobs)(delayed(run_case)(c, s) for c, s in jobs))


def case_checks(row: dict[str, object]) -> dict[str, bool]:
    """Issue 4's per-case quality bar (robot vs its expected model) for a parked case."""
    r, e = row.get("robot"), row.get("expected")
    if not isinstance(r, dict) or not isinstance(e, dict) or row.get("failed"):
        return {"parked": False}

    def rel(key: str) -> float:
        a, b = r[key], e[key]
        return math.inf if a is None or b is None else abs(a / b - 1.0)

    checks = {
        "parked": True,
        "peak force within 3 %": rel("peak_force_n") <= 0.03,
        "t_d within 5 %": rel("stabilization_time_s") <= 0.05,
        "s within 5 %": rel("parking_distance_m") <= 0.05,
    }
    if row.get("v_y_m_s"):  # B.4's extra bar
        checks.update({
            "|v_y| at rest < 0.01 m/s": abs(float(row["final_vy_m_s"] or math.inf)) < 0.01,
            "|yaw| < 2 deg": abs(float(row["final_yaw_deg"] or math.inf)) < 2.0,
            "both hands on the wall": float(row["final_gap_m"] or math.inf) <= 5e-4,
            "left hand pushes harder (Fig. 24)": float(row["mean_normal_force_left_n"]) > float(row["mean_normal_force_right_n"]),
        })
    return checks
