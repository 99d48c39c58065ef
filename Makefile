# The README's whole set-up: `make reproduce` (the main job) and `make test`.
# Both create the virtual environment .venv/ on first use and reuse it afterwards.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: reproduce test lint bench .venv

.venv: $(STAMP)

# Reinstalled only when the project's dependencies change.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $(STAMP)

# The paper experiment (8 min on 2 cores): results/paper/ with Table II, figures and report.
reproduce: $(STAMP)
	$(VENV)/bin/study reproduce

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

# The suite on TEST_WORKERS processes (pytest-xdist); `make test TEST_WORKERS=0` runs it in one.
TEST_WORKERS ?= 2

test: lint
	@command -v chromium >/dev/null || command -v chromium-browser >/dev/null || echo "make test: chromium is not installed: the browser checks of report.html and Planner Arena are skipped (apt-get install -y chromium)"
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadgroup

# Speed against the peer libraries (benchmarks/README.md); the study never imports benchmarks/.
bench: $(STAMP)
	$(PY) -m benchmarks.peer_speed
