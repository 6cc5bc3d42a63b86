"""Parameter sweeps: grids and seeded Monte Carlo over scenario, contact, controller and noise.

A sweep spec (TOML)::

    [sweep]
    name = "mc-vx-vy-mass"
    seed = 7                 # master seed: the draws and every run's noise seed derive from it
    samples = 200            # Monte Carlo draws (with no [random] table: 1)

    [fixed]                  # values for every run
    duration_s = 1.0
    scaling = "travel-limited"

    [grid]                   # cartesian product (each draw is run at every grid point)
    mu_s = [0.6, 0.8]

    [random]                 # distributions, drawn with numpy's default_rng(seed)
    v_x_m_s = { uniform = [0.6, 1.6] }
    v_y_m_s = { uniform = [0.0, 0.4] }
    mass_kg = { normal = [80.0, 8.0] }

Every run is resolved to a complete configuration (:data:`PARAMETERS` lists the names; unknown
names and impossible values are rejected before anything runs, naming the parameter) and gets a
**run key**: a hash of that configuration and its seed. Results are one Parquet file per run in
``OUT/parts/``, written to a temporary name and renamed atomically, so a run is either stored
whole or not at all; ``OUT/manifest.json`` records the spec's fingerprint. Running the same
command again skips the keys already stored and runs the rest; a changed spec is refused unless
``restart=True``.

Execution goes through joblib: local processes by default, or an existing Dask
``distributed`` scheduler (``tcp://HOST:PORT``) or Ray (``ray://HOST:PORT``, or ``ray`` for a
local Ray) through their joblib back ends.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import time
import tomllib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..simulation.contact import ContactParams
from ..errors import AstroparkError, ParameterError, PhysicsError
from .parking import SCALING_NAMES, ControllerSettings, Scenario, run_parking
from ..simulation.simulator import SensorNoise


class SweepSpecError(AstroparkError, ValueError):
    """A sweep spec is malformed or names an unknown or impossible parameter."""


# name -> (group, field in that group's dataclass)
PARAMETERS: dict[str, tuple[str, str]] = {
    "mass_kg": ("scenario", "mass_kg"),
    "v_x_m_s": ("scenario", "v0_m_s"),
    "v_y_m_s": ("scenario", "v_y_m_s"),
    "yaw_rad": ("scenario", "yaw_rad"),
    "duration_s": ("scenario", "duration_s"),
    "timestep_s": ("scenario", "timestep_s"),
    "control_period_s": ("scenario", "control_period_s"),
    "scaling": ("scenario", "scaling"),
    "mu_s": ("contact", "mu_s"),
    "mu_k": ("contact", "mu_k"),
    "contact_k_n_per_m_e": ("contact", "k_n_per_m_e"),
    "contact_exponent": ("contact", "exponent"),
    "contact_c_max_n_s_per_m": ("contact", "c_max_n_s_per_m"),
    "contact_depth_m": ("contact", "depth_m"),
    "v_stiction_m_s": ("contact", "v_stiction_m_s"),
    "v_friction_m_s": ("contact", "v_friction_m_s"),
    **{f.name: ("controller", f.name) for f in fields(ControllerSettings)},
    "velocity_noise_m_s": ("noise", "velocity_m_s"),
    "position_noise_m": ("noise", "position_m"),
    "angle_noise_rad": ("noise", "angle_rad"),
    "angular_rate_noise_rad_s": ("noise", "angular_rate_rad_s"),
}

DISTRIBUTIONS = ("uniform", "normal", "loguniform", "choice")


@dataclass(frozen=True)
class RunConfig:
    """One fully resolved run: every parameter's value and the run's seed."""

    values: tuple[tuple[str, Any], ...]
    seed: int

    @property
    def as_dict(self) -> dict[str, Any]:
        return dict(self.values)

    @property
    def key(self) -> str:
        blob = json.dumps({"values": self.as_dict, "seed": self.seed}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    def build(self) -> tuple[Scenario, ContactParams, ControllerSettings, SensorNoise]:
        """The run's configuration objects (each validates its own fields)."""
        groups: dict[str, dict[str, Any]] = {"scenario": {}, "contact": {}, "controller": {}, "noise": {}}
        for name, value in self.values:
            group, field = PARAMETERS[name]
            groups[group][field] = value
        try:
            return (
                Scenario(**groups["scenario"]),
                ContactParams(**groups["contact"]),
                ControllerSettings(**groups["controller"]),
                SensorNoise(seed=self.seed, **groups["noise"]),
            )
        except (ParameterError, TypeError) as exc:
            raise SweepSpecError(f"impossible run configuration: {exc}") from None


@dataclass(frozen=True)
class SweepSpec:
    name: str
    seed: int
    samples: int
    fixed: dict[str, Any]
    grid: dict[str, list[Any]]
    random: dict[str, dict[str, list[Any]]]
    fingerprint: str

    def runs(self) -> list[RunConfig]:
        """All runs, in a fixed order (draw-major, then grid points)."""
        rng = np.random.default_rng(self.seed)
        draws: list[dict[str, Any]] = []
        n_draws = self.samples if self.random else 1
        for _ in range(n_draws):
            d = {}
            for name in sorted(self.random):
                (kind, args), = self.random[name].items()
                d[name] = _draw(rng, kind, args)
            draws.append(d)
        grid_names = sorted(self.grid)
        points = list(itertools.product(*(self.grid[n] for n in grid_names))) or [()]
        out = []
        seeds = np.random.default_rng([self.seed, 1]).integers(0, 2**31 - 1, size=n_draws * len(points))
        k = 0
        for d in draws:
            for pt in points:
                values = dict(self.fixed) | dict(zip(grid_names, pt)) | d
                out.append(RunConfig(tuple(sorted(values.items())), int(seeds[k])))
                k += 1
        return out


def _draw(rng: np.random.Generator, kind: str, args: list[Any]) -> Any:
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if kind == "normal":
        return float(rng.normal(args[0], args[1]))
    if kind == "loguniform":
        return float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
    return args[int(rng.integers(0, len(args)))]


def _check_value(name: str, value: Any) -> None:
    if name == "scaling":
        if value not in SCALING_NAMES:
            raise SweepSpecError(f"parameter scaling must be one of {', '.join(SCALING_NAMES)}, got {value!r}")
        return
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SweepSpecError(f"parameter {name} must be a finite number, got {value!r}")


def load_spec(path: str | Path) -> SweepSpec:
    """Load and validate a sweep spec; every run is resolved and checked before returning."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
        doc = tomllib.loads(text)
    except FileNotFoundError:
        raise SweepSpecError(f"sweep spec not found: {p}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepSpecError(f"{p.name}: not valid TOML ({exc})") from None
    unknown = set(doc) - {"sweep", "fixed", "grid", "random"}
    if unknown:
        raise SweepSpecError(f"{p.name}: unknown table(s) {', '.join(sorted(unknown))}")
    head = doc.get("sweep", {})
    bad_head = set(head) - {"name", "seed", "samples"}
    if bad_head:
        raise SweepSpecError(f"{p.name}: unknown [sweep] key(s) {', '.join(sorted(bad_head))}")
    seed, samples = head.get("seed", 0), head.get("samples", 1)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise SweepSpecError(f"{p.name}: sweep seed must be an integer >= 0, got {seed!r}")
    if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
        raise SweepSpecError(f"{p.name}: sweep samples must be an integer >= 1, got {samples!r}")
    fixed, grid, rand = doc.get("fixed", {}), doc.get("grid", {}), doc.get("random", {})
    seen: dict[str, str] = {}
    for table, entries in (("fixed", fixed), ("grid", grid), ("random", rand)):
        for name, value in entries.items():
            if name not in PARAMETERS:
                raise SweepSpecError(f"{p.name}: unknown parameter {name!r} in [{table}]; known: {', '.join(PARAMETERS)}")
            if name in seen:
                raise SweepSpecError(f"{p.name}: parameter {name} is in both [{seen[name]}] and [{table}]")
            seen[name] = table
            if table == "fixed":
                _check_value(name, value)
            elif table == "grid":
                if not isinstance(value, list) or not value:
                    raise SweepSpecError(f"{p.name}: grid parameter {name} needs a non-empty list")
                for v in value:
                    _check_value(name, v)
            else:
                if not isinstance(value, dict) or len(value) != 1 or next(iter(value)) not in DISTRIBUTIONS:
                    raise SweepSpecError(
                        f"{p.name}: random parameter {name} needs one of {', '.join(DISTRIBUTIONS)}, e.g. "
                        f"{{ uniform = [low, high] }}"
                    )
                (kind, args), = value.items()
                if not isinstance(args, list) or (kind != "choice" and len(args) != 2) or not args:
                    raise SweepSpecError(f"{p.name}: random parameter {name}: {kind} needs a list of two numbers")
                if kind != "choice":
                    for v in args:
                        _check_value(name, v)
                    if kind in ("uniform", "loguniform") and not args[0] < args[1]:
                        raise SweepSpecError(f"{p.name}: random parameter {name}: need low < high, got {args}")
                    if kind == "loguniform" and args[0] <= 0:
                        raise SweepSpecError(f"{p.name}: random parameter {name}: loguniform needs low > 0")
                    if kind == "normal" and args[1] < 0:
                        raise SweepSpecError(f"{p.name}: random parameter {name}: normal std must be >= 0")
    spec = SweepSpec(
        name=str(head.get("name", p.stem)), seed=seed, samples=samples, fixed=fixed, grid=grid, random=rand,
        fingerprint=hashlib.sha256(json.dumps(
            {"seed": seed, "samples": samples, "fixed": fixed, "grid": grid, "random": rand}, sort_keys=True
        ).encode()).hexdigest()[:20],
    )
    for run in spec.runs():  # every resolved run must build: impossible values are caught here
        try:
            run.build()
        except SweepSpecError as exc:
            raise SweepSpecError(f"{p.name}: {exc} (run {run.as_dict})") from None
    return spec


def execute_run(config: RunConfig) -> dict[str, Any]:
    """Run one configuration; never raises for a failed parking (the row says why)."""
    import mujoco

    from .. import __version__

    t0 = time.perf_counter()
    scenario, contact, controller, noise = config.build()
    row: dict[str, Any] = {"key": config.key, "seed": config.seed, **config.as_dict}
    try:
        res = run_parking(scenario, contact=contact, controller=controller, sensor_noise=noise)
        summary = res.summary()["robot"]
        assert isinstance(summary, dict)
        feats = {f"robot_{k}": v for k, v in res.robot_features.to_json_dict().items()}
        row.update(feats)
        row.update({
            "gamma": summary["gamma"],
            "failed": bool(res.robot_score.failed),
            "reason": res.robot_score.reason,
            "final_yaw_deg": summary["final_yaw_deg"],
            "final_vx_m_s": summary["final_vx_m_s"],
            "final_vy_m_s": summary["final_vy_m_s"],
            "hand_slip_m": summary["hand_slip_m"],
            "expected_peak_force_n": res.expected_features.peak_force_n,
            "s_max_m": res.s_max_m,
        })
    except PhysicsError as exc:
        row.update({"gamma": None, "failed": True, "reason": f"diverged: {exc}"})
    row.update({"astropark_version": __version__, "mujoco_version": mujoco.__version__,
                "wall_time_s": time.perf_counter() - t0})
    return row


# ----- storage -----------------------------------------------------------------------------


def _parts_dir(out: Path) -> Path:
    return out / "parts"


def stored_keys(out: Path) -> set[str]:
    """Keys of the runs already stored in ``out`` (one complete file each)."""
    d = _parts_dir(out)
    if not d.is_dir():
        return set()
    return {p.name[len("run-"):-len(".parquet")] for p in d.glob("run-*.parquet")}


def write_row(out: Path, row: dict[str, Any]) -> Path:
    """Store one run atomically: write a temporary file, then rename it into place."""
    d = _parts_dir(out)
    d.mkdir(parents=True, exist_ok=True)
    final = d / f"run-{row['key']}.parquet"
    tmp = d / f".tmp-{row['key']}-{os.getpid()}.parquet"
    pd.DataFrame([row]).to_parquet(tmp, index=False)
    os.replace(tmp, final)
    return final


def read_results(out: str | Path) -> pd.DataFrame:
    """All stored runs of a sweep folder, one row per run."""
    files = sorted(_parts_dir(Path(out)).glob("run-*.parquet"))
    if not files:
        raise SweepSpecError(f"no sweep results in {out}")
    return pd.DataFrame.from_records([rec for f in files for rec in pd.read_parquet(f).to_dict("records")])


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Hash of the package's code, assets and data: results of different code are not mixed."""
    import mujoco

    from importlib import resources

    h = hashlib.sha256(mujoco.__version__.encode())
    root = resources.files("astropark")
    with resources.as_file(root) as base:
        for f in sorted(Path(base).rglob("*")):
            if f.is_file() and f.suffix in {".py", ".xml", ".toml", ".csv", ".j2"}:
                h.update(str(f.relative_to(base)).encode())
                h.update(f.read_bytes())
    return h.hexdigest()[:20]


def prepare_output(spec: SweepSpec, out: Path, *, restart: bool) -> None:
    """Create or check ``out``'s manifest; refuse a different spec, or results of different
    code, unless ``restart`` (which discards the stored runs)."""
    out.mkdir(parents=True, exist_ok=True)
    manifest = out / "manifest.json"
    code = code_fingerprint()
    if manifest.exists():
        old = json.loads(manifest.read_text())
        problem = None
        if old.get("fingerprint") != spec.fingerprint:
            problem = f"a different sweep (fingerprint {old.get('fingerprint')}, this spec {spec.fingerprint})"
        elif old.get("code") != code:
            problem = f"results of different code (code {old.get('code')}, now {code})"
        if problem is not None:
            if not restart:
                raise SweepSpecError(f"{out} holds {problem}; use --restart to discard them or choose another --out")
            for f in _parts_dir(out).glob("*.parquet"):
                f.unlink()
    tmp = out / ".manifest.json.tmp"
    tmp.write_text(json.dumps({"name": spec.name, "fingerprint": spec.fingerprint, "seed": spec.seed,
                               "runs": len(spec.runs()), "code": code}, indent=2))
    os.replace(tmp, manifest)


# ----- execution ---------------------------------------------------------------------------


def _backend(cluster: str | None) -> tuple[str, dict[str, Any], Callable[[], None]]:
    """(joblib backend name, its kwargs, cleanup) for ``cluster``."""
    if cluster is None:
        return "loky", {}, lambda: None
    if cluster.startswith("tcp://"):
        from dask.distributed import Client

        client = Client(cluster)
        return "dask", {}, client.close
    if cluster == "ray" or cluster.startswith("ray://"):
        import ray
        from ray.util.joblib import register_ray

        ray.init(address=None if cluster == "ray" else cluster, ignore_reinit_error=True,
                 runtime_env=None, log_to_driver=False)
        register_ray()
        return "ray", {}, ray.shutdown
    raise ParameterError(f"cluster must be tcp://HOST:PORT (Dask), ray://HOST:PORT or ray, got {cluster!r}")


def iter_results(runs: list[RunConfig], *, workers: int, cluster: str | None) -> Iterator[dict[str, Any]]:
    """Execute ``runs`` and yield their rows as they finish."""
    from joblib import Parallel, delayed, parallel_config

    if not runs:
        return
    if workers == 1 and cluster is None:
        for r in runs:
            yield execute_run(r)
        return
    backend, kwargs, cleanup = _backend(cluster)
    try:
        with parallel_config(backend=backend, n_jobs=workers if cluster is None else -1, **kwargs):
            try:
                gen = Parallel(return_as="generator_unordered")(delayed(execute_run)(r) for r in runs)
            except ValueError:
                gen = None  # back end without result streaming (Ray's): run in stored batches
            if gen is not None:
                yield from gen
                return
            batch = max(4 * workers, 8)
            for i in range(0, len(runs), batch):
                yield from Parallel(return_as="list")(delayed(execute_run)(r) for r in runs[i:i + batch])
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
) -> tuple[int, int]:
    """Run the runs of ``spec`` not yet stored in ``out``; return (already stored, run now)."""
    if not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"workers must be an integer >= 1, got {workers!r}")
    out_p = Path(out)
    prepare_output(spec, out_p, restart=restart)
    done = stored_keys(out_p)
    todo = [r for r in spec.runs() if r.key not in done]
    n = 0
    for row in iter_results(todo, workers=workers, cluster=cluster):
        write_row(out_p, row)
        n += 1
        if on_row is not None:
            on_row(row)
    return len(done), n


REASON_KINDS = ("torso touched the wall", "a hand left the wall", "parking distance", "rebound", "did not stop",
                "diverged")


def reason_kind(reason: object) -> str:
    """The kind of a failure reason, without its numbers (for counting)."""
    text = str(reason or "unknown")
    for kind in REASON_KINDS:
        if text.startswith(kind):
            return "travel beyond s_max" if kind == "parking distance" else kind
    return text


#: A run is "at rest" when the torso's final speeds are below these (issue 4's B.4 bar).
REST_SPEED_M_S = 0.01
REST_YAW_DEG = 2.0


def outcome(row: pd.Series | dict[str, Any]) -> str:
    """``parked`` (finite Gamma, at rest: |v_x|, |v_y| < 0.01 m/s, |yaw| < 2 deg),
    ``not at rest`` (finite Gamma but still sliding along the wall or turned), or the
    failure kind."""
    if bool(row["failed"]):
        return reason_kind(row.get("reason"))
    vx, vy, yaw = (abs(float(row.get(k) or 0.0)) for k in ("final_vx_m_s", "final_vy_m_s", "final_yaw_deg"))
    if vx < REST_SPEED_M_S and vy < REST_SPEED_M_S and yaw < REST_YAW_DEG:
        return "parked"
    return "not at rest"


def summarize(df: pd.DataFrame) -> dict[str, Any]:
    """Counts by outcome (parked / not at rest / failure kinds) and Gamma quantiles of parked runs."""
    kinds = df.apply(outcome, axis=1)
    parked = kinds == "parked"
    g = pd.to_numeric(df.loc[parked, "gamma"], errors="coerce").dropna()
    q = {f"q{int(p * 100):02d}": float(g.quantile(p)) for p in (0.05, 0.25, 0.5, 0.75, 0.95)} if len(g) else {}
    counts = kinds.value_counts().to_dict()
    return {"runs": int(len(df)), "parked": int(parked.sum()),
            "not_at_rest": int(counts.pop("not at rest", 0)),
            "failed_by_reason": {str(k): int(v) for k, v in counts.items() if k != "parked"},
            "gamma_quantiles": q}


__all__ = ["PARAMETERS", "RunConfig", "SweepSpec", "SweepSpecError", "execute_run", "load_spec", "read_results",
           "run_sweep", "stored_keys", "summarize"]
