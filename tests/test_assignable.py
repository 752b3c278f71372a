"""The assignable variant of an agent's spec (compiler/assignable.py) for every kind of
objective: its goal input may send the agent anywhere, so an objective that ends by staying
put must not trap it there."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from teamsynth.compiler.assignable import (
    FREE_STEPS,
    AssignableAgent,
    assignable_goals,
    compile_assignable,
)
from teamsynth.errors import TeamsynthError
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.scenario.load import load_scenario, parse_scenario
from teamsynth.scenario.model import Reach
from teamsynth.scenario.motion import cell_of
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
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


SCOUTING = Path(__file__).resolve().parents[1] / "scenarios" / "scouting.yaml"


def scouting_digit() -> AssignableAgent:
    return compile_assignable(load_scenario(SCOUTING), "digit")


def test_the_goal_input_names_only_the_cells_the_runtime_can_send_an_agent_to():
    # the uncertain cells 34 and 60 are sensed from their free neighbours; a reach objective's
    # own targets (set by a program; a scenario file has no reach key) come in too
    scouting = load_scenario(SCOUTING)
    assert assignable_goals(scouting, "digit") == (33, 35, 59, 61)
    assert assignable_goals(parse_scenario(DOOR, "door"), "digit") == (47,)
    door = parse_scenario(DOOR, "door")
    reaching = [
        dataclasses.replace(a, objective=Reach((58, 28))) if a.name == "digit" else a
        for a in door.agents
    ]
    reach = dataclasses.replace(door, agents=tuple(reaching))
    assert assignable_goals(reach, "digit") == (28, 47, 58)


def values(spec: AssignableAgent, cell: int, assigned: bool, goal: int) -> dict[str, int | bool]:
    enc = spec.compiled.encoding
    assert enc.heading is not None and enc.moving is not None and spec.free is not None
    return {
        enc.cell.name: cell,
        enc.heading.name: 1,
        enc.moving.name: True,
        spec.wait.name: False,
        spec.free.name: FREE_STEPS,
        spec.assigned.name: assigned,
        spec.goal.name: goal,
    }


def test_a_goal_cell_is_set_as_its_index_and_kept_until_reached():
    spec = scouting_digit()
    sent = spec.next_inputs(values(spec, 71, False, 0), False, 61)
    assert (sent[spec.assigned.name], sent[spec.goal.name]) == (True, 3)
    # on the way to 61 (goal 3) another request does not change the goal
    kept = spec.next_inputs(values(spec, 70, True, 3), False, 33)
    assert (kept[spec.assigned.name], kept[spec.goal.name]) == (True, 3)
    # at 61 the next goal is taken; released, the goal input keeps its value
    taken = spec.next_inputs(values(spec, 61, True, 3), False, 33)
    assert (taken[spec.assigned.name], taken[spec.goal.name]) == (True, 0)
    released = spec.next_inputs(values(spec, 61, True, 3), False, None)
    assert (released[spec.assigned.name], released[spec.goal.name]) == (False, 3)


def test_a_goal_the_spec_cannot_name_is_refused_with_the_cells_it_can():
    spec = scouting_digit()
    with pytest.raises(TeamsynthError, match=r"cannot name cell 50; it names the cells: 33, 35"):
        spec.next_inputs(values(spec, 71, False, 0), False, 50)


def test_digit_stepped_with_a_goal_index_reaches_that_goal_cell():
    spec = scouting_digit()
    result = BuiltinBackend().solve(spec.compiled.spec(), SynthOptions(explicit=False))
    assert isinstance(result.symbolic, SymbolicStrategy), result.verdict
    compiled = spec.compiled
    controller = SymbolicController(
        "digit",
        compiled.objective,
        compiled.encoding,
        Stepper(result.symbolic),
        compiled.avoided,
        initial_bits(result.symbolic),
    )
    cells = []
    for _ in range(40):
        state, controller = controller.propose(spec.next_inputs(controller.values(), False, 33))
        cells.append(cell_of(state))
        if cells[-1] == 33:
            break
    assert cells[-1] == 33, cells
