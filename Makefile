# pinsmc: every target sets up .venv/ first when it is missing or older than pyproject.toml.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT ?= out
TIMED := $(PY) scripts/timed.py
# The tests run on every core; tests that share one expensive run (the report's) share an xdist_group.
PARALLEL ?= -n auto --dist loadgroup

.PHONY: setup browser run test check bench lint notebooks clean

setup: $(STAMP)

# The install builds the compiled plant step (setup.py); install-compiler.sh brings g++ and python3-dev when missing.
$(STAMP): pyproject.toml setup.py src/pinsmc/simulation/_plant_step.cpp
	bash scripts/install-compiler.sh $(PYTHON)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[all]'
	touch $(STAMP)

# Headless Chromium (Debian's package) for the playback tests; installs only when missing (needs root).
browser:
	bash scripts/install-browser.sh

# Each of run, test and check prints its wall time (and the machine's load) on stderr when it ends.
run: setup
	$(TIMED) "make run" -- $(VENV)/bin/pinsmc report --out $(OUT) --html

# The whole suite (CI): every test, every property test's full count of examples.
test: setup browser
	$(TIMED) "make test" -- $(PY) -m pytest $(PARALLEL)

# The fast tier for the inner loop: the tests not marked slow, hypothesis's quick profile (docs: README, "Tests").
check: setup browser
	PINSMC_HYPOTHESIS=dev $(TIMED) "make check" -- $(PY) -m pytest -m "not slow" $(PARALLEL)

# The MuJoCo peer (extra 'bench') comes with setup ('all'); without it the benchmark says so and skips it.
bench: setup
	$(PY) benchmarks/run.py

# Execute every notebook and store it with its outputs (figures included), as the repository ships them.
notebooks: setup
	$(PY) scripts/run_notebooks.py notebooks/*.ipynb

lint: setup
	$(VENV)/bin/ruff check src tests benchmarks
	$(VENV)/bin/mypy src/pinsmc

clean:
	rm -rf $(VENV) $(OUT) build src/*.egg-info src/pinsmc/simulation/_plant_step*.so
