# The README's whole set-up: `make reproduce` (the main job) and `make test`.
# Both create the virtual environment .venv/ on first use and reuse it afterwards.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: reproduce test lint bench docs docs-html docs-results notebooks .venv

.venv: $(STAMP)

# Reinstalled only when the project's dependencies change.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,bench,docs,notebooks]'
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

# The documentation site (docs/): built into DOCS_OUT and served on 127.0.0.1:DOCS_PORT. Its
# tutorial pages are the notebooks executed against DOCS_RESULTS: by default a quick results
# tree made once into docs/_build/results/ (about two minutes); `make docs DOCS_RESULTS=results`
# uses your own.
DOCS_OUT ?= docs/_build/html
DOCS_RESULTS ?= docs/_build/results
DOCS_PORT ?= 8000
# The small study the tutorials are executed against (the same as the tests' results tree).
QUICK_NARROWING := --planners astar,jps,improved-hybrid-astar,ompl-rrtconnect --max-queries 1 --runs 1

docs: $(STAMP) docs-results
	$(MAKE) docs-html STUDY_RESULTS=$(abspath $(DOCS_RESULTS))
	@echo "make docs: serving $(DOCS_OUT) on http://127.0.0.1:$(DOCS_PORT)/ (Ctrl-C stops it)"
	$(PY) -m http.server --bind 127.0.0.1 --directory $(DOCS_OUT) $(DOCS_PORT)

# The build alone, with warnings as errors (the tests run this target): needs STUDY_RESULTS.
docs-html:
	$(PY) -m sphinx -b html -n -W --keep-going -j auto -q docs $(DOCS_OUT)

docs-results: $(STAMP)
	@test -f $(DOCS_RESULTS)/paper/report.md || $(VENV)/bin/study reproduce --quick --out $(DOCS_RESULTS)/paper
	@test -f $(DOCS_RESULTS)/movingai/runs.parquet || $(VENV)/bin/study run movingai $(QUICK_NARROWING) --resume --out $(DOCS_RESULTS)/movingai
	@test -f $(DOCS_RESULTS)/indoor/runs.parquet || $(VENV)/bin/study run indoor $(QUICK_NARROWING) --resume --out $(DOCS_RESULTS)/indoor

# JupyterLab over notebooks/ on 127.0.0.1:NOTEBOOKS_PORT; the notebooks read results/ (or
# STUDY_RESULTS). It prints the URL with its access token; Ctrl-C stops it. As root (CI, a
# container) JupyterLab must be told that this is meant.
NOTEBOOKS_PORT ?= 8889
AS_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)

notebooks: $(STAMP)
	$(VENV)/bin/jupyter lab --ip 127.0.0.1 --port $(NOTEBOOKS_PORT) --no-browser $(AS_ROOT) \
		--notebook-dir notebooks
