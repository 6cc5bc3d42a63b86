"""Sweep storage: one Parquet file per run, written atomically, and the folder's manifest.

A run is stored whole or not at all (a temporary name renamed into place), so a killed sweep
resumes with nothing lost or duplicated. ``manifest.json`` records the spec's fingerprint and a
code fingerprint, so results of a different spec or different code are not mixed.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from importlib import resources
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pandas as pd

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
    h = hashlib.sha256(version("mujoco").encode())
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
    tmp.write_text(
        json.dumps(
            {
                "name": spec.name,
                "fingerprint": spec.fingerprint,
                "seed": spec.seed,
                "runs": len(spec.runs()),
                "code": code,
            },
            indent=2,
        )
    )
    os.replace(tmp, manifest)
