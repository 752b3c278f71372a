# Every target installs what it needs from pyproject.toml into .venv first.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo install test bench lint specs clean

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

## Regenerate specs/ (checked in) from scenarios/; a test fails while they are stale.
specs: $(STAMP)
	rm -rf specs
	for f in scenarios/*.yaml; do \
		$(BIN)/teamsynth compile $$f -o specs/$$(basename $$f .yaml) || exit 2; \
	done

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

clean:
	rm -rf $(VENV) build .pytest_cache
