"""The benchmark scripts still run against the code they measure (their speed is theirs to
report, not a test's): the contact QP's, on B.1 and on a gripped spatial run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.mark.slow
@pytest.mark.parametrize("changes", [[], ["robot.model=spatial", "controller.grasp=grip", "scenario.v_z_m_s=0.3"]])
def test_the_contact_qp_benchmark_runs(changes):
    done = subprocess.run(
        [sys.executable, str(BENCHMARKS / "contact_qp.py"), *changes],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["ticks"] > 1000 and report["qp_median_us"] > 0.0 and report["heuristic_median_us"] > 0.0
    assert 0.0 < report["solve_median_us"] < report["qp_median_us"]
