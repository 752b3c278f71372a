"""The coordination layer's blocks one at a time, on small hand-made worlds."""

from __future__ import annotations

import pytest

from support.builders import scenario_from_yaml
from support.trace_checks import check_trace, events
from teamsynth.runtime import environment_characterization as ec
from teamsynth.runtime.automaton_controller import AutomatonController
from teamsynth.runtime.controller import ControllerError
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.runtime.safe_action_replanning import reachable_cells, resting, safe_actions
from teamsynth.runtime.task_replanning import Frame, ObjectiveStack
from teamsynth.runtime.violation_resolution import assign
from teamsynth.runtime.world import Status, World
from teamsynth.scenario.model import Heading, Objective, Patrol, Reach, Stay, Visit, Wait
from teamsynth.scenario.motion import Pose

SCOUTING_MAP = """\
    #############
    #.......#...#
    #...........#
    #...#...#...#
    #...........#
    #.......#...#
    #############
"""


def scenario(agents: str, hidden: str = "", map_: str = SCOUTING_MAP, name: str = "t"):
    return scenario_from_yaml(map_, agents, hidden, name)


DOOR_MAP = """\
    #############
    #.......#...#
    #.......#...#
    #...#.......#
    #.......#...#
    #.......#...#
    #############
"""

DIGIT_AND_QUAD = """\
  quad:  {capabilities: [fly, sense], motion: omni, start: 14, patrol: [28, 58]}
  digit: {capabilities: [push, grab], motion: heading, start: 71, heading: E, patrol: [41, 49]}
"""
UNCERTAIN_34 = "  - {cell: 34, type: uncertain, traversable: false}"


def test_discovery_happens_on_the_cell_about_to_be_entered_or_within_sensing_range():
    world = World.initial(scenario(DIGIT_AND_QUAD, UNCERTAIN_34))
    assert [o.cell for o in ec.discoveries(world, 33, 34)] == [34]
    assert ec.discoveries(world, 32, 33) == []
    assert [o.cell for o in ec.discoveries(world, 32, 33, sensing_range=2)] == [34]
    assert ec.discoveries(world, 32, 33, sensing_range=1) == []


def test_a_move_violates_only_once_the_obstacle_is_known_and_only_for_agents_it_hinders():
    s = scenario(DIGIT_AND_QUAD, UNCERTAIN_34)
    world = World.initial(s)
    digit, quad = s.agent("digit"), s.agent("quad")
    assert ec.violation(world, digit, 34) is None  # hidden: nobody knows yet
    world = world.discover(34)
    assert ec.violation(world, digit, 34).cell == 34
    assert ec.violation(world, quad, 34) is None  # the quadcopter can sense it
    world, outcome = world.resolve(34)
    assert outcome == "not traversable" and world.obstacles[34].status is Status.WALL
    assert ec.violation(world, quad, 34).cell == 34  # a wall now, for everyone


def test_safe_action_never_leaves_digit_standing_in_front_of_the_obstacle():
    s = scenario(DIGIT_AND_QUAD, UNCERTAIN_34)
    world = World.initial(s).discover(34)
    digit = s.agent("digit")
    walking_east = Pose(33, Heading.E, True)
    best = safe_actions(world, digit, walking_east)[0]
    # stopping at 33 facing the region would strand Digit: it only restarts straight ahead
    assert reachable_cells(world, digit, Pose(33, Heading.E, False)) == {33}
    assert best.cell in (20, 46) and best.moving
    assert len(reachable_cells(world, digit, resting(best))) > 40


def test_safe_action_of_the_quadcopter_is_to_stay():
    s = scenario(DIGIT_AND_QUAD, "  - {cell: 47, type: door}", DOOR_MAP)
    world = World.initial(s).discover(47)
    assert safe_actions(world, s.agent("quad"), 46)[0] == 46


THREE = """\
  far:   {capabilities: [push], motion: omni, start: 14, patrol: [14, 15]}
  near:  {capabilities: [push], motion: omni, start: 45, patrol: [45, 44]}
  quad:  {capabilities: [fly], motion: omni, start: 49, patrol: [49, 54]}
"""


def test_violation_resolution_picks_the_nearest_capable_agent_or_the_first_one():
    s = scenario(THREE, "  - {cell: 47, type: door}", DOOR_MAP)
    world = World.initial(s).discover(47)
    states = {a.name: a.start for a in s.agents}
    nearest = assign(world, world.obstacles[47], states, "quad")
    assert (nearest.helper, nearest.distance) == ("near", 2)
    first = assign(world, world.obstacles[47], states, "quad", rule="first")
    assert first.helper == "far" and first.distance > 2
    assert assign(world, world.obstacles[47], states, "near", rule="nearest").helper == "far"


def test_violation_resolution_breaks_distance_ties_by_name():
    s = scenario(
        """\
  b: {capabilities: [push], motion: omni, start: 45, patrol: [45, 44]}
  a: {capabilities: [push], motion: omni, start: 49, patrol: [49, 50]}
  quad: {capabilities: [fly], motion: omni, start: 14, patrol: [14, 15]}
""",
        "  - {cell: 47, type: door}",
        DOOR_MAP,
    )
    world = World.initial(s).discover(47)
    chosen = assign(world, world.obstacles[47], {a.name: a.start for a in s.agents}, "quad")
    assert (chosen.helper, chosen.distance) == ("a", 2)


def test_run_with_assign_first_sends_the_first_capable_agent_even_when_it_is_farther():
    s = scenario(THREE, "  - {cell: 47, type: door}", DOOR_MAP)
    nearest = simulate(s, RunOptions(cycles=1))
    first = simulate(s, RunOptions(cycles=1, assign="first"))
    assert [e["agent"] for _, e in nearest.trace.events("helper_assigned")] == ["near"]
    assert [e["agent"] for _, e in first.trace.events("helper_assigned")] == ["far"]
    for result in (nearest, first):
        assert result.outcome is Outcome.COMPLETED, result.message
        check_trace(s, result.trace)


def sensing_corridor(traversable: bool):
    """A one-row corridor, the quadcopter patrolling it end to end, an uncertain region in
    the middle (cell 10)."""
    return scenario(
        "  quad: {capabilities: [fly, sense], motion: omni, start: 8, patrol: [8, 12]}\n",
        f"  - {{cell: 10, type: uncertain, traversable: {str(traversable).lower()}}}",
        "    #######\n    #.....#\n    #######\n",
    )


def test_an_agent_passing_by_resolves_what_it_can_without_being_asked():
    s = sensing_corridor(traversable=True)
    result = simulate(s, RunOptions(cycles=1))
    assert result.outcome is Outcome.COMPLETED, result.message
    ((_, resolved),) = events(result.trace, "resolved")
    assert resolved["agent"] == "quad" and resolved["from"] == 9
    assert resolved["outcome"] == "traversable"
    assert events(result.trace, "help_requested") == []
    assert 10 in [t.agents["quad"].cell for t in result.trace.ticks]


def test_a_region_sensed_not_traversable_on_the_only_way_needs_an_operator():
    s = sensing_corridor(traversable=False)
    result = simulate(s, RunOptions(cycles=1))
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert "quad" in result.message and "patrol [8, 12]" in result.message
    check_trace(s, result.trace)


def test_the_step_limit_ends_a_run_normally():
    s = scenario(DIGIT_AND_QUAD)
    result = simulate(s, RunOptions(steps=5))
    assert result.outcome is Outcome.STEP_LIMIT and result.outcome.exit_code == 0
    assert [t.tick for t in result.trace.ticks] == [0, 1, 2, 3, 4, 5]


def test_no_agent_moving_for_the_bound_is_a_deadlock(monkeypatch):
    monkeypatch.setattr(AutomatonController, "successor", lambda self, observed={}: self.node)
    s = scenario(DIGIT_AND_QUAD)
    result = simulate(s, RunOptions(deadlock_ticks=7))
    assert result.outcome is Outcome.DEADLOCK and result.outcome.exit_code == 1
    assert result.trace.ticks[-1].tick == 7
    ((_, e),) = events(result.trace, "deadlock")
    assert e["ticks"] == 7


def test_sensing_range_discovers_the_door_earlier_and_the_run_still_completes():
    from pathlib import Path

    from teamsynth.scenario.load import load_scenario

    door = load_scenario(Path(__file__).resolve().parent.parent / "scenarios" / "door.yaml")
    result = simulate(door, RunOptions(sensing_range=3))
    ((_, found),) = events(result.trace, "discovered")
    assert found["cell"] == 47 and found["from"] != 46
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(door, result.trace)


def test_a_controller_refuses_a_state_its_automaton_does_not_have():
    from pathlib import Path

    from teamsynth.runtime.resynthesis import synthesize
    from teamsynth.synth.backend import get_backend
    from teamsynth.synth.result import SynthOptions

    s = scenario(DIGIT_AND_QUAD)
    world = World.initial(s)
    made = synthesize(world, "quad", Wait(), 14, False, get_backend("builtin"), SynthOptions())
    assert made.controller.state == 14
    with pytest.raises(ControllerError, match="no node for state 15"):
        made.controller.started_at(15)
    del Path


def test_a_resolved_frame_waits_for_the_frames_above_that_share_its_agents():
    patrol, wait = Patrol(1, 2), Wait()
    chained = ObjectiveStack()
    chained = chained.push(Frame(43, "digit", "quad", {"digit": patrol, "quad": patrol}))
    chained = chained.push(Frame(47, "quad", "digit", {"quad": Reach((42,)), "digit": wait}))
    stack, popped = chained.mark_resolved(43).pop_resolved()
    assert popped == [] and stack.depth == 2  # 43 is below 47, and they share agents
    stack, popped = stack.mark_resolved(47).pop_resolved()
    assert [(f.obstacle, depth) for f, depth in popped] == [(47, 1), (43, 0)]


def test_conflicts_that_share_no_agent_pop_independently_and_each_pop_tells_its_depth():
    from teamsynth.runtime.task_replanning import after_resolution

    mine = {"a": Patrol(1, 2), "b": Patrol(3, 4)}
    theirs = {"c": Patrol(5, 6), "d": Patrol(7, 8)}
    stack = ObjectiveStack().push(Frame(10, "a", "b", mine)).push(Frame(20, "c", "d", theirs))
    now = {"a": Wait(), "b": Reach((10,))}
    now |= {"c": Wait(), "d": Reach((20,))}
    replan = after_resolution(now, stack, [10])
    assert [f.obstacle for f in replan.stack.frames] == [20]
    assert replan.objectives == {**now, **mine}
    assert [(e["depth"], e["objectives"]["a"]) for e in replan.events] == [(1, "patrol [1, 2]")]
    both = after_resolution(now, stack, [20, 10])
    assert [e["depth"] for e in both.events] == [1, 0]
    assert both.events[-1]["objectives"] == {n: o.describe() for n, o in (mine | theirs).items()}


def test_a_run_on_slugs_json_automata_equals_the_builtin_run(tmp_path):
    """The slugs backend hands the runtime SLUGS's own JSON; the fake slugs of the backend
    tests writes that format for specs this small (4 variables)."""
    import shlex
    import sys
    from pathlib import Path

    from teamsynth.runtime.trace import diff
    from teamsynth.synth.result import SynthOptions

    fake = Path(__file__).parent / "support" / "fake_slugs.py"
    slugs = tmp_path / "slugs"
    slugs.write_text(
        f'#!/bin/sh\nexec {shlex.quote(sys.executable)} -S {shlex.quote(str(fake))} "$@"\n'
    )
    slugs.chmod(0o755)
    s = sensing_corridor(traversable=True)
    builtin = simulate(s, RunOptions(cycles=2))
    external = simulate(
        s, RunOptions(cycles=2, backend="slugs", synth=SynthOptions(slugs_path=str(slugs)))
    )
    assert external.outcome is Outcome.COMPLETED, external.message
    assert external.trace.header["backend"] == "slugs"
    changes = [
        line
        for line in diff(builtin.trace, external.trace)
        if line.startswith(("+", "-")) and "backend" not in line
    ]
    assert changes == ["--- a", "+++ b"]


def test_a_trace_header_carries_the_scenario_it_was_made_from():
    from teamsynth.runtime.trace import parse_trace, scenario_from_header

    s = scenario(DIGIT_AND_QUAD, UNCERTAIN_34)
    trace = simulate(s, RunOptions(steps=2)).trace
    again = scenario_from_header(parse_trace(trace.to_jsonl()).header)
    assert again.grid == s.grid
    assert again.hidden == s.hidden and again.obstacle_types == s.obstacle_types
    assert again.agents == s.agents


OPEN_ROOM = "    #######\n    #.....#\n    #.....#\n    #.....#\n    #.....#\n    #######\n"


def test_agents_that_avoid_each_other_never_share_a_cell_nor_wait_for_each_other():
    """Each strategy may wait for the other to move (the other agent's progress is an
    environment assumption); the progress-preferring choice among its moves does not
    (runtime/progress_choice.py), so the two complete instead of deadlocking."""
    s = scenario(
        "  a: {capabilities: [push], motion: omni, start: 8, patrol: [8, 26], others: avoid}\n"
        "  b: {capabilities: [grab], motion: omni, start: 12, patrol: [12, 22], others: avoid}\n",
        map_=OPEN_ROOM,
    )
    result = simulate(s, RunOptions(deadlock_ticks=5))
    assert result.outcome is Outcome.COMPLETED, result.message
    for tick in result.trace.ticks:
        assert tick.agents["a"].cell != tick.agents["b"].cell
    check_trace(s, result.trace)


def test_an_ignoring_agent_walking_onto_an_avoiding_one_needs_an_operator_not_a_traceback():
    s = scenario(
        "  a: {capabilities: [push], motion: omni, start: 8, patrol: [8, 26], others: avoid}\n"
        "  b: {capabilities: [grab], motion: omni, start: 12, patrol: [12, 22]}\n",
        map_=OPEN_ROOM,
    )
    result = simulate(s, RunOptions())
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert "no two agents share a cell" in result.message


def test_reading_a_scenario_as_a_trace_says_how_to_make_a_trace(tmp_path):
    from teamsynth.runtime.trace import TraceError, read_trace

    path = tmp_path / "door.yaml"
    path.write_text("name: door\n")
    with pytest.raises(TraceError, match="a scenario, not a trace.*teamsynth simulate"):
        read_trace(path)


def test_visit_and_stay_agents_finish_too_and_the_trace_says_how_far_a_visit_got():
    s = scenario(
        "  scout: {capabilities: [sense], motion: omni, start: 10, visit: [16, 28, 12]}\n"
        "  walker: {capabilities: [push], motion: heading, start: 28, heading: E,"
        " patrol: [34, 10]}\n"
        "  sitter: {capabilities: [], motion: omni, start: 30, stay: 30}\n",
        "  - {cell: 14, type: door}",
        "    #########\n    #.......#\n    #...#...#\n    #.......#\n    #########\n",
    )
    result = simulate(s, RunOptions(cycles=1))
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(s, result.trace)
    visits = [
        (e["cell"], e["targets"], e["of"])
        for _, e in events(result.trace, "goal_reached", agent="scout")
    ]
    assert visits == [(16, 1, 3), (28, 2, 3), (12, 3, 3)]
    assert {t.agents["sitter"].cell for t in result.trace.ticks} == {30}
    assert result.trace.ticks[-1].agents["scout"].goal == "visit [16, 28, 12]: done"
    ((_, pushed),) = events(result.trace, "objectives_pushed")
    assert pushed["objectives"]["sitter"] == "stay at 30"


def test_objectives_are_types_that_describe_themselves_and_round_trip_through_json():
    kinds = [Patrol(28, 58), Visit((16, 28, 12)), Stay(30), Wait(), Reach((35, 33))]
    assert [o.describe() for o in kinds] == [
        "patrol [28, 58]",
        "visit [16, 28, 12]",
        "stay at 30",
        "wait",
        "reach one of [35, 33]",
    ]
    assert [Objective.from_json(o.to_json()) for o in kinds] == kinds
    # a trace header's record names its kind and cells: a bad one says what is wrong
    with pytest.raises(ValueError, match="unknown objective 'dance'; objectives are: patrol"):
        Objective.from_json({"kind": "dance", "cells": []})
    with pytest.raises(ValueError, match=r"patrol cannot have the cells \[1, 2, 3\]"):
        Objective.from_json({"kind": "patrol", "cells": [1, 2, 3]})
    with pytest.raises(ValueError, match="a list of cells, not 'abc'"):
        Objective.from_json({"kind": "visit", "cells": "abc"})


def test_a_helper_never_waits_for_an_obstacle_whose_helper_waits_for_it():
    """The quadcopter senses 41 for Digit, then is blocked by the door at 47 that Digit is
    sent to open; Digit, on its way, meets 41: waiting for the quadcopter would be a circle."""
    from teamsynth.runtime.violation_resolution import Avoid, Join, violation_resolution

    s = scenario(THREE, "  - {cell: 41, type: uncertain}\n  - {cell: 47, type: door}", DOOR_MAP)
    world = World.initial(s).discover(41).discover(47)
    patrol = Patrol(1, 2)
    stack = ObjectiveStack().push(Frame(41, "near", "quad", {"near": patrol, "quad": patrol}))
    stack = stack.push(Frame(47, "quad", "near", {"quad": patrol, "near": Wait()}))
    states = {a.name: a.start for a in s.agents}
    decided = violation_resolution(world, stack, world.obstacles[41], states, "near", "nearest")
    assert isinstance(decided, Avoid)
    # an agent no one waits for joins the wait as before
    decided = violation_resolution(world, stack, world.obstacles[41], states, "far", "nearest")
    assert isinstance(decided, Join) and decided.frame.obstacle == 41
