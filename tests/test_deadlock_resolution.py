"""Teammates that avoid each other never stall where their tasks do not conflict (issue 11,
point 4): a progress-preferring choice among the strategy's moves, right of way with a yield
to a pocket, and a true deadlock reported as one. Expectations come from the traces' events
and the maps, not from copied tick numbers."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import pytest

from support.scenario_cases import scenario_run
from support.trace_checks import check_no_collisions, check_trace, events
from support.verified import solve_verified
from teamsynth.compiler.compile import compile_agent
from teamsynth.compiler.encoding import encode
from teamsynth.runtime.deadlock_resolution import Crossing, press_on, standing
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.runtime.progress_choice import ProgressChoice, distances
from teamsynth.runtime.resynthesis import synthesize
from teamsynth.runtime.symbolic_controller import SymbolicController
from teamsynth.runtime.trace import AgentSnapshot, Tick, Trace
from teamsynth.runtime.world import World
from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import Heading, Motion, Stay
from teamsynth.scenario.motion import Pose
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions, Verdict

BAY = parse_scenario(
    """\
name: bay
grid:
  map: |
    #########
    ####.####
    #.......#
    #########
agents:
  west: {capabilities: [walk], motion: omni, start: 19, patrol: [19, 25], others: avoid}
  east: {capabilities: [walk], motion: omni, start: 25, patrol: [25, 19], others: avoid}
"""
)


def crossing(cells, targets, still=("west", "east"), avoids=None, holding=None, grid=BAY.grid):
    names = list(cells)
    return Crossing(
        grid,
        names,
        cells,
        {n: Motion.OMNI for n in names},
        {n: frozenset(t) for n, t in targets.items()},
        {n: () for n in names},
        avoids or {n: frozenset(names) - {n} for n in names},
        frozenset(still),
        holding or {},
    )


def test_the_agent_with_the_only_pocket_gives_way_though_it_has_right_of_way():
    # head on at 22 and 23; the bay (13) is above west's cell, east has nothing behind it
    c = crossing({"west": 22, "east": 23}, {"west": {25}, "east": {19}})
    assert c.pocket("east", "west") is None
    assert c.gives_way_to("west") == ("east", (13, 13))
    assert c.gives_way_to("east") is None


def test_with_pockets_on_both_sides_the_later_agent_gives_way():
    grid = parse_scenario(
        "name: b2\ngrid:\n  map: |\n    #########\n    ###.#.###\n    #.......#\n"
        "    #########\nagents:\n  a: {capabilities: [walk], motion: omni, start: 19, "
        "patrol: [19, 25]}\n"
    ).grid
    c = crossing({"west": 21, "east": 23}, {"west": {25}, "east": {19}}, grid=grid)
    assert c.gives_way_to("west") is None
    assert c.gives_way_to("east") == ("west", (14, 14))


def test_a_pocket_is_one_the_agents_motion_model_reaches():
    grid = parse_scenario(
        "name: nook\ngrid:\n  map: |\n    #########\n    #.#######\n    #.......#\n"
        "    #########\nagents:\n  a: {capabilities: [walk], motion: omni, start: 19, "
        "patrol: [19, 25]}\n"
    ).grid
    targets = {"west": {25}, "east": {19}}
    omni = crossing({"west": 20, "east": 21}, targets, grid=grid)
    assert omni.pocket("west", "east") == (10, 19)  # back to 19, then up into the nook
    digit = replace(
        omni,
        states={"west": Pose(20, Heading.E, True), "east": 21},
        motions={"west": Motion.HEADING, "east": Motion.OMNI},
    )
    assert digit.pocket("west", "east") is None  # a Digit facing east never backs out


def test_a_digit_may_not_step_to_face_a_digit_nose_to_nose():
    targets = {"west": {25}, "east": {19}}
    east = Pose(22, Heading.W, False)
    c = replace(
        crossing({"west": 20, "east": 22}, targets),
        states={"west": Pose(20, Heading.E, True), "east": east},
        motions={"west": Motion.HEADING, "east": Motion.HEADING},
    )
    assert c.head_on("west", Pose(21, Heading.E, True))  # 22 ahead, east facing back
    assert c.head_on("west", Pose(21, Heading.E, False))
    assert not c.head_on("west", Pose(20, Heading.E, False))  # a cell short
    assert not c.head_on("west", Pose(12, Heading.N, True))  # turned off
    turned = replace(c, states={**c.states, "east": Pose(22, Heading.E, False)})
    assert not turned.head_on("west", Pose(21, Heading.E, True))  # east faces away
    blind = replace(c, avoids={"west": frozenset(), "east": frozenset()})
    assert not blind.head_on("west", Pose(21, Heading.E, True))
    assert not crossing({"west": 20, "east": 22}, targets).head_on("west", 21)  # omni


class Accepting:
    """A controller whose winning set accepts every move (what `press_on` picks among)."""

    def __init__(self, motion: Motion):
        self.encoding = SimpleNamespace(motion=motion)

    def accepts(self, state, inputs):
        return SimpleNamespace(state=state)


def test_a_digit_facing_away_from_its_target_goes_first_by_setting_off_to_turn_round():
    grid = scenario_run("doorway").case.scenario().grid
    digit = Pose(20, Heading.W, False)  # 25 lies east; a stopped Digit restarts straight on
    c = replace(
        crossing({"west": 20, "east": 34}, {"west": {25}, "east": {16}}, grid=grid),
        states={"west": digit, "east": 34},
        motions={"west": Motion.HEADING, "east": Motion.OMNI},
    )
    step = press_on(c, "west", digit, Accepting(Motion.HEADING), {})
    # 19 is farther by cells, nearer by moves: from there it turns up into the room and round
    assert step is not None and step[0] == Pose(19, Heading.W, True)
    # an omni agent takes the nearer cell, as before
    omni = crossing({"west": 20, "east": 34}, {"west": {25}, "east": {16}}, grid=grid)
    assert press_on(omni, "west", 20, Accepting(Motion.OMNI), {})[0] == 21


def test_holding_still_is_a_stop_for_a_digit():
    assert standing(Pose(21, Heading.E, True)) == Pose(21, Heading.E, False)
    assert standing(Pose(21, Heading.E, False)) == Pose(21, Heading.E, False)
    assert standing(21) == 21


def test_no_one_gives_way_to_an_agent_that_moved_or_that_does_not_keep_clear_of_it():
    targets = {"west": {25}, "east": {19}}
    moving = crossing({"west": 22, "east": 23}, targets, still=("west",))
    assert moving.gives_way_to("west") is None
    blind = crossing(
        {"west": 22, "east": 23}, targets, avoids={"west": frozenset(), "east": frozenset()}
    )
    assert blind.gives_way_to("west") is None and blind.gives_way_to("east") is None


def test_a_pocket_is_held_until_the_teammate_has_passed_it():
    c = crossing({"west": 13, "east": 22}, {"west": {25}, "east": {19}}, holding={"west": "east"})
    assert c.keeps_waiting("west", 22)  # where east stands
    passed = replace(c, states={"west": 13, "east": 21})
    assert passed.keeps_waiting("west", 22) is False  # behind east now: off its way


def test_the_progress_choice_takes_the_nearest_allowed_move_and_keeps_the_extractions_on_ties():
    choice = ProgressChoice(BAY.grid)
    assert choice.choose([21, 22, 23], 21, frozenset({25}), ()) == 23
    assert choice.choose([13, 21, 23], 23, frozenset({22}), ()) == 23  # 21 and 23 tie
    # distances go round what is avoided: with 23 avoided, 25 is out of reach from 19
    assert 19 not in distances(BAY.grid, {25}, {23}) and distances(BAY.grid, {25}, ())[19] == 6


def test_the_progress_choice_only_takes_moves_the_strategy_allows():
    run = scenario_run("two_fliers")
    scenario = run.case.scenario()
    world = World.initial(scenario)
    others = {"east": 24}
    s = synthesize(
        world,
        "west",
        scenario.agent("west").objective,
        14,
        False,
        get_backend("builtin"),
        SynthOptions(),
        others=others,
    )
    controller = s.controller
    assert isinstance(controller, SymbolicController) and controller.prefer is not None
    least = replace(controller, prefer=None)
    cell, stayed = 14, 0
    for _ in range(8):
        inputs = controller.encoding.input_values(others)
        near = (cell, *scenario.grid.neighbours(cell))
        allowed = {c for c in near if least_allows(least, inputs, c)}
        nxt, controller = controller.propose(inputs)
        assert nxt in allowed
        stayed += nxt == cell
        cell, least = nxt, replace(controller, prefer=None)
    assert stayed < 8  # it heads for its patrol's cells


def least_allows(controller: SymbolicController, inputs, cell: int) -> bool:
    """Whether the strategy's move relation has a move to `cell` from here."""
    sym = controller.stepper.strategy.spec
    primed = encode(sym.inputs, {**controller.values(), **inputs}, primed=True)
    moves = sym.mgr.let({**controller.bits, **primed}, controller.stepper.moves[controller.rank])
    there = encode(
        [b for b in sym.outputs if b.startswith(controller.encoding.cell.name)],
        {controller.encoding.cell.name: cell},
        primed=True,
    )
    return sym.mgr.let(there, moves) != sym.mgr.false


def test_two_fliers_whose_patrols_never_meet_complete_without_any_resolution():
    result = scenario_run("two_fliers").run()
    assert result.outcome is Outcome.COMPLETED, result.message
    assert not events(result.trace, "gave_way") and not events(result.trace, "pressed_on")


def test_walkers_crossing_in_a_corridor_with_a_bay_both_complete_one_stepping_into_it():
    """The bay is cell 13, above corridor cell 22: each passes the other there. (With the
    attractor route's strategies they step into it by their own moves; with SLUGS's, west
    gives way into it.)"""
    result = scenario_run("corridor_bay").run()
    assert result.outcome is Outcome.COMPLETED, result.message
    cells = [{s.cell for s in t.agents.values()} for t in result.trace.ticks]
    assert {13, 22} in cells
    gave = [e for _, e in events(result.trace, "gave_way")]
    assert all(e["pocket"] == 13 for e in gave)


@pytest.mark.parametrize("name", ["doorway", "doorway_three"])
def test_walkers_crossing_at_a_doorway_complete_one_going_first(name):
    result = scenario_run(name).run()
    assert result.outcome is Outcome.COMPLETED, result.message
    assert events(result.trace, "pressed_on")
    check_trace(scenario_run(name).case.scenario(), result.trace)


def test_two_digits_at_a_doorway_both_cross_one_turning_off_the_others_way():
    run = scenario_run("doorway_digits")
    result = run.run()
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(run.case.scenario(), result.trace)
    gave = [e for _, e in events(result.trace, "gave_way")]
    assert gave and all(e["agent"] == "east" for e in gave)
    # never stuck nose to nose: east passes by facing west only on its way to turning off
    grid = run.case.scenario().grid

    def nose_to_nose(tick) -> bool:
        w, e = tick.agents["west"], tick.agents["east"]
        return (
            grid.neighbour(w.cell, Heading(w.heading)) == e.cell
            and grid.neighbour(e.cell, Heading(e.heading)) == w.cell
        )

    facing = [t.tick for t in result.trace.ticks if nose_to_nose(t)]
    assert all(b - a > 1 for a, b in zip(facing, facing[1:], strict=False)), facing


def test_a_corridor_with_no_bay_is_a_true_deadlock_at_once_not_an_operator_call():
    result = scenario_run("corridor").run()
    assert result.outcome is Outcome.DEADLOCK
    ((tick, deadlock),) = events(result.trace, "deadlock")
    assert tick == 0 and "keeping clear of east" in deadlock["reason"]
    assert "could alone" in result.message


@pytest.mark.parametrize("name", ["three_walkers", "three_fliers"])
def test_three_agents_that_all_avoid_each_other_complete(name):
    """Issue 11: three avoiding agents were unrealizable at tick 0 (two teammates taking
    turns in an agent's way); the walkers now give way to each other at the doorway."""
    run = scenario_run(name)
    result = run.run()
    assert result.outcome is Outcome.COMPLETED, result.message
    check_trace(run.case.scenario(), result.trace)
    if name == "three_walkers":  # (one that left its pocket keeps off the other's way)
        assert len({e["agent"] for _, e in events(result.trace, "gave_way")}) >= 2


def env_liveness(text: str) -> list[str]:
    """The ENV_LIVENESS formulas of a structured slugs spec."""
    lines = text.split("[ENV_LIVENESS]", 1)[1].split("\n[", 1)[0].splitlines()
    return [line for line in lines if line.strip() and not line.startswith("#")]


def apart_conditions(line: str) -> dict[int, set[tuple[str, int]]]:
    """The apart assumption read back: for each cell of the agent, the (teammate variable,
    cell) pairs it says are not taken once the teammates moved."""
    out: dict[int, set[tuple[str, int]]] = {}
    for part in line.split(") & (cell_"):
        here, clear = part.strip("()").removeprefix("cell_").split(" -> ")
        cell = int(here.split(" = ")[1])
        pairs = [c.strip("() ").split("' != ") for c in clear.split(" & ")]
        out[cell] = {(var, int(n)) for var, n in pairs}
    return out


def test_an_agent_with_two_teammates_to_keep_clear_of_assumes_they_leave_its_side():
    scenario = scenario_run("three_walkers").case.scenario()
    grid = scenario.grid
    compiled = compile_agent(scenario, "west")
    *targets, apart = env_liveness(compiled.structured)
    assert len(targets) == 4  # east's and north's patrol cells, as with one teammate
    expected = {
        m: {(v, n) for v in ("cell_east", "cell_north") for n in grid.neighbours(m)}
        for m in grid.free_cells
    }
    assert apart_conditions(apart) == expected
    # that assumption is what makes the patrol realizable: two teammates taking turns in
    # the doorway for ever meet every other assumption
    assert solve_verified(compiled.spec()).verdict is Verdict.REALIZABLE
    without = compiled.structured.replace(apart, "TRUE")
    assert solve_verified(parse_slugsin(compile_structured(without))).verdict is (
        Verdict.UNREALIZABLE
    )


def test_no_apart_assumption_with_one_teammate_and_none_next_to_a_resting_teammate():
    doorway = scenario_run("doorway").case.scenario()
    assert len(env_liveness(compile_agent(doorway, "west").structured)) == 2
    scenario = scenario_run("three_walkers").case.scenario()
    # north is to stay at 10 for good: the cells at or next to 10 (10, 11, 19) are exempt
    *_, apart = env_liveness(
        compile_agent(scenario, "west", other_objectives={"north": Stay(10)}).structured
    )
    free = set(scenario.grid.free_cells)
    assert set(apart_conditions(apart)) == free - {10, 11, 19}


def test_the_same_corridor_without_avoiding_is_not_a_deadlock():
    alone = BAY  # west alone reaches both ends; only the teammate made it impossible
    result = simulate(replace(alone, agents=alone.agents[:1]), RunOptions(cycles=1))
    assert result.outcome is Outcome.COMPLETED


def snap(cell: int) -> AgentSnapshot:
    return AgentSnapshot(cell, None, "patrol", 0)


@pytest.mark.parametrize(
    ("first", "second", "words"),
    [((22, 23), (23, 23), "both at 23"), ((22, 23), (23, 22), "swapped 22 and 23")],
)
def test_the_trace_check_refuses_two_walkers_in_one_cell_or_swapping(first, second, words):
    ticks = tuple(
        Tick(t, {"west": snap(w), "east": snap(e)}) for t, (w, e) in enumerate((first, second))
    )
    with pytest.raises(AssertionError, match=words):
        check_no_collisions(BAY, Trace({}, ticks))
