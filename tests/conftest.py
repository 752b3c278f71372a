"""Fixtures several test modules share, made once per session: the door case study's golden
trace (as read, and as replayed for the pictures) and an executable stand-in for SLUGS."""

from __future__ import annotations

from pathlib import Path

import pytest

from support.scenario_cases import scenario_run
from support.scripts import fake_slugs_at
from teamsynth.runtime.trace import Trace, read_trace


@pytest.fixture(scope="session")
def door_trace() -> Trace:
    """tests/golden/door.jsonl: the paper's first case study."""
    return read_trace(scenario_run("door").golden_path)


@pytest.fixture(scope="session")
def door_run():
    """The door's golden trace replayed as the pictures read it (scenario, world per tick)."""
    from teamsynth.view.drawing import load_run  # matplotlib: only for the tests that draw

    return load_run(scenario_run("door").golden_path)


@pytest.fixture(scope="session")
def fake_slugs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An executable `slugs` that runs tests/support/fake_slugs.py."""
    return fake_slugs_at(tmp_path_factory.mktemp("fakebin"))
