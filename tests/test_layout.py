"""The package layout is the architecture: which stage may import what."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import astropark

ROOT = Path(astropark.__file__).parent
SUBPACKAGES = (
    "config",
    "trials",
    "metrics",
    "expected",
    "control",
    "simulation",
    "experiments",
    "reporting",
    "envs",
    "cli",
)
#: Stage -> the astropark stages it may import (besides errors and constants).
ALLOWED = {
    "config": set(),
    "trials": set(),
    "metrics": {"trials"},
    "expected": {"trials", "metrics", "config"},
    "control": {"config", "expected"},
    "simulation": {"config", "control", "metrics", "trials"},
    "experiments": {"config", "trials", "metrics", "expected", "control", "simulation"},
    "reporting": {"config", "trials", "metrics", "expected", "control", "simulation", "experiments"},
    "envs": {"config", "control", "metrics", "simulation", "experiments"},
    "cli": set(SUBPACKAGES),
}


def _imports(path: Path) -> set[str]:
    """Absolute names imported by a module (relative imports resolved against the package)."""
    rel = path.relative_to(ROOT.parent).with_suffix("")
    package = list(rel.parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                out.add(".".join(base + ([node.module] if node.module else [])))
            elif node.module:
                out.add(node.module)
    return out


def _modules():
    return sorted(p for p in ROOT.rglob("*.py"))


def test_only_simulation_and_reporting_import_mujoco():
    offenders = [
        str(p.relative_to(ROOT))
        for p in _modules()
        if any(n == "mujoco" or n.startswith("mujoco.") for n in _imports(p))
        and p.relative_to(ROOT).parts[0] not in ("simulation", "reporting")
    ]
    assert offenders == []


@pytest.mark.parametrize("stage", SUBPACKAGES)
def test_stages_import_only_what_their_docstring_allows(stage):
    bad = []
    for p in (ROOT / stage).rglob("*.py"):
        for name in _imports(p):
            parts = name.split(".")
            internal = parts[0] == "astropark" and len(parts) > 1 and parts[1] in SUBPACKAGES
            if internal and parts[1] != stage and parts[1] not in ALLOWED[stage]:
                bad.append(f"{p.relative_to(ROOT)} imports {name}")
    assert bad == []


@pytest.mark.parametrize("stage", SUBPACKAGES)
def test_every_stage_says_what_it_holds_and_may_import(stage):
    doc = importlib.import_module(f"astropark.{stage}").__doc__ or ""
    assert len(doc) > 40
    assert "May import" in doc


def test_tests_mirror_the_layout():
    tests = Path(__file__).parent
    for stage in SUBPACKAGES:
        assert list((tests / stage).glob("test_*.py")), f"no tests/{stage}/test_*.py"
