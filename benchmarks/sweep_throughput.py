"""Sweep throughput: runs per second with 1 and 2 local workers, same runs, same machine. The
runs are drawn as in examples/sweep_mc200.toml: 1.2 s of simulated time each.

Last line: {"runs_per_s_1": ..., "runs_per_s_2": ..., "ratio": ...}.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from astropark import load_spec, run_sweep

SPEC = """
[sweep]
name = "bench"
seed = 11
samples = {n}

[fixed]
scenario.duration_s = 1.2
expected.scaling = "travel-limited"

[random]
scenario.v_x_m_s = {{ uniform = [0.5, 2.0] }}
scenario.v_y_m_s = {{ uniform = [0.0, 0.5] }}
scenario.mass_kg = {{ uniform = [60.0, 100.0] }}
"""


def rate(workers: int, n: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        spec_path = Path(d) / "bench.toml"
        spec_path.write_text(SPEC.format(n=n))
        spec = load_spec(spec_path)
        # warm the worker pool and the per-process caches (reference fit) outside the timing
        run_sweep(load_spec(_warm(d, workers)), Path(d) / "warm", workers=workers)
        t0 = time.perf_counter()
        run_sweep(spec, Path(d) / "out", workers=workers)
        return n / (time.perf_counter() - t0)


def _warm(d: str, workers: int) -> Path:
    p = Path(d) / "warm.toml"
    p.write_text(SPEC.format(n=2 * workers).replace("scenario.duration_s = 1.2", "scenario.duration_s = 0.05"))
    return p


def main(n: int = 48) -> None:
    r1 = rate(1, n)
    r2 = rate(2, n)
    print(json.dumps({"runs_per_s_1": r1, "runs_per_s_2": r2, "ratio": r2 / r1}))


if __name__ == "__main__":
    main()
