# astropark: `make demo` sets up and runs the main job, `make test` sets up and runs the tests.
# Both create (or reuse) .venv and install the package with its pinned-compatible dependencies.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# The main job needs only the runtime dependencies; the tests add pytest, Dask, Ray, Gymnasium,
# ruff and mypy.
RUNTIME := $(VENV)/.astropark-runtime
STAMP   := $(VENV)/.astropark-test

.PHONY: install test lint typecheck demo bench report system-deps clean

$(VENV)/bin/python:
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "astropark needs Python >= 3.11, found " + sys.version.split()[0])'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(RUNTIME): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e .
	@touch $(RUNTIME)

$(STAMP): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP) $(RUNTIME)

install: $(RUNTIME)

# the tests begin with the linter and the type checker: a style or type error fails them too
test: lint typecheck
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples scripts
	$(BIN)/ruff format --check src tests benchmarks examples scripts

typecheck: $(STAMP)
	$(BIN)/mypy

demo: $(RUNTIME)
	$(BIN)/astropark fit
	@# the main job ends with its verdict line; exit 3 is "parked, quality bar missed" (a result)
	$(BIN)/astropark run --out runs/demo-b1 --force || [ $$? -eq 3 ]

# System packages for offscreen rendering (Mesa EGL/OSMesa) and the report's browser check
# (Chromium). Installed with apt-get when this machine has it and we are root; otherwise a
# clear message, and the features fall back (matplotlib animation) or their tests skip.
SYSTEM_PACKAGES := chromium libgl1-mesa-dri libegl1 libosmesa6
system-deps:
	@if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  missing=""; for p in $(SYSTEM_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	  if [ -n "$$missing" ]; then echo "installing:$$missing"; \
	    (apt-get install -y --no-install-recommends $$missing || (apt-get update && apt-get install -y --no-install-recommends $$missing)) >/dev/null; fi; \
	else echo "system-deps: cannot install $(SYSTEM_PACKAGES) here (needs apt-get as root); animations fall back to matplotlib and the Chromium check is skipped"; fi

report: $(RUNTIME) system-deps
	$(BIN)/astropark report --out runs/report

bench: $(STAMP)
	@for b in benchmarks/*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) build dist src/*.egg-info .pytest_cache .hypothesis
