# Two targets a new user needs: `make demo` and `make test`. Each creates .venv on
# first use and installs the project into it, so a fresh machine needs only
# Python 3.11 and pip.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast lint perf compare clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,cluster]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m experiments.run fig10

test: $(STAMP)
	$(BIN)/python -m pytest -q

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m 'not slow and not benchmark'

lint: $(STAMP)
	$(BIN)/ruff check .

# The performance study with its peer. extremitypathfinder pins numpy<2 (which pandas 3 cannot use) but runs
# under numpy 2 with numba, so it is installed without its dependencies (networkx, which it imports, named here).
perf: $(STAMP)
	$(BIN)/python -m pip install --quiet --no-deps extremitypathfinder networkx numba llvmlite scipy
	$(BIN)/python -m experiments.run perf

compare: $(STAMP)
	$(BIN)/python -m experiments.run compare

clean:
	rm -rf $(VENV) build *.egg-info
