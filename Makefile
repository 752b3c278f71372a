# Every target installs what it needs from pyproject.toml into .venv first.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo install test bench lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

## The main job: synthesize the example spec shipped in the repo with the built-in engine.
demo: $(STAMP)
	$(BIN)/teamsynth synthesize examples/corridor.structuredslugs -o build/corridor.json
	$(BIN)/teamsynth verify examples/corridor.structuredslugs build/corridor.json

test: $(STAMP)
	$(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/python bench/run.py

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

clean:
	rm -rf $(VENV) build .pytest_cache
