"""Coordination that finishes and says what happened (issue 10, point 8): each run ends in a
true outcome, for the true reason, as soon as that outcome is certain."""

from __future__ import annotations

from pathlib import Path

import pytest

from support.builders import scenario_from_yaml
from support.cli_run import assert_one_error_line, run
from support.trace_checks import check_trace, events
from teamsynth.errors import SynthesisTimeout
from teamsynth.runtime.events import Livelock, TickLimit
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.scenario.load import load_scenario, parse_scenario
from teamsynth.synth.result import SynthOptions

ROOT = Path(__file__).parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.mark.parametrize("coordination", ["resynthesis", "assignable"])
def test_a_synthesis_timeout_is_a_tool_failure_not_an_operator_call(coordination):
    door = load_scenario(SCENARIOS / "door.yaml")
    options = RunOptions(coordination=coordination, synth=SynthOptions(timeout=1e-9))
    with pytest.raises(SynthesisTimeout, match=r"timed out after 1e-09 s while .*controller"):
        simulate(door, options)


def test_simulate_with_a_tiny_timeout_exits_2_naming_what_timed_out():
    result = run("simulate", SCENARIOS / "door.yaml", "-q", "--timeout", "0.000001")
    assert_one_error_line(result, r"error: timed out after 1e-06 s while .*, synthesizing .*")


OPEN_ROOM = "    #######\n    #.....#\n    #.....#\n    #.....#\n    #.....#\n    #######\n"


def scenario(agents: str, hidden: str = "", map_: str = OPEN_ROOM, name: str = "t"):
    return scenario_from_yaml(map_, agents, hidden, name)


LONE_QUAD = "  quad: {capabilities: [fly, sense], motion: omni, start: 17, patrol: [8, 33]}\n"


def test_reaching_the_tick_limit_is_its_own_outcome_and_not_a_success(monkeypatch):
    from teamsynth.runtime.automaton_controller import AutomatonController

    monkeypatch.setattr(AutomatonController, "successor", lambda self, observed={}: self.node)
    result = simulate(scenario(LONE_QUAD), RunOptions(max_ticks=6, deadlock_ticks=50))
    assert result.outcome is Outcome.TICK_LIMIT and result.outcome.exit_code != 0
    assert result.trace.ticks[-1].tick == 6
    assert result.trace.header["options"]["max_ticks"] == 6
    assert [(t, e) for t, e in result.trace.events(TickLimit)] == [(6, TickLimit(6))]
    # --steps asks for a number of ticks: running them is a success
    asked = simulate(scenario(LONE_QUAD), RunOptions(steps=6))
    assert asked.outcome is Outcome.STEP_LIMIT and asked.outcome.exit_code == 0
    assert asked.trace.events(TickLimit) == []


def test_agents_that_move_without_progress_are_a_livelock(monkeypatch):
    """The quadcopter steps off its start and back forever: it moves every tick (no
    deadlock) but never reaches a patrol cell; at tick 2 it is back where tick 0 had it."""
    from teamsynth.runtime.automaton_controller import AutomatonController

    def back_and_forth(self, observed=None):
        if self.node != 0:
            return 0
        here = self.values(0)
        return next(n for n in self.automaton.nodes[0].trans if self.values(n) != here)

    monkeypatch.setattr(AutomatonController, "successor", back_and_forth)
    result = simulate(scenario(LONE_QUAD), RunOptions())
    assert result.outcome is Outcome.LIVELOCK and result.outcome.exit_code == 1
    assert result.trace.ticks[-1].tick == 2
    assert len({t.agents["quad"].cell for t in result.trace.ticks}) == 2
    assert result.message.startswith("livelock: the team is where it was at tick 0")
    assert result.trace.events(Livelock) == [(2, Livelock(0))]


def test_waiting_in_place_is_left_to_the_deadlock_bound(monkeypatch):
    from teamsynth.runtime.automaton_controller import AutomatonController

    monkeypatch.setattr(AutomatonController, "successor", lambda self, observed={}: self.node)
    result = simulate(scenario(LONE_QUAD), RunOptions(deadlock_ticks=4))
    assert result.outcome is Outcome.DEADLOCK and result.trace.ticks[-1].tick == 4


def test_simulate_max_ticks_ends_the_run_with_a_non_zero_exit():
    result = run("simulate", SCENARIOS / "door.yaml", "-q", "--max-ticks", "3", "--json")
    assert result.exit_code == 1, result.output
    assert '"tick limit"' in result.stdout


#: Digit's corridor (cells 10, 19, 28) runs through an uncertain region whose resolution
#: states are the corridor's own cells; the quadcopter patrols a room walled off from it.
CUT_OFF = "    #########\n    #.#.....#\n    #.#.....#\n    #.#.....#\n    #########\n"
UNCERTAIN_19 = "[{cell: 19, type: uncertain, traversable: true}]"


def cut_off(quad_capabilities: str):
    return scenario(
        "  digit: {capabilities: [push], motion: omni, start: 10, patrol: [10, 28]}\n"
        f"  quad: {{capabilities: [{quad_capabilities}], motion: omni, start: 12,"
        " patrol: [12, 34]}\n",
        UNCERTAIN_19,
        CUT_OFF,
    )


@pytest.mark.parametrize("rule", ["nearest", "first"])
def test_a_capable_agent_that_cannot_reach_a_resolution_state_is_the_reason_given(rule):
    result = simulate(cut_off("fly, sense"), RunOptions(assign=rule))
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert result.message == (
        "operator needed: quad can sense the uncertain at cell 19 but it cannot reach any of "
        "its resolution states [10, 28] with what is known now; it blocks digit's objective "
        "patrol [10, 28]"
    )
    assert events(result.trace, "helper_assigned") == []
    ((_, needed),) = events(result.trace, "operator_needed")
    assert (needed["agent"], needed["cell"], needed["obstacle"]) == ("digit", 19, "uncertain")


def test_no_agent_with_the_capability_is_the_reason_given_when_none_has_it():
    result = simulate(cut_off("fly"), RunOptions())
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert result.message.startswith(
        "operator needed: no other agent has the capability to sense the uncertain at cell 19"
    )


#: two rooms that share no cell, each with a door only a pusher opens; the left conflict is
#: pushed first, the right one on top of it, and the left door opens first
TWO_ROOMS = """\
    #################
    #...#...#...#...#
    #...#...#...#...#
    #.......#.......#
    #...#...#...#...#
    #################
"""
TWO_DOORS = "[{cell: 55, type: door}, {cell: 63, type: door}]"
TWO_PAIRS = """\
  quadL: {capabilities: [fly], motion: omni, start: 52, patrol: [52, 58]}
  pushL: {capabilities: [push], motion: omni, start: 18, stay: true}
  quadR: {capabilities: [fly], motion: omni, start: 60, patrol: [60, 66]}
  pushR: {capabilities: [push], motion: omni, start: 32, stay: true}
"""


def test_an_agent_resumes_as_soon_as_its_own_obstacle_is_resolved():
    s = scenario(TWO_PAIRS, TWO_DOORS, TWO_ROOMS)
    result = simulate(s, RunOptions(cycles=1))
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(s, result.trace)
    pushed = [(t, e["depth"]) for t, e in events(result.trace, "objectives_pushed")]
    assert [depth for _, depth in pushed] == [1, 2]  # the left conflict is below
    ((opened_left, _),) = events(result.trace, "resolved", cell=55)
    ((opened_right, _),) = events(result.trace, "resolved", cell=63)
    assert opened_left < opened_right
    pops = events(result.trace, "objectives_popped")
    (t, first), (_, second) = pops
    assert t == opened_left and first["depth"] == 1
    assert first["objectives"]["quadL"] == "patrol [52, 58]"
    assert first["objectives"]["quadR"] == "wait"
    assert second["depth"] == 0
    # from that tick on quadL pursues its patrol again, while quadR still waits
    at_pop = result.trace.ticks[opened_left].agents
    assert at_pop["quadL"].goal.startswith("patrol") and at_pop["quadR"].goal.startswith("wait")


def test_an_obstacle_known_from_afar_that_blocks_an_objective_goes_to_violation_resolution():
    """Digit senses region 60 from 59 and keeps out of it; once 34 turns out to be a wall,
    60 is what stands between Digit and its patrol: the quadcopter is sent to sense it."""
    scouting = load_scenario(SCENARIOS / "scouting.yaml")
    result = simulate(scouting, RunOptions(sensing_range=1, cycles=1))
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(scouting, result.trace)
    ((found, _),) = events(result.trace, "discovered", cell=60)
    asked = [(t, e["cell"]) for t, e in events(result.trace, "help_requested", agent="digit")]
    assert [cell for _, cell in asked] == [34, 60]
    assert asked[1][0] > found  # not when it was seen, but when it blocks the objective
    assert [e["agent"] for _, e in events(result.trace, "resolved", cell=60)] == ["quad"]


def test_operator_needed_for_an_obstacle_known_from_afar_names_it_and_the_objective():
    text = (SCENARIOS / "scouting.yaml").read_text()
    text = text.replace(
        "  uncertain: {action: sense, resolve_at: neighbours}",
        "  uncertain: {action: sense, resolve_at: neighbours}\n"
        "  rubble:    {action: lift, resolve_at: neighbours}",
    ).replace("{cell: 60, type: uncertain, traversable: true}", "{cell: 60, type: rubble}")
    result = simulate(parse_scenario(text, "rubble.yaml"), RunOptions(sensing_range=1))
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert result.message == (
        "operator needed: no other agent has the capability to lift the rubble at cell 60; "
        "it blocks digit's objective patrol [41, 49]"
    )
    ((_, needed),) = events(result.trace, "operator_needed")
    assert (needed["cell"], needed["obstacle"]) == (60, "rubble")


THREE_AGENTS = ROOT / "tests" / "scenarios" / "three_agents.yaml"


@pytest.mark.parametrize(
    "coordination,ends",
    [
        ("resynthesis", {Outcome.COMPLETED}),
        # the assignable specs never learn the wall: the pusher's strategy keeps heading into
        # it, and the run must say so instead of running to the tick limit
        ("assignable", {Outcome.COMPLETED, Outcome.LIVELOCK, Outcome.DEADLOCK}),
    ],
)
def test_three_agents_and_two_obstacles_end_well_before_the_tick_limit(coordination, ends):
    s = load_scenario(THREE_AGENTS)
    result = simulate(s, RunOptions(coordination=coordination))
    assert result.outcome in ends, result.message
    assert result.trace.ticks[-1].tick < 200
    check_trace(s, result.trace)
    assert {e["cell"] for _, e in events(result.trace, "discovered")} == {20, 22}


def test_assignable_coordination_asks_a_backend_for_strategies_in_memory_not_for_its_name():
    """The backend's declared capability decides, so a builtin-named stand-in without it is
    refused and one named otherwise with it is taken."""
    import dataclasses

    from teamsynth.errors import TeamsynthError
    from teamsynth.runtime.assignable import AssignableCoordination
    from teamsynth.synth.builtin import BuiltinBackend

    door = load_scenario(SCENARIOS / "door.yaml")
    builtin = BuiltinBackend()
    kept = builtin.capabilities
    without = type("Lookalike", (BuiltinBackend,), {})()
    without.capabilities = dataclasses.replace(kept, in_memory=False)
    with pytest.raises(TeamsynthError, match="keeps its strategies in memory, as builtin does"):
        AssignableCoordination(door, without, SynthOptions())
    renamed = type("Renamed", (BuiltinBackend,), {"name": "other"})()
    assert renamed.name == "other" and renamed.capabilities.in_memory
    AssignableCoordination(door, renamed, SynthOptions())
