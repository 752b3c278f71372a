"""The scenario → GR(1) spec compiler: what each agent's spec says, and what its strategies do."""

from __future__ import annotations

import time

import pytest

from teamsynth.errors import TeamsynthError
from teamsynth.scenario.model import (
    Agent,
    Grid,
    Heading,
    HiddenObstacle,
    Motion,
    Objective,
    ObstacleType,
    ResolveAt,
    Scenario,
)
from teamsynth.slugs.structured import compile_structured
from teamsynth.spec import motion as mm
from teamsynth.spec.compile import (
    CompiledAgent,
    NotSupportedYet,
    SpecCompileError,
    agent_spec,
    compile_agent,
)
from teamsynth.spec.encoding import automaton_values
from teamsynth.synth.result import Verdict
from teamsynth.synth.symbolic import build
from verified import solve_verified

E, N = Heading.E, Heading.N
TYPES = (
    ObstacleType("door", "push", ResolveAt.SELF),
    ObstacleType("uncertain", "sense", ResolveAt.NEIGHBOURS),
)


def grid_of(*rows: str) -> Grid:
    cols = len(rows[0])
    walls = frozenset(
        r * cols + c for r, row in enumerate(rows) for c, ch in enumerate(row) if ch == "#"
    )
    return Grid(len(rows), cols, walls)


def quad(start: int, objective: Objective, **kw) -> Agent:
    return Agent("quad", frozenset({"fly", "sense"}), Motion.OMNI, start, None, objective, **kw)


def digit(start: int, heading: Heading, objective: Objective) -> Agent:
    return Agent("digit", frozenset({"push", "grab"}), Motion.HEADING, start, heading, objective)


def scenario(grid: Grid, *agents: Agent, hidden=()) -> Scenario:
    return Scenario("test", grid, TYPES, tuple(hidden), agents)


def patrol(a: int, b: int) -> Objective:
    return Objective("patrol", (a, b))


#:   0  1  2  3  4
#:   5  6  #  8  9
#:  10 11 12 13 14
#:  15 16  # 18 19
ROOMS = grid_of(".....", "..#..", ".....", "..#..")


def synthesize(compiled: CompiledAgent):
    return solve_verified(compiled.spec())


def cells_of(compiled: CompiledAgent, automaton) -> list[int]:
    name = compiled.encoding.cell.name
    return [int(v[name]) for v in automaton_values(automaton)]


def reachable(automaton) -> set[int]:
    todo = list(range(automaton.initial or 1))
    seen = set(todo)
    while todo:
        for j in automaton.nodes[todo.pop()].trans:
            if j not in seen:
                seen.add(j)
                todo.append(j)
    return seen


def has_cycle_avoiding(automaton, cells: list[int], target: int) -> bool:
    """Whether some reachable cycle of the automaton never passes `target` (Kahn's algorithm
    on the reachable nodes away from the target: a cycle is what cannot be peeled off)."""
    keep = {i for i in reachable(automaton) if cells[i] != target}
    indeg = {i: 0 for i in keep}
    for i in keep:
        for j in automaton.nodes[i].trans:
            if j in keep:
                indeg[j] += 1
    todo = [i for i, d in indeg.items() if d == 0]
    while todo:
        i = todo.pop()
        del indeg[i]
        for j in automaton.nodes[i].trans:
            if j in indeg:
                indeg[j] -= 1
                if indeg[j] == 0:
                    todo.append(j)
    return bool(indeg)


def play(automaton, steps: int) -> list[int]:
    """The one play of an input-free strategy (every node has one successor)."""
    node, out = 0, [0]
    for _ in range(steps):
        (node,) = automaton.nodes[node].trans
        out.append(node)
    return out


# --- patrol (eq. 6) ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "agent",
    [quad(0, patrol(4, 15)), digit(0, E, patrol(19, 5)), digit(10, E, patrol(3, 16))],
    ids=["omni", "heading", "heading-2"],
)
def test_patrol_automaton_visits_a_and_b_alternately_forever_on_every_path(agent):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name)
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    cells = cells_of(compiled, result.strategy)
    a, b = agent.objective.cells
    assert not has_cycle_avoiding(result.strategy, cells, a)
    assert not has_cycle_avoiding(result.strategy, cells, b)
    # and in that order: A first (scout starts false), then B, A, B, ...
    entered = [cells[n] for n in play(result.strategy, 4 * len(result.strategy.nodes))]
    visits = [c for i, c in enumerate(entered) if c in (a, b) and (i == 0 or entered[i - 1] != c)]
    assert visits[:4] == [a, b, a, b]


def test_cycle_check_finds_a_cycle_that_skips_a_target():
    compiled = compile_agent(scenario(ROOMS, quad(0, patrol(4, 15))), "quad")
    result = synthesize(compiled)
    cells = cells_of(compiled, result.strategy)
    assert has_cycle_avoiding(result.strategy, cells, 99)  # a cell never visited


def test_scout_carries_over_so_resynthesis_heads_for_b_first():
    agent = quad(12, patrol(0, 19))
    for scout, first in ((False, 0), (True, 19)):
        compiled = compile_agent(scenario(ROOMS, agent), "quad", scout=scout)
        result = synthesize(compiled)
        cells = cells_of(compiled, result.strategy)
        route = [cells[n] for n in play(result.strategy, 20)]
        assert next(c for c in route if c in (0, 19)) == first, (scout, route)


# --- obstacles (eq. 1, eq. 3) -------------------------------------------------------------------


@pytest.mark.parametrize(
    "agent", [quad(0, patrol(4, 15)), digit(0, E, patrol(19, 5))], ids=["omni", "heading"]
)
def test_no_known_obstacle_is_ever_entered(agent):
    known = (16, 8, HiddenObstacle(12, "uncertain"))  # digit cannot sense: avoids 12 too
    compiled = compile_agent(scenario(ROOMS, agent), agent.name, known_obstacles=known)
    expected = (16, 8) if agent.name == "quad" else (16, 8, 12)
    assert compiled.avoided == expected
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    cells = cells_of(compiled, result.strategy)
    assert not set(cells) & set(compiled.avoided)
    assert not has_cycle_avoiding(result.strategy, cells, 4 if agent.name == "quad" else 19)


#:   0  1  #  3  4
#:   5  6  #  8  9
#:  10 11 12 13 14     12: the only way through
CHOKE = grid_of("..#..", "..#..", ".....")


def test_quadcopter_cannot_pass_a_known_door_but_digit_can_push_it():
    door = HiddenObstacle(12, "door")
    q = compile_agent(scenario(CHOKE, quad(0, patrol(0, 4))), "quad", known_obstacles=(door,))
    assert q.avoided == (12,)
    assert synthesize(q).verdict is Verdict.UNREALIZABLE
    d = compile_agent(scenario(CHOKE, digit(0, E, patrol(0, 4))), "digit", known_obstacles=(door,))
    assert d.avoided == ()
    assert "digit can push it" in d.structured
    result = synthesize(d)
    assert result.verdict is Verdict.REALIZABLE
    assert 12 in cells_of(d, result.strategy)


@pytest.mark.parametrize(
    "agent,objective",
    [
        (quad(0, patrol(0, 3)), None),
        (digit(0, E, patrol(0, 3)), None),
        (quad(0, patrol(0, 3)), Objective("visit", (1, 3))),
        (digit(0, E, patrol(0, 3)), Objective("visit", (3,))),
    ],
    ids=["omni-patrol", "heading-patrol", "omni-visit", "heading-visit"],
)
def test_objective_walled_off_is_reported_unrealizable(agent, objective):
    walled = grid_of("..#.", "..#.", "..#.")
    result = synthesize(compile_agent(scenario(walled, agent), agent.name, objective))
    assert result.verdict is Verdict.UNREALIZABLE
    assert result.strategy is None


def test_digit_standing_against_a_wall_cannot_move_so_its_patrol_is_unrealizable():
    result = synthesize(compile_agent(scenario(ROOMS, digit(4, E, patrol(4, 0))), "digit"))
    assert result.verdict is Verdict.UNREALIZABLE
    moving = compile_agent(scenario(ROOMS, digit(4, E, patrol(4, 0))), "digit",
                           start=mm.Pose(4, E, True))  # fmt: skip
    assert synthesize(moving).verdict is Verdict.REALIZABLE


# --- visit and stay ------------------------------------------------------------------------------


@pytest.mark.parametrize("agent", [quad(0, Objective("stay")), digit(0, E, Objective("stay"))])
def test_visit_in_order_then_stay_at_the_last(agent):
    targets = (19, 3, 10)
    compiled = compile_agent(scenario(ROOMS, agent), agent.name, Objective("visit", targets))
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    cells = cells_of(compiled, result.strategy)
    route = [cells[n] for n in play(result.strategy, 3 * len(result.strategy.nodes))]
    at = 0
    for t in targets:  # each target reached after the previous one
        at = route.index(t, at)
    assert set(route[at:]) == {10}
    counter = [
        automaton_values(result.strategy)[n][f"visit_{agent.name}"]
        for n in play(result.strategy, 50)
    ]
    assert counter == sorted(counter) and counter[-1] == len(targets)


@pytest.mark.parametrize(
    "agent",
    [quad(6, Objective("stay")), digit(6, N, Objective("stay")), quad(6, Objective("stay", (6,)))],
)
def test_stay_remains_at_the_start_cell(agent):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name)
    assert not compiled.spec().sys_liveness
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    assert set(cells_of(compiled, result.strategy)) == {6}


@pytest.mark.parametrize(
    "agent", [quad(6, Objective("stay", (19,))), digit(6, N, Objective("stay", (19,)))]
)
def test_stay_at_another_cell_goes_there_and_stays(agent):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name)
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    cells = cells_of(compiled, result.strategy)
    route = [cells[n] for n in play(result.strategy, 3 * len(result.strategy.nodes))]
    assert set(route[route.index(19) :]) == {19}
    assert compile_agent(scenario(ROOMS, agent), agent.name, start=19).spec().sys_liveness == ()


# --- the encoding: minimal, start exact ---------------------------------------------------------


@pytest.mark.parametrize(
    "agent,objective,outputs",
    [
        (quad(0, patrol(4, 15)), None, {"cell_quad", "scout_quad"}),
        (quad(0, patrol(4, 15)), Objective("stay"), {"cell_quad"}),
        (quad(0, patrol(4, 15)), Objective("visit", (1, 2, 3)), {"cell_quad", "visit_quad"}),
        (
            digit(0, E, patrol(4, 15)),
            None,
            {"cell_digit", "heading_digit", "moving_digit", "scout_digit"},
        ),
    ],
)
def test_no_inputs_and_only_the_variables_the_objective_needs(agent, objective, outputs):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name, objective)
    spec = compiled.spec()
    assert spec.inputs == ()
    assert {b.split("@")[0] for b in spec.outputs} == outputs
    # cells 0..19: 5 bits, heading 2 bits, visit 0..3 2 bits
    widths = {"cell": 5, "heading": 2, "moving": 1, "scout": 1, "visit": 2}
    assert len(spec.outputs) == sum(widths[o.split("_")[0]] for o in outputs)


@pytest.mark.parametrize(
    "agent,start,scout",
    [
        (quad(0, patrol(4, 15)), None, False),
        (quad(0, patrol(4, 15)), 12, True),
        (digit(0, E, patrol(4, 15)), None, False),
        (digit(0, E, patrol(4, 15)), mm.Pose(13, N, True), True),
    ],
)
def test_sys_init_is_exactly_the_start_state(agent, start, scout):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name, start=start, scout=scout)
    sym = build(compiled.spec(), reorder=False)
    models = list(sym.mgr.pick_iter(sym.sys_init, care_vars=set(sym.pre)))
    assert len(models) == 1
    values = compiled.encoding.decode(sym.pre, [models[0][b] for b in sym.pre])
    want = start if start is not None else compiled.start
    assert compiled.encoding.state(values) == want
    assert values[f"scout_{agent.name}"] is scout


def test_structured_text_is_deterministic_and_compiles():
    sc = scenario(ROOMS, digit(0, E, patrol(19, 5)))
    text = agent_spec(sc, "digit", known_obstacles=(11,))
    assert text == agent_spec(sc, "digit", known_obstacles=(11,))
    assert "[INPUT]" in text and "cell_digit:0...19" in text and "!(cell_digit' = 11)" in text
    compile_structured(text)


# --- errors ---------------------------------------------------------------------------------


def test_others_avoid_is_not_supported_yet():
    sc = scenario(ROOMS, quad(0, patrol(4, 15), others="avoid"))
    with pytest.raises(NotSupportedYet, match="others: avoid is not supported yet") as e:
        compile_agent(sc, "quad")
    assert isinstance(e.value, TeamsynthError) and isinstance(e.value, NotImplementedError)


@pytest.mark.parametrize(
    "kw,message",
    [
        ({"agent_name": "qaud"}, "unknown agent 'qaud'; agents are: quad"),
        ({"objective": patrol(4, 4)}, "patrol needs two different cells"),
        ({"objective": Objective("visit", ())}, "visit needs at least one cell"),
        ({"objective": Objective("dance")}, "unknown objective 'dance'; objectives are"),
        ({"start": 7}, "starts at 7, not a free cell"),
        ({"known_obstacles": (0,)}, "starts at 0, on an obstacle it avoids"),
        ({"known_obstacles": (HiddenObstacle(3, "lava"),)}, "unknown obstacle type 'lava'"),
    ],
)
def test_bad_requests_are_clear_errors(kw, message):
    sc = scenario(ROOMS, quad(0, patrol(4, 15)))
    kw = {"agent_name": "quad", **kw}
    with pytest.raises(SpecCompileError, match=message):
        compile_agent(sc, **kw)


# --- the paper's door scenario -------------------------------------------------------------------

DOOR = grid_of(
    "#############",
    "#.......#...#",
    "#.......#...#",
    "#...#.......#",
    "#.......#...#",
    "#.......#...#",
    "#############",
)


def test_door_scenario_both_agents_realizable_on_the_synthesis_time_map():
    sc = scenario(
        DOOR,
        quad(14, patrol(54, 49)),
        digit(71, E, patrol(58, 28)),
        hidden=(HiddenObstacle(47, "door"),),
    )
    for name in ("quad", "digit"):
        t0 = time.perf_counter()
        compiled = compile_agent(sc, name)  # the hidden door is not known: not avoided
        spec = compiled.spec()
        t1 = time.perf_counter()
        result = synthesize(compiled)
        t2 = time.perf_counter()
        assert result.verdict is Verdict.REALIZABLE, name
        cells = cells_of(compiled, result.strategy)
        a, b = sc.agent(name).objective.cells
        assert not has_cycle_avoiding(result.strategy, cells, a)
        assert not has_cycle_avoiding(result.strategy, cells, b)
        print(
            f"{name}: {len(spec.outputs)} output bits, {len(spec.sys_trans)} SYS_TRANS clauses, "
            f"{len(result.strategy.nodes)} strategy nodes; compile {t1 - t0:.2f} s, "
            f"synthesis {result.timings.total_s:.3f} s (with verify {t2 - t1:.2f} s)"
        )
