"""scenarios/compiled/ holds the structured slugs of every scenario, checked in so spec
changes show in review; this fails when they are stale (run `make specs`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamsynth.scenario.load import load_scenario
from teamsynth.synth.team import compile_team

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
COMPILED = ROOT / "scenarios" / "compiled"


def test_every_scenario_has_its_specs_folder_and_nothing_else_is_there() -> None:
    assert SCENARIOS, "no scenarios"
    assert sorted(p.name for p in (COMPILED).iterdir()) == sorted(p.stem for p in SCENARIOS)


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_checked_in_specs_equal_what_the_compiler_writes_now(path: Path) -> None:
    expected = compile_team(load_scenario(path))
    folder = COMPILED / path.stem
    assert sorted(f.stem for f in folder.glob("*.structuredslugs")) == sorted(expected)
    for agent, text in expected.items():
        on_disk = (folder / f"{agent}.structuredslugs").read_text()
        stale = f"scenarios/compiled/{path.stem}/{agent}.structuredslugs is stale: make specs"
        assert on_disk == text, stale
