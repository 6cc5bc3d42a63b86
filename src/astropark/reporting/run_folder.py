"""A run folder: what ``astropark run`` writes for one parking.

- ``trajectory.parquet``: the robot's trajectory, one row per control tick;
- ``summary.json``: the resolved configuration (``config``), its hash, the features of human,
  expected model and robot, Gamma, the failure, the quality bar and the expected model;
- ``robot_trial.csv``: the robot's parking in the trial format (``astropark evaluate`` reads it);
- the figures ``fig15_torques.png`` to ``fig18_joint_angles.png``.

``astropark run --config RUN_DIR/summary.json`` reproduces the run bit for bit.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..experiments.parking import ParkingResult
from ..trials.trial import Trial, write_trial_csv


def robot_trial(result: ParkingResult) -> Trial:
    """The robot's parking as a trial (contact at t = 0; force = both hands' normal force)."""
    r = result.robot
    return Trial(
        time_s=r.time_s,
        force_n=r.force_n,
        position_m=r.position_m,
        mass_kg=r.mass_kg,
        metadata={"source": "astropark run", "contact_time_s": "0.0", "config_hash": result.config.hash},
        source="robot",
    )


def write_run(result: ParkingResult, folder: str | Path, *, figures: bool = True) -> list[Path]:
    """Write the run folder (see the module docstring); returns the files written."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    paths = [result.simulation.to_parquet(out / "trajectory.parquet")]
    summary = out / "summary.json"
    summary.write_text(json.dumps(result.to_json_dict(), indent=2))
    paths.append(summary)
    paths.append(
        write_trial_csv(
            robot_trial(result),
            out / "robot_trial.csv",
            comments=["robot parking simulated by astropark; time from first contact"],
        )
    )
    if figures:
        from .plotting import write_figures

        paths.extend(write_figures(result, out))
    return paths
