# The single entry point of the project. `make help` lists the targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.DEFAULT_GOAL := help

help: ## List the targets
	@awk 'BEGIN {FS = ":.*## "} /^[a-z-]+:.*## / {printf "  make %-8s %s\n", $$1, $$2}' $(MAKEFILE_LIST)

$(STAMP): requirements.txt pyproject.toml
	@echo "==> creating $(VENV) and installing the pinned dependencies"
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	@$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $@

venv: $(STAMP) ## Create the virtual environment with the pinned dependencies

test: $(STAMP) ## Run every test (engine, CLI, literate sources, site)
	$(PY) -m pytest

bench: $(STAMP) ## Time an n-mass chain through both routes against sympy.physics.mechanics
	$(PY) tools/bench.py

clean: ## Remove generated files (site, build, figures); keeps the virtual environment
	rm -rf site build figures/*/ 

.PHONY: help venv test bench clean
