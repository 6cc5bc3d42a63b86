"""Sweep storage: one Parquet file per run, written atomically, and the folder's manifest.

A run is stored whole or not at all (a temporary name renamed into place), so a killed sweep
resumes with nothing lost or duplicated. ``manifest.json`` records the spec's fingerprint and a
code fingerprint, so results of a different spec or different code are not mixed.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import re
from functools import lru_cache
from importlib import resources
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .sweep_spec import SweepSpec, SweepSpecError


def _parts_dir(out: Path) -> Path:
    return out / "parts"


def stored_keys(out: Path) -> set[str]:
    """Keys of the runs already stored in ``out`` (one complete file each)."""
    d = _parts_dir(out)
    if not d.is_dir():
        return set()
    return {p.name[len("run-") : -len(".parquet")] for p in d.glob("run-*.parquet")}


def write_row(out: Path, row: dict[str, Any]) -> Path:
    """Store one run atomically: write a temporary file, then rename it into place."""
    d = _parts_dir(out)
    d.mkdir(parents=True, exist_ok=True)
    final = d / f"run-{row['key']}.parquet"
    tmp = d / f".tmp-{row['key']}-{os.getpid()}.parquet"
    pq.write_table(pa.Table.from_pylist([row]), tmp)  # pyarrow directly: 4x faster than via pandas
    os.replace(tmp, final)
    return final


def read_results(out: str | Path) -> pd.DataFrame:
    """All stored runs of a sweep folder, one row per run."""
    files = sorted(_parts_dir(Path(out)).glob("run-*.parquet"))
    if not files:
        raise SweepSpecError(f"no sweep results in {out}")
    return pd.DataFrame.from_records([rec for f in files for rec in pd.read_parquet(f).to_dict("records")])


#: The parts of the package whose code decides a run's result (reporting, the CLI and the
#: templates do not).
RESULT_CODE = (
    "config",
    "trials",
    "metrics",
    "expected",
    "control",
    "simulation",
    "constants.py",
    "errors.py",
    "experiments/parking.py",
    "experiments/sweep.py",
)


def _code_text(path: Path) -> bytes:
    """What of a file can change a result: Python without comments and docstrings (its AST),
    XML without comments, data as is."""
    if path.suffix == ".py":
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            body = getattr(node, "body", None)
            if (
                isinstance(body, list)
                and body
                and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                body[:] = body[1:] or [ast.Pass()]
        return ast.dump(tree).encode()
    if path.suffix == ".xml":
        return re.sub(rb"<!--.*?-->", b"", path.read_bytes(), flags=re.S)
    return path.read_bytes()


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Hash of the code, assets and data that decide a run's result (:data:`RESULT_CODE`):
    results of different code are not mixed, and an edit to a comment, a docstring, the report
    or the CLI does not throw stored runs away."""
    h = hashlib.sha256(version("mujoco").encode())
    root = resources.files("astropark")
    with resources.as_file(root) as base:
        base = Path(base)
        for f in sorted(base.rglob("*")):
            rel = f.relative_to(base).as_posix()
            if f.is_file() and f.suffix in {".py", ".xml", ".csv"} and rel.startswith(RESULT_CODE):
                h.update(rel.encode())
                h.update(_code_text(f))
    return h.hexdigest()[:20]


def prepare_output(spec: SweepSpec, out: Path, *, restart: bool, keys: set[str] | None = None) -> None:
    """Create or check ``out``'s manifest.

    A changed spec whose runs include every stored run (e.g. more ``samples``) keeps them; a spec
    that would leave stored runs outside it, or results of different code, is refused unless
    ``restart`` (which discards the stored runs). ``keys`` are the spec's run keys.
    """
    out.mkdir(parents=True, exist_ok=True)
    manifest = out / "manifest.json"
    code = code_fingerprint()
    spec_keys = keys if keys is not None else {r.hash for r in spec.runs()}
    if manifest.exists():
        old = json.loads(manifest.read_text())
        problem = None
        foreign = stored_keys(out) - spec_keys
        if old.get("code") != code:
            problem = f"results of different code (code {old.get('code')}, now {code})"
        elif old.get("fingerprint") != spec.fingerprint and foreign:
            problem = (
                f"a different sweep ({len(foreign)} stored runs are not runs of this spec; fingerprint "
                f"{old.get('fingerprint')}, this spec {spec.fingerprint})"
            )
        if problem is not None:
            if not restart:
                raise SweepSpecError(f"{out} holds {problem}; use --restart to discard them or choose another --out")
            for f in _parts_dir(out).glob("*.parquet"):
                f.unlink()
    tmp = out / ".manifest.json.tmp"
    tmp.write_text(
        json.dumps(
            {
                "name": spec.name,
                "fingerprint": spec.fingerprint,
                "seed": spec.seed,
                "runs": len(spec_keys),
                "code": code,
            },
            indent=2,
        )
    )
    os.replace(tmp, manifest)
