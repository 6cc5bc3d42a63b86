"""Parameter sweeps: run every configuration of a spec, store each run, summarise.

Execution goes through joblib: local processes by default, or an existing Dask
``distributed`` scheduler (``tcp://HOST:PORT``) or Ray (``ray://HOST:PORT``, or ``ray`` for a
local Ray) through their joblib back ends. Running the same command again skips the runs
already stored (by configuration hash) and runs the rest; a changed spec is refused unless
``restart=True``. See :mod:`astropark.experiments.sweep_spec` for the spec format and
:mod:`astropark.experiments.sweep_store` for the storage.
"""

from __future__ import annotations

import logging
import time
import warnings
from collections.abc import Callable, Iterator
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pandas as pd

from ..config import ParkingConfig
from ..constants import ACTUATED_JOINTS, ARMS
from ..errors import ParameterError, PhysicsError
from ..metrics.actuation import TouchdownSummary
from ..metrics.failure import FailureKind, diverged
from ..metrics.outcome import diverged_outcome
from .parking import run_parking
from .sweep_spec import SweepSpec, SweepSpecError, load_spec
from .sweep_store import prepare_output, read_results, stored_keys, write_row


def execute_run(config: ParkingConfig) -> dict[str, Any]:
    """Run one configuration; never raises for a failed parking (the row says why).

    The row holds the run key (the configuration's hash), every configuration value under its
    dotted key, the robot's features (``robot_*``), Gamma, the failure and the quality bar.
    """
    from .. import __version__

    t0 = time.perf_counter()
    row: dict[str, Any] = {"key": config.hash, **config.to_flat_dict()}
    try:
        res = run_parking(config, partial_record=True)  # a fixed short record fails 'did not stop'
        s = res.summary
        verdict = s.outcome
        row.update({f"robot_{k}": v for k, v in s.robot.to_json_dict().items()})
        failure = s.failure
        row.update(
            {
                "gamma": s.gamma if failure is None else None,
                "final_yaw_deg": s.final_yaw_deg,
                "final_vx_m_s": s.final_vx_m_s,
                "final_vy_m_s": s.final_vy_m_s,
                "final_yaw_rate_rad_s": s.final_yaw_rate_rad_s,
                "hand_slip_m": s.hand_slip_m,
                "touchdown_peak_force_n": s.touchdown_peak_force_n,
                "expected_peak_force_n": s.expected.peak_force_n,
                "s_max_m": s.s_max_m,
                "lateral_bound_ratio": s.lateral_bound_ratio,
                "beyond_lateral_bound": s.beyond_lateral_bound,
                "bar_passed": verdict.bar_passed,
                "limit_reason": verdict.reason,
                "bar_missed": ",".join(c.label or c.name for c in verdict.missed),
                "first_contact_time_s": s.touchdown.first_contact_time_s if s.touchdown else None,
                "touchdown_stagger_s": _stagger_s(s.touchdown),
                "bounced": bool(s.touchdown and s.touchdown.bounced),
                "torque_limited": bool(s.actuation and s.actuation.torque_limited),
                **{
                    f"max_{j}_torque_n_m": max(s.actuation.max_torque_n_m[f"{j}_{a}"] for a in ARMS)
                    for j in ACTUATED_JOINTS
                    if s.actuation is not None
                },
            }
        )
    except PhysicsError as exc:
        failure = diverged(str(exc))
        row.update({"gamma": None, "bar_passed": False, "limit_reason": diverged_outcome(failure).reason})
    row.update(
        {
            "failed": failure is not None,
            "failure_kind": None if failure is None else failure.kind.name,
            "reason": None if failure is None else failure.detail,
            "astropark_version": __version__,
            "mujoco_version": version("mujoco"),
            "wall_time_s": time.perf_counter() - t0,
        }
    )
    return row


def _require_cluster_extra(module: str, name: str) -> None:
    """Refuse a cluster run whose back end is not installed, saying how to install it."""
    import importlib.util

    try:
        found = importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:  # a parent package is missing
        found = False
    if not found:
        raise ParameterError(
            f'--cluster needs {name}, which is not installed: pip install -e ".[cluster]" (or make test)'
        )


def check_cluster(cluster: str | None) -> None:
    """Refuse, before any work, a ``cluster`` that is malformed or whose back end (the
    ``cluster`` extra) is not installed."""
    if cluster is None:
        return
    if cluster.startswith("tcp://"):
        _require_cluster_extra("dask.distributed", "Dask")
    elif cluster == "ray" or cluster.startswith("ray://"):
        _require_cluster_extra("ray", "Ray")
    else:
        raise ParameterError(f"cluster must be tcp://HOST:PORT (Dask), ray://HOST:PORT or ray, got {cluster!r}")


def _backend(cluster: str | None) -> tuple[str, dict[str, Any], Callable[[], None]]:
    """(joblib backend name, its kwargs, cleanup) for ``cluster``."""
    if cluster is None:
        return "loky", {}, lambda: None
    check_cluster(cluster)  # a malformed value, or a back end that is not installed
    if cluster.startswith("tcp://"):
        from dask.distributed import Client

        client = Client(cluster, timeout="10s")
        return "dask", {}, client.close
    import ray
    from ray.util.joblib import register_ray

    # ray or ray://HOST:PORT (check_cluster refused anything else)
    ray.init(
        address=None if cluster == "ray" else cluster,
        ignore_reinit_error=True,
        runtime_env=None,
        log_to_driver=False,
        logging_level=logging.ERROR,
        include_dashboard=False,
    )
    register_ray()
    return "ray", {}, ray.shutdown


def iter_results(
    runs: list[ParkingConfig],
    *,
    workers: int,
    cluster: str | None,
    backend: tuple[str, dict[str, Any], Callable[[], None]] | None = None,
) -> Iterator[dict[str, Any]]:
    """Execute ``runs`` and yield their rows as they finish (on ``backend`` if already connected)."""
    from joblib import Parallel, delayed, parallel_config

    if not runs:
        if backend is not None:
            backend[2]()
        return
    if workers == 1 and cluster is None:
        for r in runs:
            yield execute_run(r)
        return
    name, kwargs, cleanup = backend or _backend(cluster)
    try:
        with (
            warnings.catch_warnings(),
            parallel_config(backend=name, n_jobs=workers if cluster is None else -1, **kwargs),
        ):
            # joblib's Ray back end warns that it ignores a multiprocessing context: nothing to act on
            warnings.filterwarnings("ignore", message=".*'context' argument is not supported.*")
            try:
                gen = Parallel(return_as="generator_unordered")(delayed(execute_run)(r) for r in runs)
            except ValueError:
                gen = None  # back end without result streaming (Ray's): run in stored batches
            if gen is not None:
                yield from gen
                return
            batch = max(4 * workers, 8)
            for i in range(0, len(runs), batch):
                yield from Parallel(return_as="list")(delayed(execute_run)(r) for r in runs[i : i + batch])
    finally:
        cleanup()


def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    workers: int = 1,
    cluster: str | None = None,
    restart: bool = False,
    on_row: Callable[[dict[str, Any]], None] | None = None,
    base: ParkingConfig | None = None,
) -> tuple[int, int]:
    """Run the runs of ``spec`` not yet stored in ``out``; return (already stored, run now)."""
    if not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"workers must be an integer >= 1, got {workers!r}")
    out_p = Path(out)
    runs = spec.runs(base)
    # connect to a cluster first: an unreachable one fails before anything is written
    backend = _backend(cluster) if cluster is not None else None
    try:
        prepare_output(spec, out_p, restart=restart, keys={r.hash for r in runs})
    except BaseException:
        if backend is not None:
            backend[2]()
        raise
    done = stored_keys(out_p) & {r.hash for r in runs}
    todo = [r for r in runs if r.hash not in done]
    n = 0
    for row in iter_results(todo, workers=workers, cluster=cluster, backend=backend):
        write_row(out_p, row)
        n += 1
        if on_row is not None:
            on_row(row)
    return len(done), n


def outcome(row: pd.Series | dict[str, Any]) -> str:
    """``parked``, or the phrase of the run's failure kind (the definition of
    :mod:`astropark.metrics.outcome`, which the row's ``failed`` holds)."""
    if not bool(row["failed"]):
        return "parked"
    kind = row.get("failure_kind")
    return FailureKind[kind].value if isinstance(kind, str) and kind in FailureKind.__members__ else "unknown"


def summarize(df: pd.DataFrame) -> dict[str, Any]:
    """Counts by outcome (parked / failure kinds), the quality bar, and Gamma quantiles of
    parked runs."""
    kinds = df.apply(outcome, axis=1)
    parked = kinds == "parked"
    g = pd.to_numeric(df.loc[parked, "gamma"], errors="coerce").dropna()
    q = {f"q{int(p * 100):02d}": float(g.quantile(p)) for p in (0.05, 0.25, 0.5, 0.75, 0.95)} if len(g) else {}
    counts = kinds.value_counts().to_dict()
    bar = df["bar_passed"].astype(bool) if "bar_passed" in df else pd.Series(False, index=df.index)
    return {
        "runs": int(len(df)),
        "parked": int(parked.sum()),
        "bar_passed": int(bar.sum()),
        "failed_by_reason": {str(k): int(v) for k, v in counts.items() if k != "parked"},
        "gamma_quantiles": q,
    }


__all__ = [
    "SweepSpec",
    "SweepSpecError",
    "execute_run",
    "load_spec",
    "outcome",
    "read_results",
    "run_sweep",
    "stored_keys",
    "summarize",
]


def _stagger_s(touchdown: TouchdownSummary | None) -> float | None:
    """How long after the first hand the second one touched the wall, s (None: not both)."""
    if touchdown is None or len(touchdown.contact_time_s) < 2:
        return None
    times = list(touchdown.contact_time_s.values())
    return float(max(times) - min(times))
