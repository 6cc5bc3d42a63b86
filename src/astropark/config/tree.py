"""`ParkingConfig`: the one description of a run, with dotted keys, TOML and a hash.

The tree has nine sections (see :mod:`astropark.config.sections`); every key is
``section.field`` with the unit in the field name (``scenario.mass_kg``,
``physics.timestep_s``). The same dotted names are used by ``astropark run --set``, study
cases, sweep specs and ``summary.json``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import tomllib
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from ..errors import ParameterError, require_whole_multiple
from .actuators import ActuatorConfig
from .sections import (
    ContactParams,
    ControllerConfig,
    ExpectedConfig,
    PhysicsConfig,
    RobotConfig,
    ScenarioConfig,
    SensingConfig,
)
from .touchdown import TouchdownConfig

#: Section name -> its dataclass, in the order they are printed.
SECTIONS: dict[str, type] = {
    "scenario": ScenarioConfig,
    "robot": RobotConfig,
    "actuators": ActuatorConfig,
    "contact": ContactParams,
    "controller": ControllerConfig,
    "touchdown": TouchdownConfig,
    "sensing": SensingConfig,
    "expected": ExpectedConfig,
    "physics": PhysicsConfig,
}


class ConfigError(ParameterError):
    """An unknown configuration key or a value of the wrong kind; the message names the key."""


@cache
def _field_types(section: str) -> dict[str, Any]:
    hints = typing.get_type_hints(SECTIONS[section])
    return {f.name: hints[f.name] for f in dataclasses.fields(SECTIONS[section])}


def keys() -> tuple[str, ...]:
    """Every dotted key of the tree, in print order."""
    return tuple(f"{s}.{name}" for s in SECTIONS for name in _field_types(s))


def _split(key: str) -> tuple[str, str]:
    section, _, name = key.partition(".")
    if section not in SECTIONS:
        raise ConfigError(f"unknown configuration key {key!r}: sections are {', '.join(SECTIONS)}")
    if name not in _field_types(section):
        raise ConfigError(f"unknown configuration key {key!r}; {section} keys: {', '.join(_field_types(section))}")
    return section, name


def _kind(tp: Any) -> tuple[type, bool]:
    """(base type, optional) of a field annotation such as ``float | None``."""
    args = typing.get_args(tp)
    if args:
        base = next(a for a in args if a is not type(None))
        return base, type(None) in args
    return tp, False


def coerce(key: str, value: Any) -> Any:
    """``value`` as the type of ``key``: TOML/JSON values, or strings from the command line."""
    section, name = _split(key)
    base, optional = _kind(_field_types(section)[name])
    if value is None or (optional and isinstance(value, str) and value.strip().lower() in ("", "none", "null")):
        if optional:
            return None
        raise ConfigError(f"{key} cannot be unset")
    if isinstance(value, str) and base is not str:
        text = value.strip()
        try:
            if base is bool:
                if text.lower() not in ("true", "false"):
                    raise ValueError
                return text.lower() == "true"
            return base(text)
        except ValueError:
            raise ConfigError(f"{key} must be {_describe(base)}, got {value!r}") from None
    if base is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if base is str and isinstance(value, Path):
        return str(value)
    ok = isinstance(value, base) and (base is bool or not isinstance(value, bool))
    if not ok:
        raise ConfigError(f"{key} must be {_describe(base)}, got {value!r}")
    return value


def _describe(base: type) -> str:
    return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[base]


def flatten(doc: Mapping[str, Any]) -> dict[str, Any]:
    """Nested ``{section: {field: value}}`` and/or dotted ``{"section.field": value}`` -> dotted."""
    out: dict[str, Any] = {}
    for k, v in doc.items():
        if "." in k:
            out[k] = v
        elif isinstance(v, Mapping):
            if k not in SECTIONS:
                raise ConfigError(f"unknown configuration section {k!r}: sections are {', '.join(SECTIONS)}")
            for name, value in v.items():
                out[f"{k}.{name}"] = value
        else:
            raise ConfigError(f"unknown configuration key {k!r}: keys are section.field, e.g. scenario.mass_kg")
    return out


def read_text_file(path: Path, what: str, error: type[Exception]) -> str:
    """A UTF-8 file's text; a missing or unreadable file raises ``error`` naming ``what``."""
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{what} not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(f"cannot read {what} {path}: {exc}") from None


def parse_toml(text: str, source: str, error: type[Exception]) -> dict[str, Any]:
    """TOML text as a dict; invalid TOML raises ``error`` naming ``source``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{source}: not valid TOML ({exc})") from None


def read_toml_file(path: Path, what: str, error: type[Exception]) -> dict[str, Any]:
    """:func:`read_text_file` then :func:`parse_toml`: the one way the package reads TOML files."""
    return parse_toml(read_text_file(path, what, error), path.name, error)


@dataclass(frozen=True)
class ParkingConfig:
    """Everything that defines one parking run (SI units; see :func:`keys` for the names).

    Build it from defaults, :meth:`from_dict`, :meth:`from_toml` or :meth:`from_file`, change it
    with :meth:`replace` (dotted keys), and save it with :meth:`to_toml`. Two equal
    configurations have the same :attr:`hash`, and give bit-identical runs.
    """

    scenario: ScenarioConfig = field(default_factory=ScenarioConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    actuators: ActuatorConfig = field(default_factory=ActuatorConfig)
    contact: ContactParams = field(default_factory=ContactParams)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    touchdown: TouchdownConfig = field(default_factory=TouchdownConfig)
    sensing: SensingConfig = field(default_factory=SensingConfig)
    expected: ExpectedConfig = field(default_factory=ExpectedConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)

    def __post_init__(self) -> None:
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ConfigError(f"section {name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}")
        require_whole_multiple(
            "controller.control_period_s",
            self.controller.control_period_s,
            self.physics.step_s,
            "physics.timestep_s",
        )
        self.scenario.require_in_plane(self.robot.model)  # refused before any work
        if self.controller.grasp != "none" and self.robot.model != "spatial":
            raise ConfigError(
                f"controller.grasp = {self.controller.grasp!r} needs robot.model = 'spatial' (a planar robot's hands "
                "meet a flat wall)"
            )

    # ----- access -------------------------------------------------------------------------

    def get(self, key: str) -> Any:
        """The value at a dotted key."""
        section, name = _split(key)
        return getattr(getattr(self, section), name)

    def replace(self, changes: Mapping[str, Any] | None = None, /, **dotted: Any) -> ParkingConfig:
        """A copy with values changed by dotted key (``{"scenario.mass_kg": 60.0}``), validated.

        Keyword arguments use ``__`` for the dot: ``replace(scenario__mass_kg=60.0)``.
        """
        merged = dict(changes or {}) | {k.replace("__", "."): v for k, v in dotted.items()}
        by_section: dict[str, dict[str, Any]] = {}
        for key, value in flatten(merged).items():
            section, name = _split(key)
            by_section.setdefault(section, {})[name] = coerce(key, value)
        sections = {s: getattr(self, s) for s in SECTIONS}
        for s, values in by_section.items():
            sections[s] = dataclasses.replace(sections[s], **values)
        return ParkingConfig(**sections)

    # ----- dicts, TOML, JSON --------------------------------------------------------------

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Nested ``{section: {field: value}}`` with every value (``None`` where unset)."""
        return {s: {name: getattr(getattr(self, s), name) for name in _field_types(s)} for s in SECTIONS}

    def to_flat_dict(self) -> dict[str, Any]:
        """``{"section.field": value}`` for every key."""
        return {f"{s}.{k}": v for s, d in self.to_dict().items() for k, v in d.items()}

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> ParkingConfig:
        """From a nested or dotted mapping of overrides (missing keys keep their defaults)."""
        return cls().replace(doc)

    def to_toml(self) -> str:
        """The whole tree as TOML; an unset optional value is a comment."""
        lines: list[str] = []
        for s, values in self.to_dict().items():
            lines.append(f"[{s}]")
            for name, value in values.items():
                if value is None:
                    lines.append(f"# {name} = (unset: {_UNSET_NOTE.get(f'{s}.{name}', 'default')})")
                else:
                    lines.append(f"{name} = {toml_value(value)}")
            lines.append("")
        return "\n".join(lines)

    @classmethod
    def from_toml(cls, text: str, *, source: str = "configuration") -> ParkingConfig:
        """From TOML text (tables named as the sections, or dotted keys)."""
        return cls.from_dict(parse_toml(text, source, ConfigError))

    @classmethod
    def from_file(cls, path: str | Path) -> ParkingConfig:
        """From a ``.toml`` file, or a run's ``summary.json`` (its ``config`` object)."""
        p = Path(path)
        if p.is_dir() and (p / "summary.json").is_file():
            p = p / "summary.json"
        text = read_text_file(p, "configuration file", ConfigError)
        if p.suffix.lower() == ".json":
            try:
                doc = json.loads(text)
            except json.JSONDecodeError as exc:
                raise ConfigError(f"{p.name}: not valid JSON ({exc})") from None
            if isinstance(doc, dict) and isinstance(doc.get("config"), dict):
                doc = doc["config"]
            if not isinstance(doc, dict):
                raise ConfigError(f"{p.name}: needs a JSON object of configuration sections")
            return cls.from_dict(doc)
        return cls.from_toml(text, source=p.name)

    @property
    def hash(self) -> str:
        """Short SHA-256 of the whole tree: equal configurations, equal hashes."""
        blob = json.dumps(self.to_dict(), sort_keys=True, allow_nan=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:20]


_UNSET_NOTE = {
    "robot.upper_arm_m": "as in the MJCF",
    "robot.forearm_m": "as in the MJCF",
    "robot.hand_m": "as in the MJCF",
    "robot.elbow_limit_rad": "the MJCF's elbow joint range",
    "robot.wrist_stiffness_n_m_per_rad": "the MJCF's wrist stiffness",
    "robot.wrist_damping_n_m_s_per_rad": "the MJCF's wrist damping",
    "expected.human_mass_kg": "the trial file's mass_kg",
}


def toml_value(value: Any) -> str:
    """``value`` as a TOML value: booleans, numbers (nan and inf too), strings (escaped), lists
    and inline tables of them."""
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    return json.dumps(str(value))
