"""scenarios/compiled/ holds the structured slugs of every scenario case, checked in so spec
changes show in review; this fails when they are stale (run `make specs`)."""

from __future__ import annotations

import pytest

from support.scenario_cases import CASES, SCENARIOS, ScenarioCase
from teamsynth.synth.team import compile_team

COMPILED = SCENARIOS / "compiled"


def test_every_scenario_file_is_a_case_of_the_registry() -> None:
    assert sorted(p.stem for p in SCENARIOS.glob("*.yaml")) == sorted(c.name for c in CASES)


def test_every_case_has_its_specs_folder_and_nothing_else_is_there() -> None:
    assert sorted(p.name for p in COMPILED.iterdir()) == sorted(c.name for c in CASES)


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_checked_in_specs_equal_what_the_compiler_writes_now(case: ScenarioCase) -> None:
    expected = compile_team(case.scenario())
    folder = COMPILED / case.name
    assert sorted(f.stem for f in folder.glob("*.structuredslugs")) == sorted(expected)
    for agent, text in expected.items():
        on_disk = (folder / f"{agent}.structuredslugs").read_text()
        stale = f"scenarios/compiled/{case.name}/{agent}.structuredslugs is stale: make specs"
        assert on_disk == text, stale
