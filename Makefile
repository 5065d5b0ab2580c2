# The single entry point of the project. `make help` lists the targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# Python's byte-compiled files go to build/pycache, not beside the sources and not nowhere: with
# PYTHONDONTWRITEBYTECODE set, every process (each test worker, kernel, builder) compiled the
# engine and rewrote the tests' asserts again. Set for every target, pip's install included, so
# the dependencies' files are compiled there once, at install (the venv holds none); after make
# clean the first run compiles them again. The kernels and the processes the tests start inherit it.
export PYTHONPYCACHEPREFIX := $(CURDIR)/build/pycache
unexport PYTHONDONTWRITEBYTECODE

.DEFAULT_GOAL := help

help: ## List the targets
	@awk 'BEGIN {FS = ":.*## "} /^[a-z-]+:.*## / {printf "  make %-9s %s\n", $$1, $$2}' $(MAKEFILE_LIST)

$(STAMP): requirements.txt pyproject.toml
	@echo "==> creating $(VENV) and installing the pinned dependencies"
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	@$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $@

venv: $(STAMP) ## Create the virtual environment with the pinned dependencies

# The tests run on TEST_JOBS processes (pytest-xdist): the tests that share a module's fixture
# (a site built for the module) on one of them, the real site built once for all, the builds
# handed out first (tests/conftest.py). TEST_JOBS=0 runs them in this process.
TEST_JOBS ?= 2
XDIST = $(if $(filter-out 0,$(TEST_JOBS)),-n $(TEST_JOBS) --dist loadgroup --no-loadscope-reorder)

test: $(STAMP) ## Run every test (engine, CLI, literate sources, site, browser) on TEST_JOBS=2 processes (TEST_ARGS=-x ...)
	$(PY) -m pytest $(XDIST) $(TEST_ARGS)

test-fast: $(STAMP) ## The edit-test loop: every test not marked slow (engine, CLI, reading, security, doctests), about a minute
	$(PY) -m pytest -m "not slow" $(XDIST) $(TEST_ARGS)

bench: $(STAMP) ## Time the engine (n-mass chains vs sympy.physics.mechanics) and the report build (BENCH_ARGS=--no-report ...)
	$(PY) tools/bench.py $(BENCH_ARGS)

SITE_ENGINE ?= mkdocs
report: $(STAMP) ## Build the bilingual site into site/ (runs derivations/*.py, cached; REPORT_ARGS=--force ..., SITE_ENGINE=properdocs)
	$(PY) tools/build_report.py --engine $(SITE_ENGINE) $(REPORT_ARGS)

PORT ?= 8000
pdf: report ## Print the whole report to report-es.pdf and report-en.pdf (needs Debian's chromium)
	$(PY) tools/make_pdf.py

serve: $(STAMP) ## Live preview at http://127.0.0.1:8000/: rebuilds what an edit changed and reloads the page (PORT=8080)
	$(PY) -m mdof.report.serve --port $(PORT) --engine $(SITE_ENGINE) $(REPORT_ARGS)

LANG_NEW ?= es
new: $(STAMP) ## Start a new system: make new NAME=my_system [LANG_NEW=en] writes derivations/systems/NAME.yaml
	@test -n "$(NAME)" || { echo "make new: give the system's name, e.g. make new NAME=my_system"; exit 2; }
	$(PY) -m mdof new "$(NAME)" --lang $(LANG_NEW)

clean: ## Remove generated files (site, build, figures); keeps the virtual environment
	rm -rf site build figures/*/ 

.PHONY: help venv test test-fast bench report pdf serve new clean
