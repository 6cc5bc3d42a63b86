"""Sweep specs: grids and seeded Monte Carlo over any key of the run configuration.

A sweep spec (TOML) uses the configuration's dotted keys in every table::

    [sweep]
    name = "mc-vx-vy-mass"
    seed = 7                 # master seed: the draws and every run's sensing.seed derive from it
    samples = 200            # Monte Carlo draws (with no [random] table: 1)

    [fixed]                  # values for every run
    scenario.duration_s = 1.0
    expected.scaling = "travel-limited"

    [grid]                   # cartesian product (each draw is run at every grid point)
    contact.mu_s = [0.6, 0.8]

    [random]                 # distributions, drawn with numpy's default_rng(seed)
    scenario.v_x_m_s = { uniform = [0.6, 1.6] }
    scenario.mass_kg = { normal = [80.0, 8.0] }
    # a share of another drawn value, redrawn until it falls within bounds:
    scenario.v_y_m_s = { uniform = [-0.35, 0.35], per = "scenario.v_x_m_s", within = [-0.3, 0.3] }

A ``per`` key multiplies the draw by the same draw's value of another ``[random]`` key (one
without ``per`` itself); ``within = [low, high]`` redraws the value until it lies in that range,
so the draws are uniform over the region the bounds leave (rejection sampling).

Every run is resolved to a complete :class:`~astropark.config.ParkingConfig` before anything
runs (unknown keys and impossible values are rejected, naming the key); its hash is the run's
key. The flat names of earlier versions (``mu_s``, ``v_x_m_s``) are not accepted: the error
names the dotted key to use instead.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..config import ParkingConfig, flatten
from ..config.tree import read_toml_file, toml_value
from ..errors import AstroparkError, ParameterError


class SweepSpecError(AstroparkError, ValueError):
    """A sweep spec is malformed or names an unknown or impossible parameter."""


DISTRIBUTIONS = ("uniform", "normal", "loguniform", "choice")
#: Keys that modify a distribution: scale by another drawn key, redraw until within bounds.
MODIFIERS = ("per", "within")
#: Redraws allowed for ``within`` before the spec is called impossible.
_MAX_REDRAWS = 1000

#: Flat parameter names of earlier versions -> the dotted key that replaces each.
FORMER_NAMES = {
    "mass_kg": "scenario.mass_kg",
    "v_x_m_s": "scenario.v_x_m_s",
    "v_y_m_s": "scenario.v_y_m_s",
    "yaw_rad": "scenario.yaw_rad",
    "duration_s": "scenario.duration_s",
    "timestep_s": "physics.timestep_s",
    "control_period_s": "controller.control_period_s",
    "scaling": "expected.scaling",
    "mu_s": "contact.mu_s",
    "mu_k": "contact.mu_k",
    "contact_k_n_per_m_e": "contact.k_n_per_m_e",
    "contact_exponent": "contact.exponent",
    "contact_c_max_n_s_per_m": "contact.c_max_n_s_per_m",
    "contact_depth_m": "contact.depth_m",
    "v_stiction_m_s": "contact.v_stiction_m_s",
    "v_friction_m_s": "contact.v_friction_m_s",
    "velocity_noise_m_s": "sensing.velocity_noise_m_s",
    "position_noise_m": "sensing.position_noise_m",
    "angle_noise_rad": "sensing.angle_noise_rad",
    "angular_rate_noise_rad_s": "sensing.angular_rate_noise_rad_s",
}
SEED_KEY = "sensing.seed"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: its tables by dotted key, and a fingerprint of their content."""

    name: str
    seed: int
    samples: int
    fixed: dict[str, Any]
    grid: dict[str, list[Any]]
    random: dict[str, dict[str, list[Any]]]
    fingerprint: str

    def to_toml(self) -> str:
        """The spec as a file :func:`load_spec` reads back to an equal spec."""
        lines = ["[sweep]", f"name = {toml_value(self.name)}", f"seed = {self.seed}", f"samples = {self.samples}"]
        for table, entries in (("fixed", self.fixed), ("grid", self.grid), ("random", self.random)):
            if entries:
                lines += ["", f"[{table}]", *(f"{k} = {toml_value(v)}" for k, v in sorted(entries.items()))]
        return "\n".join(lines) + "\n"

    def with_samples(self, samples: int) -> SweepSpec:
        """The same spec with ``samples`` draws (its first draws are this spec's first draws:
        the draws and the seeds come from the same streams in the same order)."""
        tables: dict[str, Any] = {
            "sweep": {"name": self.name, "seed": self.seed, "samples": samples},
            "fixed": dict(self.fixed),
            "grid": dict(self.grid),
        }
        if self.random:
            tables["random"] = {k: dict(v) for k, v in self.random.items()}
        return spec_from_tables(tables, source=f"{self.name} ({samples} samples)", stem=self.name)

    def runs(self, base: ParkingConfig | None = None) -> list[ParkingConfig]:
        """Every run's configuration, in a fixed order (draw-major, then grid points).

        Each run gets its own ``sensing.seed`` derived from the master seed, unless the spec
        sets ``sensing.seed`` itself.
        """
        root = base or ParkingConfig()
        rng = np.random.default_rng(self.seed)
        n_draws = self.samples if self.random else 1
        draws = [self._one_draw(rng) for _ in range(n_draws)]
        grid_names = sorted(self.grid)
        points = list(itertools.product(*(self.grid[n] for n in grid_names))) or [()]
        seeds = np.random.default_rng([self.seed, 1]).integers(0, 2**31 - 1, size=n_draws * len(points))
        out = []
        k = 0
        for d in draws:
            for pt in points:
                values = dict(self.fixed) | dict(zip(grid_names, pt, strict=False)) | d
                if SEED_KEY not in values:
                    values[SEED_KEY] = int(seeds[k])
                out.append(root.replace(values))
                k += 1
        return out

    def _one_draw(self, rng: np.random.Generator) -> dict[str, Any]:
        """One draw of every ``[random]`` key: the plain ones in name order, then those ``per``
        another key (each redrawn until it is ``within`` its bounds)."""
        plain = sorted(n for n in self.random if "per" not in self.random[n])
        scaled = sorted(n for n in self.random if "per" in self.random[n])
        out: dict[str, Any] = {}
        for name in (*plain, *scaled):
            entry = self.random[name]
            kind = next(k for k in entry if k in DISTRIBUTIONS)
            factor = float(out[str(entry["per"])]) if "per" in entry else 1.0
            low, high = entry.get("within", (-math.inf, math.inf))
            for _ in range(_MAX_REDRAWS):
                value = _draw(rng, kind, entry[kind])
                value = value * factor if "per" in entry else value
                if low <= value <= high:
                    break
            else:
                raise SweepSpecError(f"[random] {name}: no draw within {[low, high]} in {_MAX_REDRAWS} tries")
            out[name] = value
        return out


def _draw(rng: np.random.Generator, kind: str, args: list[Any]) -> Any:
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if kind == "normal":
        return float(rng.normal(args[0], args[1]))
    if kind == "loguniform":
        return float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
    return args[int(rng.integers(0, len(args)))]


def _number(name: str, value: Any, where: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SweepSpecError(f"{where}: {name} needs finite numbers, got {value!r}")


def _flat_table(table: str, entries: Any, where: str) -> dict[str, Any]:
    if not isinstance(entries, dict):
        raise SweepSpecError(f"{where}: [{table}] must be a table")
    for key in entries:
        if key in FORMER_NAMES:
            raise SweepSpecError(f"{where}: [{table}] {key!r} is a former name; use {FORMER_NAMES[key]!r}")
    try:
        flat = flatten(entries)
        for key in flat:
            ParkingConfig().get(key)  # names the unknown key and lists its section's keys
    except ParameterError as exc:
        raise SweepSpecError(f"{where}: [{table}] {exc}") from None
    return flat


#: Built-in sweep specs by name (``astropark/experiments/sweeps/NAME.toml``).
BUILTIN_SWEEPS = ("envelope", "compare-ideal")


def builtin_spec_path(name: str) -> Path:
    """The file of the built-in sweep spec ``name``."""
    from importlib import resources

    with resources.as_file(resources.files("astropark.experiments").joinpath("sweeps", f"{name}.toml")) as p:
        return Path(p)


def load_spec(path: str | Path, base: ParkingConfig | None = None) -> SweepSpec:
    """Load and validate a sweep spec (a file, or a built-in name such as ``envelope``); every
    resolved run is checked before returning."""
    p = builtin_spec_path(str(path)) if str(path) in BUILTIN_SWEEPS and not Path(path).exists() else Path(path)
    return spec_from_tables(read_toml_file(p, "sweep spec", SweepSpecError), source=p.name, stem=p.stem, base=base)


def spec_from_tables(
    doc: dict[str, Any], *, source: str = "sweep spec", stem: str = "sweep", base: ParkingConfig | None = None
) -> SweepSpec:
    """A validated spec from its tables (``sweep``, ``fixed``, ``grid``, ``random``), as a spec
    file holds them, with dotted or nested keys; ``source`` names it in errors, ``stem`` is the
    name when ``[sweep]`` gives none. Every resolved run is checked before returning."""
    unknown = set(doc) - {"sweep", "fixed", "grid", "random"}
    if unknown:
        raise SweepSpecError(f"{source}: unknown table(s) {', '.join(sorted(unknown))}")
    head = doc.get("sweep", {})
    bad_head = set(head) - {"name", "seed", "samples"}
    if bad_head:
        raise SweepSpecError(f"{source}: unknown [sweep] key(s) {', '.join(sorted(bad_head))}")
    seed, samples = head.get("seed", 0), head.get("samples", 1)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise SweepSpecError(f"{source}: sweep seed must be an integer >= 0, got {seed!r}")
    if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
        raise SweepSpecError(f"{source}: sweep samples must be an integer >= 1, got {samples!r}")
    fixed = _flat_table("fixed", doc.get("fixed", {}), source)
    grid = _flat_table("grid", doc.get("grid", {}), source)
    rand = _flat_table("random", doc.get("random", {}), source)
    seen: dict[str, str] = {}
    for table, entries in (("fixed", fixed), ("grid", grid), ("random", rand)):
        for name in entries:
            if name in seen:
                raise SweepSpecError(f"{source}: {name} is in both [{seen[name]}] and [{table}]")
            seen[name] = table
    for name, values in grid.items():
        if not isinstance(values, list) or not values:
            raise SweepSpecError(f"{source}: [grid] {name} needs a non-empty list")
    for name, value in rand.items():
        where = f"{source}: [random] {name}"
        kinds = [k for k in value if k in DISTRIBUTIONS] if isinstance(value, dict) else []
        if len(kinds) != 1:
            raise SweepSpecError(f"{where} needs one of {', '.join(DISTRIBUTIONS)}, e.g. {{ uniform = [low, high] }}")
        extra = set(value) - {kinds[0], *MODIFIERS}
        if extra:
            raise SweepSpecError(
                f"{where}: unknown key(s) {', '.join(sorted(extra))} (allowed: {', '.join(MODIFIERS)})"
            )
        kind, args = kinds[0], value[kinds[0]]
        if "per" in value:
            other = value["per"]
            if other not in rand or "per" in rand[other]:
                raise SweepSpecError(f"{where}: per must name another [random] key without per, got {other!r}")
            if kind == "choice":
                raise SweepSpecError(f"{where}: per needs a numeric distribution, not choice")
        if "within" in value:
            bounds = value["within"]
            if not isinstance(bounds, list) or len(bounds) != 2:
                raise SweepSpecError(f"{where}: within needs [low, high]")
            for v in bounds:
                _number(name, v, where)
            if not bounds[0] < bounds[1]:
                raise SweepSpecError(f"{where}: within needs low < high, got {bounds}")
        if not isinstance(args, list) or not args or (kind != "choice" and len(args) != 2):
            raise SweepSpecError(
                f"{where}: {kind} needs a list of two numbers"
                if kind != "choice"
                else f"{where}: choice needs a non-empty list"
            )
        if kind != "choice":
            for v in args:
                _number(name, v, where)
            if kind in ("uniform", "loguniform") and not args[0] < args[1]:
                raise SweepSpecError(f"{where}: need low < high, got {args}")
            if kind == "loguniform" and args[0] <= 0:
                raise SweepSpecError(f"{where}: loguniform needs low > 0")
            if kind == "normal" and args[1] < 0:
                raise SweepSpecError(f"{where}: normal std must be >= 0")
    spec = SweepSpec(
        name=str(head.get("name", stem)),
        seed=seed,
        samples=samples,
        fixed=fixed,
        grid=grid,
        random=rand,
        fingerprint=hashlib.sha256(
            json.dumps(
                {"seed": seed, "samples": samples, "fixed": fixed, "grid": grid, "random": rand}, sort_keys=True
            ).encode()
        ).hexdigest()[:20],
    )
    try:
        spec.runs(base)  # every resolved run must be a valid configuration
    except SweepSpecError as exc:
        raise SweepSpecError(f"{source}: {exc}") from None
    except ParameterError as exc:
        raise SweepSpecError(f"{source}: impossible run configuration: {exc}") from None
    return spec
