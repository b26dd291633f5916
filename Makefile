# pinsmc: every target sets up .venv/ first when it is missing or older than pyproject.toml.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: setup browser run test bench lint clean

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

bench: setup
	$(PY) benchmarks/run.py

lint: setup
	$(VENV)/bin/ruff check src tests benchmarks
	$(VENV)/bin/mypy src/pinsmc

clean:
	rm -rf $(VENV) $(OUT) build src/*.egg-info
