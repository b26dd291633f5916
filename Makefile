# pinsmc: every target sets up .venv/ first when it is missing or older than pyproject.toml.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: setup browser run test bench lint notebooks clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[all]'
	touch $(STAMP)

# Headless Chromium (Debian's package) for the playback tests; installs only when missing (needs root).
browser:
	bash scripts/install-browser.sh

run: setup
	$(VENV)/bin/pinsmc report --out $(OUT) --html

test: setup browser
	$(PY) -m pytest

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
	rm -rf $(VENV) $(OUT) build src/*.egg-info
