# Every target builds the virtual environment first, so a fresh clone needs only python3, pip, make.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean golden bench-scenes figures sweep report-check constraints

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/movplan plan scenes/paper/fig2.json

lint: $(STAMP)
	$(BIN)/ruff check movplan recorder replay tests scenes docs
	$(BIN)/ruff format --check movplan recorder replay tests scenes docs
	$(BIN)/mypy

# CI replays the same hypothesis examples every run (tests/conftest.py), so a red build is a
# regression, not a new draw; plain pytest at a desk keeps exploring
test: lint
	CI=1 $(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/movplan bench --doc docs/benchmark-figures.md

clean:
	rm -rf $(VENV) build *.egg-info

golden: $(STAMP)
	$(BIN)/python tests/golden/regenerate.py

bench-scenes: $(STAMP)
	$(BIN)/python scenes/bench/make_bench.py
	$(BIN)/python scenes/bench/import_namosim.py

figures: $(STAMP)
	$(BIN)/python docs/figures/make_figures.py

sweep: $(STAMP)
	$(BIN)/movplan bench --validation-sweep 0..30

# the suite report opened in a real browser (needs Debian's chromium): the test that
# otherwise skips for want of one
report-check: $(STAMP)
	$(BIN)/python -m pytest tests/test_report.py -k browser -rs

# the versions a clean clone installs, from a venv built from pyproject.toml's ranges alone
constraints:
	rm -rf /tmp/movplan-constraints && $(PYTHON) -m venv /tmp/movplan-constraints
	/tmp/movplan-constraints/bin/pip install --quiet --upgrade pip
	/tmp/movplan-constraints/bin/pip install --quiet -e '.[dev]'
	{ sed -n '1,/^# Refresh/p' constraints.txt; /tmp/movplan-constraints/bin/pip freeze --exclude-editable; } > constraints.new
	mv constraints.new constraints.txt
