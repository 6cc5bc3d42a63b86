"""The stiction-speed study (astropark.experiments.stiction_study): one JSON line per row."""

from __future__ import annotations

import json

from astropark.experiments.stiction_study import stiction_study

if __name__ == "__main__":
    for row in stiction_study():
        print(json.dumps(row))
