"""The paper's three case studies (and the authors' two door variants), told by their traces."""

from __future__ import annotations

import pytest

from support.scenario_cases import RUNS, ScenarioRun, scenario_run
from support.trace_checks import cells_of, check_trace, events
from teamsynth.runtime.executor import Outcome, RunOptions, RunResult, simulate
from teamsynth.scenario.load import parse_scenario


def run(name: str) -> RunResult:
    return scenario_run(name).run()


def kinds(result: RunResult, *wanted: str) -> list[tuple[str, dict]]:
    """The coordination events of a run, in order, as (kind, event)."""
    return [(e["event"], e) for _, e in result.trace.events() if e["event"] in wanted]


COORDINATION = (
    "discovered",
    "helper_assigned",
    "objectives_pushed",
    "resolved",
    "objectives_popped",
)


COMPLETING = [r for r in RUNS if r.expected is Outcome.COMPLETED]


@pytest.mark.parametrize("case", COMPLETING, ids=lambda r: r.name)
def test_every_completing_run_is_safe_and_each_agent_finishes_its_patrol_cycles(
    case: ScenarioRun,
):
    result = case.run()
    assert result.outcome is Outcome.COMPLETED, result.message
    scenario = case.case.scenario()
    check_trace(scenario, result.trace)
    for agent in scenario.agents:
        cycles = [e["cycles"] for _, e in events(result.trace, "goal_reached", agent=agent.name)]
        assert max(cycles) >= case.options.cycles, f"{agent.name} completed {cycles}"
        assert result.trace.ticks[-1].agents[agent.name].stack == 0


def test_quadcopter_waits_outside_door_while_digit_opens_it():
    result = run("door")
    ((tick, found),) = events(result.trace, "discovered")
    assert found == {
        "event": "discovered",
        "agent": "quad",
        "cell": 47,
        "obstacle": "door",
        "from": 46,
    }
    ((resolved_at, resolved),) = events(result.trace, "resolved")
    assert resolved["agent"] == "digit" and resolved["cell"] == 47
    assert resolved["outcome"] == "opened"
    # the quadcopter stays at 46 from the discovery until the door is open
    assert set(cells_of(result.trace, "quad")[tick : resolved_at + 1]) == {46}
    ((_, helper),) = events(result.trace, "helper_assigned")
    assert helper["agent"] == "digit"
    ((_, pushed),) = events(result.trace, "objectives_pushed")
    assert pushed["objectives"] == {"quad": "wait", "digit": "reach one of [47]"}
    ((popped_at, popped),) = events(result.trace, "objectives_popped")
    assert popped_at == resolved_at
    assert popped["objectives"] == {"quad": "patrol [54, 49]", "digit": "patrol [58, 28]"}
    # the quadcopter goes through the door afterwards
    assert 47 in cells_of(result.trace, "quad")[resolved_at:]


def test_quadcopter_scouts_ahead_of_digit_twice():
    result = run("scouting")
    seen = [
        (k, e.get("agent"), e.get("cell"), e.get("from"), e.get("outcome"))
        for k, e in kinds(result, "discovered", "resolved")
    ]
    assert seen[0] == ("discovered", "digit", 34, 33, None)
    assert seen[1][:3] == ("resolved", "quad", 34) and seen[1][4] == "not traversable"
    assert seen[1][3] in (33, 35)  # sensed from a free neighbour of 34
    assert seen[2] == ("discovered", "digit", 60, 59, None)
    assert seen[3][:3] == ("resolved", "quad", 60) and seen[3][4] == "traversable"
    assert seen[3][3] in (59, 61, 47, 73)
    assert len(seen) == 4
    # once 34 is known to be a wall Digit never enters it; once 60 is free Digit uses it
    assert 34 not in cells_of(result.trace, "digit")
    ((sensed_at, _),) = events(result.trace, "resolved", cell=60)
    assert 60 in cells_of(result.trace, "digit")[sensed_at:]
    for _, e in events(result.trace, "helper_assigned"):
        assert e["agent"] == "quad"


def test_chain_of_conflicts_nests_on_the_objective_stack():
    result = run("chain")
    seen = [
        (k, e.get("agent"), e.get("cell"), e.get("depth")) for k, e in kinds(result, *COORDINATION)
    ]
    assert seen == [
        ("discovered", "digit", 43, None),
        ("helper_assigned", "quad", 43, None),
        ("objectives_pushed", None, None, 1),
        ("discovered", "quad", 47, None),
        ("helper_assigned", "digit", 47, None),
        ("objectives_pushed", None, None, 2),
        ("resolved", "digit", 47, None),
        ("objectives_popped", None, None, 1),
        ("resolved", "quad", 43, None),
        ("objectives_popped", None, None, 0),
    ]
    ((_, first),) = events(result.trace, "discovered", cell=43)
    ((_, second),) = events(result.trace, "discovered", cell=47)
    assert first["from"] == 44 and second["from"] == 48
    ((_, sensed),) = events(result.trace, "resolved", cell=43)
    assert sensed["outcome"] == "traversable" and sensed["from"] in (42, 44)
    popped = [e["objectives"] for _, e in events(result.trace, "objectives_popped")]
    assert popped[0] == {"quad": "reach one of [44, 42]", "digit": "wait"}
    assert popped[1] == {"quad": "patrol [22, 76]", "digit": "patrol [41, 45]"}
    depths = {t.agents["digit"].stack for t in result.trace.ticks}
    assert depths == {0, 1, 2}


NOBODY_PUSHES = """\
name: nobody-pushes
grid:
  map: |
    #######
    #..#..#
    #.....#
    #..#..#
    #######
obstacle_types:
  door: {action: push, resolve_at: self}
hidden:
  - {cell: 17, type: door}
agents:
  quad: {capabilities: [fly, sense], motion: omni, start: 8, patrol: [8, 12]}
"""


def test_a_door_nobody_can_open_ends_with_operator_needed_naming_it():
    result = simulate(parse_scenario(NOBODY_PUSHES, "nobody.yaml"), RunOptions())
    assert result.outcome is Outcome.OPERATOR_NEEDED
    assert result.outcome.exit_code == 1
    assert "door at cell 17" in result.message and "quad" in result.message
    ((_, e),) = events(result.trace, "operator_needed")
    assert e["agent"] == "quad" and e["cell"] == 17 and e["obstacle"] == "door"
    assert e["objective"] == "patrol [8, 12]"
    assert result.trace.end["outcome"] == "operator needed"


def assignable(name: str) -> RunResult:
    return run(f"{name}-assignable")


def test_assignable_door_holds_the_quadcopter_and_sends_digit_without_resynthesis():
    result = assignable("door")
    assert result.outcome is Outcome.COMPLETED, result.message
    # one synthesis per agent, at the start; the coordination layer only sets inputs
    assert [t for t, _ in events(result.trace, "synthesis")] == [0, 0]
    ((tick, found),) = events(result.trace, "discovered")
    assert (found["agent"], found["cell"], found["from"]) == ("quad", 47, 46)
    set_at_discovery = [e for t, e in events(result.trace, "inputs_set") if t == tick]
    assert {"event": "inputs_set", "agent": "quad", "wait": True, "goal": None} in set_at_discovery
    assert {"event": "inputs_set", "agent": "digit", "wait": False, "goal": 47} in set_at_discovery
    ((resolved_at, resolved),) = events(result.trace, "resolved")
    assert resolved["agent"] == "digit" and resolved["outcome"] == "opened"
    assert set(cells_of(result.trace, "quad")[tick : resolved_at + 1]) == {46}


def test_assignable_scouting_senses_both_regions_and_steers_digit_around_the_wall():
    result = assignable("scouting")
    assert result.outcome is Outcome.COMPLETED, result.message
    assert [t for t, _ in events(result.trace, "synthesis")] == [0, 0]
    seen = [
        (k, e.get("agent"), e.get("cell"), e.get("outcome"))
        for k, e in kinds(result, "discovered", "resolved")
    ]
    assert seen == [
        ("discovered", "digit", 34, None),
        ("resolved", "quad", 34, "not traversable"),
        ("discovered", "digit", 60, None),
        ("resolved", "quad", 60, "traversable"),
    ]
    assert 34 not in cells_of(result.trace, "digit")
