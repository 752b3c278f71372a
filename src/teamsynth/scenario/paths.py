"""How a path on the command line is recognised as a scenario."""

from __future__ import annotations

from pathlib import Path

SCENARIO_SUFFIXES = (".yaml", ".yml")


def is_scenario_path(path: str | Path) -> bool:
    return Path(path).suffix in SCENARIO_SUFFIXES
