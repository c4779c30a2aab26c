# make demo / make test: the whole quick start. Each creates .venv if missing and installs
# the project into it first, so a fresh machine needs nothing else.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test bench lint clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): $(PY) pyproject.toml
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(PY) examples/demo.py

test: $(STAMP)
	$(PY) -m pytest -q -p no:cacheprovider

BENCH_STAMP := $(VENV)/.bench-installed

$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $(BENCH_STAMP)

# Every benchmark prints its figures and its ratio against the peer measured in the same run.
bench: $(BENCH_STAMP)
	$(PY) bench/ttr_subtype.py
	$(PY) bench/ds_parse.py --grammar 2017
	$(PY) bench/parity.py --grammar 2017 --order newest-first
	$(PY) bench/burchak_coverage.py
	$(PY) bench/ds_generate.py
	$(PY) bench/dialogue_parity.py
	$(PY) bench/features.py

clean:
	rm -rf $(VENV) build *.egg-info
