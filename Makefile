# Two targets a new user needs: `make demo` and `make test`. Each creates .venv on
# first use and installs the project into it, so a fresh machine needs only
# Python 3.11 and pip. Versions are pinned by constraints.txt (those the tests last passed with).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# The perf study's peer. extremitypathfinder pins numpy<2 (which pandas 3 cannot use) but runs under numpy 2
# with numba (a dependency of ours too), so it is installed without its dependencies (networkx, which it
# imports, named here); the tests run the quick perf study against it, so every install has it.
PEER   := extremitypathfinder networkx scipy

# Test processes (pytest-xdist): the suite's tests spread over the machine's two cores.
JOBS   ?= 2

.PHONY: demo test test-fast soak lint perf compare clean constraints

$(STAMP): pyproject.toml baselines/pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev,cluster]'
	$(BIN)/python -m pip install --quiet -c constraints.txt -e baselines
	$(BIN)/python -m pip install --quiet --no-deps -c constraints.txt $(PEER)
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m experiments.run fig10

test: $(STAMP)
	$(BIN)/python -m pytest -q -n $(JOBS)

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -n $(JOBS) -m 'not slow and not benchmark and not soak'

# The largest sweeps (tens of thousands of motions, hundreds of scenes), each beside a smaller test of the same
# property in the default run: minutes each, so not in `make test`.
soak: $(STAMP)
	$(BIN)/python -m pytest -q -n $(JOBS) -m soak

lint: $(STAMP)
	$(BIN)/ruff check .

# The performance study with its peer (installed with the project, see PEER).
perf: $(STAMP)
	$(BIN)/python -m experiments.run perf

compare: $(STAMP)
	$(BIN)/python -m experiments.run compare

# After a green `make test` with newer packages: record them as the versions the tests last passed with.
constraints: $(STAMP)
	{ sed -n '1,3p' constraints.txt; $(BIN)/python -m pip freeze --exclude-editable | grep -vi '^starplanner'; } \
		> constraints.txt.new && mv constraints.txt.new constraints.txt

clean:
	rm -rf $(VENV) build *.egg-info
