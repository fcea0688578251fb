# cardinal: natural-bias cardinal splines.  `make` lists the targets.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.DEFAULT_GOAL := help
.PHONY: help setup rsvg test lint demo figures bench fuzz clean

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $@

# bytecode for the project's own modules: the editable install does not compile
# them, and without it (or with PYTHONDONTWRITEBYTECODE set) every run of
# `cardinal` compiles them again, about 50 ms of its start-up
PYC := $(VENV)/.compiled
$(PYC): $(STAMP) $(wildcard spline/*.py cli/*.py)
	$(PY) -m compileall -q spline cli
	touch $@

setup: $(STAMP) $(PYC) ## create .venv, install the project with its test extra, compile it

rsvg: ## install rsvg-convert (Debian librsvg2-bin) when missing
	@command -v rsvg-convert >/dev/null 2>&1 || { \
	  echo "installing librsvg2-bin"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq librsvg2-bin >/dev/null) \
	  || echo "warning: could not install librsvg2-bin; render tests will be skipped"; }

lint: $(STAMP) ## ruff and mypy
	$(VENV)/bin/ruff check spline cli tests
	$(VENV)/bin/mypy spline cli

test: $(STAMP) $(PYC) rsvg lint ## run ruff, mypy and the test suite (what CI runs)
	$(PY) -m pytest

SAMPLES := $(sort $(wildcard $(addprefix samples/*.,csv tsv txt json geojson)))
DEMO := $(patsubst samples/%,build/%.svg,$(SAMPLES)) $(patsubst samples/%,build/%.check.txt,$(SAMPLES))
CARDINAL := $(VENV)/bin/cardinal

demo: $(DEMO) ## render every sample into build/ (SVG and check report)
	@echo "rendered $(words $(SAMPLES)) samples: build/*.svg and build/*.check.txt"

build/%.svg: samples/% $(PYC)
	@mkdir -p build
	$(CARDINAL) svg $< -o $@

build/%.check.txt: samples/% $(PYC)
	@mkdir -p build
	$(CARDINAL) check $< -o $@

FIGURE_INPUTS := tests/figures.py $(SAMPLES) $(wildcard cli/*.py spline/*.py)
figures: build/figures/.stamp ## regenerate the README's figures into build/figures/ (incremental)

build/figures/.stamp: $(FIGURE_INPUTS) $(PYC)
	@mkdir -p build/figures
	$(PY) tests/figures.py build/figures
	touch $@

bench: $(PYC) ## benchmark against d3-shape, numpy, scipy, splines (build/bench/results.md); BENCH=--quick: 1 min
	$(PY) tests/bench/run.py $(BENCH)

FUZZ_TIME ?= 120
fuzz: $(STAMP) ## fuzz the readers with atheris for FUZZ_TIME seconds (not part of make test)
	$(PY) -m pip install -q atheris==3.0.0
	@mkdir -p build/fuzz-corpus build/fuzz-crashes
	$(PY) tests/fuzz_readers.py -max_total_time=$(FUZZ_TIME) -timeout=20 -rss_limit_mb=3072 \
	  -artifact_prefix=build/fuzz-crashes/ build/fuzz-corpus samples tests/regressions

clean: ## remove build outputs (keeps .venv)
	rm -rf build .pytest_cache .mypy_cache .ruff_cache .hypothesis
