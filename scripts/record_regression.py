"""Re-record the regression trajectories in ``tests/data`` (after an intended change of the
physics or the controller, or on a new MuJoCo), with the versions they were taken with.

    .venv/bin/python scripts/record_regression.py            # every recording
    .venv/bin/python scripts/record_regression.py b4_trajectory.parquet

Each file holds the run's whole trajectory table; ``tests/data/regression.json`` the
astropark and MuJoCo versions and the configuration hash of each.
"""

from __future__ import annotations

import json
import sys
from importlib.metadata import version
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from regression_cases import CASES, DATA, VERSIONS  # noqa: E402

from astropark.experiments.parking import run_parking  # noqa: E402


def main(names: list[str]) -> int:
    unknown = [n for n in names if n not in CASES]
    if unknown:
        print(f"unknown recording(s) {', '.join(unknown)}; known: {', '.join(CASES)}", file=sys.stderr)
        return 2
    versions = json.loads(VERSIONS.read_text()) if VERSIONS.is_file() else {}
    for name in names or list(CASES):
        config = CASES[name]()
        result = run_parking(config)
        result.trajectory.to_parquet(DATA / name)
        versions[name] = {
            "astropark": version("astropark"),
            "mujoco": version("mujoco"),
            "config_hash": config.hash,
        }
        print(f"recorded {DATA / name}: {len(result.trajectory)} rows, {result.summary.outcome.verdict()}")
    VERSIONS.write_text(json.dumps(versions, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
