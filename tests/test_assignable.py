"""The assignable variant of an agent's spec (compiler/assignable.py) for every kind of
objective: its goal input may send the agent anywhere, so an objective that ends by staying
put must not trap it there."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamsynth.compiler.assignable import compile_assignable
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.scenario.load import parse_scenario
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import SynthOptions, Verdict

DOOR = (Path(__file__).resolve().parents[1] / "scenarios" / "door.yaml").read_text()


def door_with(digit_objective: str):
    text = DOOR.replace("    patrol: [58, 28]", f"    {digit_objective}")
    assert text != DOOR
    return parse_scenario(text, "door-variant")


@pytest.mark.parametrize("objective", ["stay: 71", "stay: 58", "visit: [58, 28]"])
def test_an_agent_that_ends_by_staying_still_has_a_realizable_assignable_spec(objective):
    spec = compile_assignable(door_with(objective), "digit").compiled.spec()
    result = BuiltinBackend().solve(spec, SynthOptions(explicit=False))
    assert result.verdict is Verdict.REALIZABLE, result.message


def test_a_staying_digit_leaves_its_cell_to_open_the_door_and_the_run_completes():
    result = simulate(door_with("stay: 71"), RunOptions(coordination="assignable"))
    assert result.outcome is Outcome.COMPLETED, result.message
    opened = [e for _, e in result.trace.events("resolved")]
    assert [(e["agent"], e["cell"], e["outcome"]) for e in opened] == [("digit", 47, "opened")]
