# make demo / make test: the whole quick start. Each creates .venv if missing and installs
# the project into it first, so a fresh machine needs nothing else.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed
MKDOCS := NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --quiet

.PHONY: demo test study bench lint clean docs

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): $(PY) pyproject.toml
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(PY) examples/demo.py

# The paper-size study: 8 conditions x 20 folds x 500 dialogues, the SARSA-trained threshold
# (100 episodes) and its 20 adaptive folds; results, ANOVA and Fig. 6 in study/. Resumable.
study: $(STAMP)
	$(VENV)/bin/dsttr train-policy --episodes 100 --out study/policy.json
	$(VENV)/bin/dsttr experiment --folds 20 --policy study/policy.json --out study

test: $(DOCS_STAMP)
	$(PY) -m pytest -q -p no:cacheprovider
	$(MKDOCS)

$(DOCS_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,docs]'
	touch $(DOCS_STAMP)

# The documentation site (mkdocs.yml) into build/site; every warning is an error.
docs: $(DOCS_STAMP)
	$(MKDOCS)

BENCH_STAMP := $(VENV)/.bench-installed

$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $(BENCH_STAMP)

# Every benchmark prints its figures and its ratio against the peer measured in the same run.
bench: $(BENCH_STAMP)
	$(PY) bench/ttr_subtype.py
	$(PY) bench/ds_parse.py --grammar 2017
	$(PY) bench/parity.py --grammar 2017 --order dylan
	$(PY) bench/burchak_coverage.py
	$(PY) bench/ds_generate.py
	$(PY) bench/dialogue_parity.py
	$(PY) bench/features.py

clean:
	rm -rf $(VENV) build *.egg-info
