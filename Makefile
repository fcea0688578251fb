# cardinal: natural-bias cardinal splines.  `make` lists the targets.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
# every install takes the exact versions of .ci/constraints.txt, the build backend
# included (no build isolation: setuptools comes from the same file)
PIP := $(PY) -m pip install -q -c .ci/constraints.txt
RUNTIME := $(VENV)/.runtime
STAMP := $(VENV)/.installed
CARDINAL := $(VENV)/bin/cardinal

.DEFAULT_GOAL := help
.PHONY: help setup tools test test-oldest lint demo figures bench fuzz clean

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-11s %s\n", $$1, $$2}'

# the command and its runtime dependencies only (what `make demo` needs)
$(RUNTIME): pyproject.toml .ci/constraints.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) pip setuptools
	$(PIP) --no-build-isolation -e .
	touch $@

# the test extra on top: pytest, hypothesis, ruff, mypy, and the peers
$(STAMP): $(RUNTIME)
	$(PIP) --no-build-isolation -e '.[test]'
	touch $@

# bytecode for the project's own modules: the editable install does not compile
# them, and without it (or with PYTHONDONTWRITEBYTECODE set) every run of
# `cardinal` compiles them again, about 50 ms of its start-up
PYC := $(VENV)/.compiled
$(PYC): $(RUNTIME) $(shell find spline cli -name "*.py")
	$(PY) -m compileall -q spline cli
	touch $@

setup: $(STAMP) $(PYC) ## create .venv with the pinned toolchain (.ci/constraints.txt), compile it

# Debian packages the tests use: rsvg-convert (rendering), jq and ogr2ogr (the README's recipes)
TOOLS := rsvg-convert:librsvg2-bin jq:jq ogr2ogr:gdal-bin
tools: ## install rsvg-convert, jq and ogr2ogr from Debian when missing (the tests use them)
	@missing="$(foreach t,$(TOOLS),$$(command -v $(word 1,$(subst :, ,$(t))) >/dev/null 2>&1 || echo $(word 2,$(subst :, ,$(t)))))"; \
	if [ -n "$$(echo $$missing)" ]; then \
	  echo "installing $$(echo $$missing)"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null) \
	  || echo "warning: could not install $$(echo $$missing); the tests that need them will be skipped"; \
	fi

lint: $(STAMP) ## ruff and mypy
	$(VENV)/bin/ruff check spline cli tests
	$(VENV)/bin/mypy spline cli

test: $(STAMP) $(PYC) tools lint ## run ruff, mypy and the test suite (what CI runs)
	$(PY) -m pytest

# the lower bounds of pyproject.toml's runtime dependencies (the first four), with
# everything else exact; on Python 3.11 (numpy 1.24 has no wheels for 3.12 and later)
OLDEST := numpy==1.24.0 click==8.2.0 svgwrite==1.4 shapely==2.0.0 scipy==1.11.4 \
  pytest==9.2.0 hypothesis==6.177.1 splines==0.3.3 iniconfig==2.3.1 packaging==26.4 \
  pluggy==1.7.0 Pygments==2.21.0 sortedcontainers==2.4.0
test-oldest: ## the test suite on the oldest runtime dependencies pyproject.toml allows (Python 3.11)
	test -x .venv-oldest/bin/python || $(PYTHON) -m venv .venv-oldest
	.venv-oldest/bin/python -m pip install -q $(OLDEST)
	.venv-oldest/bin/python -m pip install -q --no-deps -e .
	.venv-oldest/bin/python -m pytest -p no:cacheprovider

# the batch pattern of the README: one process for every sample that changed
# ($? is the prerequisites newer than the stamp; all of them when the code
# changed), and one report for them all
SAMPLES := $(sort $(wildcard $(addprefix samples/*.,csv tsv txt json geojson)))
demo: build/demo/.stamp build/demo/check.txt ## render every sample into build/demo/ (runtime dependencies only)
	@echo "rendered $(words $(SAMPLES)) samples: build/demo/*.svg and build/demo/check.txt"

build/demo/.stamp: $(SAMPLES) $(PYC)
	$(CARDINAL) svg -q $(if $(filter $(PYC),$?),$(SAMPLES),$(filter samples/%,$?)) --out-dir build/demo
	touch $@

build/demo/check.txt: $(SAMPLES) $(PYC)
	@mkdir -p build/demo
	$(CARDINAL) check -q $(SAMPLES) -o $@

FIGURE_INPUTS := tests/figures.py $(SAMPLES) $(shell find cli spline -name '*.py')
figures: build/figures/.stamp ## regenerate the README's figures into build/figures/ (incremental)

build/figures/.stamp: $(FIGURE_INPUTS) $(PYC)
	@mkdir -p build/figures
	$(PY) tests/figures.py build/figures
	touch $@

bench: $(STAMP) $(PYC) ## benchmark against d3-shape, numpy, scipy, splines (build/bench/results.md); BENCH=--quick: 1 min
	$(PY) tests/bench/run.py $(BENCH)

FUZZ_TIME ?= 120
fuzz: $(STAMP) ## fuzz the readers with atheris for FUZZ_TIME seconds (not part of make test)
	$(PY) -m pip install -q atheris==3.0.0
	@mkdir -p build/fuzz-corpus build/fuzz-crashes
	$(PY) tests/fuzz_readers.py -max_total_time=$(FUZZ_TIME) -timeout=20 -rss_limit_mb=3072 \
	  -artifact_prefix=build/fuzz-crashes/ build/fuzz-corpus samples tests/regressions

clean: ## remove build outputs (keeps .venv)
	rm -rf build .pytest_cache .mypy_cache .ruff_cache .hypothesis
