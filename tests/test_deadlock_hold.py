"""Deadlock resolution's last resort (runtime/deadlock_hold.py): where the moves the strategies
allow cannot part two agents standing still, one is held still and the other resynthesized to
pass it as a blocked cell; a true deadlock still ends as one. Expectations come from the
traces' events and the maps, not from copied tick numbers."""

from __future__ import annotations

from support.scenario_cases import scenario_run
from support.trace_checks import check_trace, events
from teamsynth.runtime.deadlock_hold import engage, pairs
from teamsynth.runtime.deadlock_resolution import Crossing
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.runtime.progress import Progress
from teamsynth.runtime.task_replanning import ObjectiveStack
from teamsynth.runtime.team import Team
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Motion, Reach
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions


def holds(trace) -> list[tuple[int, int, dict]]:
    """Each hold: the tick it began, the tick it ended (released, or the run's last), and
    its `held` event."""
    began = events(trace, "held")
    ended = events(trace, "released")
    last = trace.ticks[-1].tick
    out = []
    for tick, e in began:
        end = next((t for t, r in ended if t >= tick and r["agent"] == e["agent"]), last)
        out.append((tick, end, e))
    return out


def test_two_digits_between_3x3_rooms_complete_one_held_while_the_other_passes():
    run = scenario_run("doorway_digits_small")
    result = run.run()
    assert result.outcome is Outcome.COMPLETED, result.message
    scenario = run.case.scenario()
    check_trace(scenario, result.trace)  # no shared cell, no swap, every step a legal move
    found = holds(result.trace)
    assert found and {e["agent"] for _, _, e in found} == {"west", "east"}  # roles rotate
    by_tick = {t.tick: t for t in result.trace.ticks}
    for began, ended, e in found:
        held, passer, cell = e["agent"], e["to"], e["cell"]
        assert by_tick[began - 1].agents[held].cell == cell  # held where it stood
        for t in range(began, ended):
            # the held agent stays, the passer keeps out of its cell
            assert by_tick[t].agents[held].cell == cell
            assert by_tick[t].agents[passer].cell != cell
    # each hold is resynthesized: the held agent to wait, the passer for its objective
    for began, _, e in found:
        made = events(result.trace, "synthesis")
        at = {s["agent"]: s["objective"] for t, s in made if t == began}
        assert at[e["agent"]] == "wait" and at[e["to"]] != "wait"
    # and every goal of both patrols is reached, twice round
    reached = {
        a: [e["cell"] for _, e in events(result.trace, "goal_reached", agent=a)]
        for a in ("west", "east")
    }
    assert reached["west"][:4] == [19, 25, 19, 25] and reached["east"][:4] == [25, 19, 25, 19]


def test_the_other_scenarios_need_no_hold():
    for name in ("doorway_digits", "doorway", "three_walkers", "corridor_bay"):
        trace = scenario_run(name).run().trace
        assert not events(trace, "held") and not events(trace, "released"), name


def test_a_corridor_with_no_bay_is_still_a_deadlock_at_once():
    result = scenario_run("corridor").run()
    assert result.outcome is Outcome.DEADLOCK
    assert result.trace.ticks[-1].tick == 0 and not events(result.trace, "held")


CORRIDOR = scenario_run("corridor").case.scenario()


def corridor_team(cells: dict[str, int]) -> tuple[Team, Crossing]:
    """West and east face to face in the corridor, both standing, each heading past the
    other (west for 16, east for 10)."""
    names = list(cells)
    scouting = {n: Progress(scout=True) for n in names}
    team = Team(
        World.initial(CORRIDOR),
        dict(cells),
        {},
        {a.name: a.objective for a in CORRIDOR.agents},
        ObjectiveStack(),
        scouting,
    )
    crossing = Crossing(
        CORRIDOR.grid,
        names,
        dict(cells),
        {n: Motion.OMNI for n in names},
        {"west": frozenset({16}), "east": frozenset({10})},
        {n: () for n in names},
        {n: frozenset(names) - {n} for n in names},
        frozenset(names),
        {},
    )
    return team, crossing


def test_no_hold_parts_two_walkers_that_must_pass_each_other_in_a_corridor():
    team, crossing = corridor_team({"west": 12, "east": 13})
    assert pairs(crossing, team.progress, frozenset()) == [("west", "east"), ("east", "west")]
    engaged, tried, spent = engage(
        team, crossing, frozenset(), get_backend("builtin"), SynthOptions()
    )
    # each passer's objective, and its next target alone, is unrealizable past the other
    assert engaged is None and tried == {("west", "east"), ("east", "west")}
    # those four syntheses are handed back for the trace, none of them adopted
    assert [(s.agent, s.objective.kind) for s in spent] == [
        ("west", "patrol"),
        ("west", "reach"),
        ("east", "patrol"),
        ("east", "reach"),
    ]
    assert all(s.controller is None for s in spent)
    # and a pair tried once is not tried again until someone reaches a goal
    assert pairs(crossing, team.progress, tried) == []


def test_a_passer_whose_objective_is_blocked_by_the_held_agent_reaches_its_next_target():
    """Back to back in the corridor, each heading for its own end: each patrol needs the
    other's end, blocked while it is held, but the next target alone is not."""
    team, crossing = corridor_team({"west": 12, "east": 13})
    crossing = Crossing(
        crossing.grid,
        crossing.order,
        crossing.states,
        crossing.motions,
        {"west": frozenset({10}), "east": frozenset({16})},
        crossing.avoided,
        crossing.avoids,
        crossing.still,
        {},
    )
    team = team.replace(progress={n: Progress() for n in ("west", "east")})
    engaged, _, spent = engage(team, crossing, frozenset(), get_backend("builtin"), SynthOptions())
    # west passes first (fewest goals, then the scenario's order), for its next target only
    assert engaged is not None and spent == ()
    hold = engaged.hold
    assert (hold.passer, hold.held, hold.cell, hold.reach) == ("west", "east", 13, True)
    # its own objective first, unrealizable past east: recorded with the two adopted
    own, passing, waiting = engaged.syntheses
    assert own.objective == team.objectives["west"] and own.controller is None
    assert passing.objective == Reach((10,)) and passing.controller is not None
    # the held agent a blocked cell, not a teammate: no input for it
    assert 13 in passing.controller.avoided and not passing.controller.encoding.other_cells
    assert waiting.objective.kind == "wait" and waiting.controller is not None


def test_a_hold_that_is_never_released_ends_the_run_in_a_deadlock(monkeypatch):
    """A bound on the releases tried, so a pair that cannot be resumed ends as a deadlock,
    never a hang nor the tick limit."""
    monkeypatch.setattr("teamsynth.runtime.executor.release", lambda *a: (None, ()))
    run = scenario_run("doorway_digits_small")
    result = simulate(run.case.scenario(), RunOptions())
    assert result.outcome is Outcome.DEADLOCK, result.message
    assert "could not be released" in result.message
    assert result.trace.ticks[-1].tick < RunOptions().max_ticks
    check_trace(run.case.scenario(), result.trace)
