"""The paper's simulation studies (Table III) as data: TOML files, loading and running.

A study file (``astropark/experiments/studies/*.toml`` or your own) holds cases, each a
partial override of the run configuration with the same dotted names as everywhere else::

    [study]
    name = "B.2"
    title = "Parking with different velocities"

    [[case]]
    name = "2.0m_s"
    scenario.mass_kg = 80.0
    scenario.v_x_m_s = 2.0
    scenario.duration_s = 1.2
    # any other key, e.g. contact.mu_s = 0.6

Every case runs with each scaling in ``scalings`` (default: ``paper`` and ``travel-limited``),
on top of a base configuration (default: all defaults).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, cast

from ..config import SCALINGS, ConfigError, ParkingConfig, flatten
from ..config.tree import read_toml_file
from ..errors import AstroparkError, ParameterError, PhysicsError
from ..metrics.failure import diverged
from ..metrics.outcome import EXIT_BAR_MISSED, EXIT_FAILED, EXIT_PARKED, diverged_outcome
from .parking import ParkingResult, run_parking


class StudyFormatError(AstroparkError, ValueError):
    """A study file is malformed; the message names the file, case and key."""


@dataclass(frozen=True)
class Case:
    """One case of a study: a name and its configuration overrides (dotted keys)."""

    study: str
    name: str
    overrides: tuple[tuple[str, Any], ...]

    def config(self, scaling: str, base: ParkingConfig | None = None) -> ParkingConfig:
        """The case's configuration with ``expected.scaling = scaling``."""
        return (base or ParkingConfig()).replace(dict(self.overrides) | {"expected.scaling": scaling})


@dataclass(frozen=True)
class Study:
    name: str
    title: str
    cases: tuple[Case, ...]


def load_study(path: str | Path) -> Study:
    """Load and validate one study TOML file (every case must make a valid configuration)."""
    p = Path(path)
    doc = read_toml_file(p, "study file", StudyFormatError)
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
        body = dict(raw)
        name = body.pop("name", None)
        where = f"{p.name}: case {i + 1}"
        if not isinstance(name, str) or not name:
            raise StudyFormatError(f"{where}: needs a string 'name'")
        try:
            overrides = flatten(body)
            for scaling in SCALINGS:
                ParkingConfig().replace(overrides | {"expected.scaling": scaling})
        except ParameterError as exc:
            raise StudyFormatError(f"{where} ({name}): {exc}") from None
        cases.append(Case(head["name"], name, tuple(sorted(overrides.items()))))
    return Study(head["name"], str(head.get("title", head["name"])), tuple(cases))


def builtin_studies() -> dict[str, Study]:
    """The paper's B.1-B.4, shipped with the package."""
    out = {}
    root = resources.files("astropark.experiments").joinpath("studies")
    for res in sorted(root.iterdir(), key=lambda r: r.name):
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


def case_row(
    case: Case, scaling: str, config: ParkingConfig, result: ParkingResult | None, error: PhysicsError | None = None
) -> dict[str, object]:
    """One study row: the case, its configuration hash and the run's summary (flat for tables)."""
    row: dict[str, object] = {
        "study": case.study,
        "case": case.name,
        "scaling": scaling,
        "config_hash": config.hash,
        "overrides": dict(case.overrides),
        "mass_kg": config.scenario.mass_kg,
        "v_x_m_s": config.scenario.v_x_m_s,
        "v_y_m_s": config.scenario.v_y_m_s,
    }
    if result is None:
        failure = diverged(str(error))
        row.update(
            {
                "robot": None,
                "expected": None,
                "gamma": None,
                "failed": True,
                "reason": failure.detail,
                "failure_kind": failure.kind.name,
                "quality_bar": [],
                **diverged_outcome(failure).to_json_dict(),
            }
        )
        return row
    doc = result.to_json_dict()
    robot = dict(cast(dict[str, Any], doc["robot"]))
    reason = robot["reason"]
    travel, s_max = result.summary.expected_travel_m, result.summary.s_max_m
    if travel >= s_max:
        note = f"the expected model asks for {travel:.3f} m of travel, beyond the arm's s_max = {s_max:.3f} m"
        reason = f"{reason}; {note}" if reason else note
    feature_keys = result.summary.robot.to_json_dict()
    row.update(
        {
            "robot": {k: robot[k] for k in feature_keys},
            "expected": {k: v for k, v in cast(dict[str, Any], doc["expected"]).items() if k != "gamma"},
            "expected_parameters": doc["expected_parameters"],
            "expected_travel_m": travel,
            "s_max_m": s_max,
            "reason": reason,
            **{
                k: robot[k]
                for k in (
                    "gamma",
                    "failed",
                    "failure_kind",
                    "final_yaw_deg",
                    "final_vy_m_s",
                    "final_vz_m_s",
                    "final_roll_deg",
                    "final_pitch_deg",
                    "hand_slip_m",
                    "final_gap_m",
                    "mean_normal_force_left_n",
                    "mean_normal_force_right_n",
                    "touchdown_peak_force_n",
                )
            },
            **{
                k: robot.get(k)
                for k in (
                    "start",
                    "first_contact_time_s",
                    "bounced",
                    "max_joint_torque_n_m",
                    "torque_limits_n_m",
                    "torque_limited",
                    "torque_limited_fraction",
                    "approach_plan",
                )
            },
            "quality_bar": doc["quality_bar"],
            **result.summary.outcome.to_json_dict(),
        }
    )
    return row


def run_case(
    case: Case, scaling: str, base: ParkingConfig | None = None
) -> tuple[dict[str, object], ParkingResult | None]:
    """Run one case with one scaling: its row and the full result (``None`` if it diverged).

    A diverged or failed run is reported in the row, never hidden.
    """
    config = case.config(scaling, base)
    try:
        result = run_parking(config)
    except PhysicsError as exc:
        return case_row(case, scaling, config, None, exc), None
    return case_row(case, scaling, config, result), result


def _row_only(case: Case, scaling: str, base: ParkingConfig | None) -> dict[str, object]:
    return run_case(case, scaling, base)[0]


def study_jobs(
    studies: list[Study], *, scalings: tuple[str, ...] = SCALINGS, base: ParkingConfig | None = None
) -> list[tuple[Case, str, ParkingConfig]]:
    """Every case of ``studies`` x ``scalings``, in order, with its configuration."""
    for s in scalings:
        if s not in SCALINGS:
            raise ConfigError(f"expected.scaling must be one of {', '.join(SCALINGS)}, got {s!r}")
    return [(c, s, c.config(s, base)) for st in studies for c in st.cases for s in scalings]


def run_studies(
    studies: list[Study],
    *,
    scalings: tuple[str, ...] = SCALINGS,
    n_jobs: int = 1,
    base: ParkingConfig | None = None,
    done: dict[str, dict[str, object]] | None = None,
    on_row: Callable[[dict[str, object]], None] | None = None,
) -> list[dict[str, object]]:
    """All cases of ``studies`` x ``scalings``, in order; ``n_jobs`` > 1 runs them with joblib.

    Args:
        done: rows already run, by configuration hash; they are reused, not run again.
        on_row: called with each row as it is ready (reused rows first), e.g. to store it.
    """
    jobs = study_jobs(studies, scalings=scalings, base=base)
    done = done or {}
    rows: dict[int, dict[str, object]] = {}
    for i, (_, _, cfg) in enumerate(jobs):
        if cfg.hash in done:
            rows[i] = done[cfg.hash]
            if on_row is not None:
                on_row(rows[i])
    todo = [i for i in range(len(jobs)) if i not in rows]
    if n_jobs == 1:
        results: Iterable[dict[str, object]] = (_row_only(jobs[i][0], jobs[i][1], base) for i in todo)
    else:
        from joblib import Parallel, delayed

        results = Parallel(n_jobs=n_jobs, return_as="generator")(
            delayed(_row_only)(jobs[i][0], jobs[i][1], base) for i in todo
        )
    for i, row in zip(todo, results, strict=True):
        rows[i] = row
        if on_row is not None:
            on_row(row)
    return [rows[i] for i in range(len(jobs))]


def any_failed(rows: list[dict[str, object]]) -> bool:
    """True if any run of a study failed to park."""
    return any(bool(r.get("failed")) for r in rows)


def study_exit_code(rows: list[dict[str, object]]) -> int:
    """The studies' exit status: a failed parking if any failed, else the bar missed if any
    missed it, else parked (:mod:`astropark.metrics.outcome`)."""
    if any_failed(rows):
        return EXIT_FAILED
    return EXIT_PARKED if all(r.get("bar_passed") for r in rows) else EXIT_BAR_MISSED


def study_verdict(rows: list[dict[str, object]]) -> str:
    """One line for a set of study runs: how many parked and met the bar, and what failed."""
    n = len(rows)
    parked = sum(not r.get("failed") for r in rows)
    bar = sum(bool(r.get("bar_passed")) for r in rows)
    head = f"{parked} of {n} runs PARKED, {bar} met the quality bar"
    failed = [f"{r['study']} {r['case']} {r['scaling']} ({r.get('limit_reason')})" for r in rows if r.get("failed")]
    return head + (f"; FAILED: {', '.join(failed)}" if failed else "")
