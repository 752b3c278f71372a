"""Fixtures several test modules share, made once per session: the door case study's golden
trace (as read, and as replayed for the pictures) and an executable stand-in for SLUGS.

Imports that reach far into teamsynth happen inside the fixtures, so that a module under
change elsewhere does not stop the collection of every test."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from support.scripts import fake_slugs_at

if TYPE_CHECKING:
    from teamsynth.runtime.trace import Trace


def _door_golden() -> Path:
    from support.scenario_cases import scenario_run

    return scenario_run("door").golden_path


@pytest.fixture(scope="session")
def door_trace() -> Trace:
    """tests/golden/door.jsonl: the paper's first case study."""
    from teamsynth.runtime.trace import read_trace

    return read_trace(_door_golden())


@pytest.fixture(scope="session")
def door_run():
    """The door's golden trace replayed as the pictures read it (scenario, world per tick)."""
    from teamsynth.view.drawing import load_run  # matplotlib: only for the tests that draw

    return load_run(_door_golden())


@pytest.fixture(scope="session")
def fake_slugs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An executable `slugs` that runs tests/support/fake_slugs.py."""
    return fake_slugs_at(tmp_path_factory.mktemp("fakebin"))
