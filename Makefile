# Every target installs what it needs from pyproject.toml into .venv first.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo install test bench bench-quick lint specs golden figures readme clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,cluster,live]'
	touch $(STAMP)

install: $(STAMP)

## The main job: the paper's first case study, the door, run with the coordination layer.
demo: $(STAMP)
	$(BIN)/teamsynth simulate scenarios/door.yaml --trace build/door.jsonl --waypoints build/door.csv

test: $(STAMP)
	$(BIN)/python -m pytest

## Figures (JSON, CSV, a picture) go to build/bench/; TEAMSYNTH_SLUGS=PATH runs SLUGS beside.
## The corpus again under robotics semantics (issue 9's targets hold for both), in build/bench/robotics/.
bench: $(STAMP)
	$(BIN)/python bench/run.py
	$(BIN)/python bench/run.py --semantics robotics --no-grid --no-scale --no-campaign --no-explain --out-dir build/bench/robotics

## A representative subset of `make bench` in under 3 minutes.
bench-quick: $(STAMP)
	$(BIN)/python bench/run.py --quick

## Regenerate scenarios/compiled/ (checked in) from scenarios/*.yaml; a test fails while they are stale.
specs: $(STAMP)
	rm -rf scenarios/compiled
	for f in scenarios/*.yaml; do \
		$(BIN)/teamsynth compile $$f -o scenarios/compiled/$$(basename $$f .yaml) || exit 2; \
	done

## Regenerate the golden traces (tests/golden/) after an intended change; review the diff.
golden: $(STAMP)
	cd tests && ../$(BIN)/python -m support.golden_runs

## Regenerate the case-study pictures in docs/ (checked in, shown in the README) from the
## golden traces: the paper's three panels for each, and the door as an animation.
figures: $(STAMP)
	for c in door scouting chain; do \
		$(BIN)/teamsynth plot tests/golden/$$c.jsonl --panels -o docs/$$c.png || exit 2; \
	done
	$(BIN)/teamsynth animate tests/golden/door.jsonl -o docs/door.gif

## Regenerate the README's command reference from each command's --help (cog; a test fails
## while it is stale).
readme: $(STAMP)
	$(BIN)/cog -r README.md

## ruff (lint and format) over everything, and mypy over src/ (pyproject.toml's [tool.mypy]).
lint: $(STAMP)
	$(BIN)/ruff check src tests bench
	$(BIN)/ruff format --check src tests bench
	$(BIN)/mypy

clean:
	rm -rf $(VENV) build .pytest_cache
