"""The scenario → GR(1) spec compiler: what each agent's spec says, and what its strategies do."""

from __future__ import annotations

import time

import pytest

from support.builders import TYPES, digit, grid_of, quad
from support.explicit_gr1 import reachable_nodes
from support.verified import solve_verified
from teamsynth.compiler.compile import (
    CompiledAgent,
    SpecCompileError,
    compile_agent,
)
from teamsynth.compiler.encoding import automaton_values
from teamsynth.compiler.gr1 import Var
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import (
    Agent,
    CollisionRule,
    Grid,
    Heading,
    HiddenObstacle,
    Motion,
    Objective,
    Patrol,
    Reach,
    Scenario,
    Stay,
    Visit,
    Wait,
)
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.result import Verdict
from teamsynth.synth.symbolic import build

E, N = Heading.E, Heading.N


def bot(start: int, objective: Objective, name: str = "bot") -> Agent:
    """A capability-less omni agent that avoids the others."""
    return Agent(name, frozenset(), Motion.OMNI, start, None, objective, others="avoid")


def scenario(grid: Grid, *agents: Agent, hidden=()) -> Scenario:
    """Every pair of agents can collide, the quadcopter too: these tests are about agents
    that meet (test_belief has the capability rule, a flier above a walker)."""
    pairs = {frozenset((a.name, b.name)) for a in agents for b in agents if a != b}
    rules = tuple(CollisionRule(p, True) for p in sorted(pairs, key=sorted))
    return Scenario("test", grid, TYPES, tuple(hidden), agents, collisions=rules)


def patrol(a: int, b: int) -> Objective:
    return Patrol(a, b)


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


def has_cycle_avoiding(automaton, cells: list[int], target: int) -> bool:
    """Whether some reachable cycle of the automaton never passes `target` (Kahn's algorithm
    on the reachable nodes away from the target: a cycle is what cannot be peeled off)."""
    keep = {i for i in reachable_nodes(automaton) if cells[i] != target}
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
        (quad(0, patrol(0, 3)), Visit((1, 3))),
        (digit(0, E, patrol(0, 3)), Visit((3,))),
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


@pytest.mark.parametrize("agent", [quad(0, Wait()), digit(0, E, Wait())])
def test_visit_in_order_then_stay_at_the_last(agent):
    targets = (19, 3, 10)
    compiled = compile_agent(scenario(ROOMS, agent), agent.name, Visit(targets))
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
    [quad(6, Wait()), digit(6, N, Wait()), quad(6, Stay(6))],
)
def test_stay_remains_at_the_start_cell(agent):
    compiled = compile_agent(scenario(ROOMS, agent), agent.name)
    assert not compiled.spec().sys_liveness
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    assert set(cells_of(compiled, result.strategy)) == {6}


@pytest.mark.parametrize("agent", [quad(6, Stay(19)), digit(6, N, Stay(19))])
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
        (quad(0, patrol(4, 15)), Wait(), {"cell_quad"}),
        (quad(0, patrol(4, 15)), Visit((1, 2, 3)), {"cell_quad", "visit_quad"}),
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
    text = compile_agent(sc, "digit", known_obstacles=(11,)).structured
    assert text == compile_agent(sc, "digit", known_obstacles=(11,)).structured
    assert "[INPUT]" in text and "cell_digit:0...19" in text and "!(cell_digit' = 11)" in text
    compile_structured(text)


# --- others: avoid ------------------------------------------------------------------------------

#:   6  7  8
#:  11 12 13
#:  16 17 18
OPEN = grid_of("#####", "#...#", "#...#", "#...#", "#####")


def section(text: str, name: str) -> list[str]:
    """The lines of one section of structured-slugs text."""
    lines = text.split(f"\n[{name}]\n", 1)[1].split("\n\n", 1)[0]
    return lines.splitlines()


def formulas_of(text: str, name: str) -> list[str]:
    return [line for line in section(text, name) if not line.startswith("#")]


def step(automaton, values, node: int, inputs: dict) -> int:
    """The successor of `node` for these next inputs; there must be exactly one."""
    (succ,) = [
        j for j in automaton.nodes[node].trans if all(values[j][k] == v for k, v in inputs.items())
    ]
    return succ


@pytest.mark.parametrize(
    "me",
    [quad(6, patrol(6, 18), others="avoid"), digit(6, E, patrol(16, 18), others="avoid")],
    ids=["omni", "heading"],
)
def test_avoiding_agent_answers_every_move_of_the_other_and_never_enters_its_cell(me):
    compiled = compile_agent(scenario(OPEN, me, bot(8, patrol(8, 16))), me.name)
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    automaton, enc = result.strategy, compiled.encoding
    values = automaton_values(automaton)
    mine, theirs = enc.cell.name, "cell_bot"
    assert automaton.initial == 1 and values[0][theirs] == 8
    for n in reachable_nodes(automaton):
        now = values[n]
        assert now[mine] != now[theirs]
        nexts = [values[j] for j in automaton.nodes[n].trans]
        # one answer to each cell the other may enter: the omni rule, never this agent's cell
        assert sorted(v[theirs] for v in nexts) == sorted(mm.omni(OPEN, now[theirs]) - {now[mine]})
        for v in nexts:
            assert v[mine] != v[theirs], (now, v)
            assert enc.state(v) in mm.moves(me.motion, OPEN, enc.state(now))


def test_two_avoiding_agents_run_together_without_meeting_or_surprising_each_other():
    """Agents move one after another, each seeing the others' current cells: every move one
    makes is a move the other's spec assumed, so each always has an answer, and none meet."""
    sc = scenario(OPEN, bot(6, patrol(6, 18), "a"), bot(8, patrol(8, 16), "b"))
    runs = {}
    for agent in sc.agents:
        compiled = compile_agent(sc, agent.name)
        result = synthesize(compiled)
        assert result.verdict is Verdict.REALIZABLE
        runs[agent.name] = (compiled.encoding, result.strategy, automaton_values(result.strategy))
    cells = {a.name: a.start for a in sc.agents}
    nodes = dict.fromkeys(runs, 0)  # a single initial node each: ENV_INIT is one input
    moves = 0
    for _ in range(60):
        for name, (enc, automaton, values) in runs.items():
            nodes[name] = step(automaton, values, nodes[name], enc.input_values(cells))
            cell = values[nodes[name]][enc.cell.name]
            moves += cell != cells[name]
            cells[name] = cell
            assert len(set(cells.values())) == len(cells), cells
    assert moves


def test_avoid_spec_has_the_other_agents_cell_as_input_and_its_motion_as_assumptions():
    sc = scenario(ROOMS, quad(0, patrol(4, 15), others="avoid"), digit(19, N, patrol(19, 3)))
    door = HiddenObstacle(12, "door")
    compiled = compile_agent(sc, "quad", known_obstacles=(door, 8))
    text = compiled.structured
    assert compiled.encoding.inputs == (Var("cell_digit", 0, 19),)
    assert {b.split("@")[0] for b in compiled.spec().inputs} == {"cell_digit"}
    assert "# inputs cell_digit: the other agents' cells (others: avoid), never shared" in text
    assert section(text, "INPUT") == ["cell_digit:0...19"]
    assert section(text, "ENV_INIT") == ["cell_digit = 19"]
    env = formulas_of(text, "ENV_TRANS")
    # the omni rule, whatever Digit's own model: it may stay, and turn on the spot
    assert (
        "cell_digit = 13 -> (cell_digit' = 8 | cell_digit' = 12 | cell_digit' = 13 | "
        "cell_digit' = 14 | cell_digit' = 18)"
    ) in env
    assert "!(cell_digit' = 8)" in env  # eq. 1 holds for Digit too
    assert "!(cell_digit' = 12)" not in env  # but Digit can push the door (eq. 3)
    assert "!(cell_quad' = 12)" in formulas_of(text, "SYS_TRANS")  # which the quadcopter can't
    assert "cell_digit' != cell_quad" in env
    assert "cell_quad' != cell_digit'" in formulas_of(text, "SYS_TRANS")
    live = formulas_of(text, "ENV_LIVENESS")
    assert [f.split(" | ")[0] for f in live] == ["cell_digit = 19", "cell_digit = 3"]
    assert "cell_quad = 19" in live[0].split(" | ")  # unless the quadcopter stands on it


def test_others_avoid_without_other_agents_has_no_inputs():
    compiled = compile_agent(scenario(OPEN, bot(6, patrol(6, 18))), "bot")
    assert compiled.spec().inputs == ()
    assert "no inputs: there is no other agent to avoid" in compiled.structured


@pytest.mark.parametrize(
    "others,want", [(None, 8), ({"bot": 12}, 12), ({"bot": mm.Pose(13, N)}, 13)]
)
def test_resynthesis_starts_the_other_agents_where_they_stand(others, want):
    sc = scenario(OPEN, quad(6, patrol(6, 18), others="avoid"), bot(8, patrol(8, 16)))
    compiled = compile_agent(sc, "quad", start=7, others=others)
    assert section(compiled.structured, "ENV_INIT") == [f"cell_bot = {want}"]
    sym = build(compiled.spec(), reorder=False)
    models = list(sym.mgr.pick_iter(sym.env_init, care_vars=set(sym.inputs)))
    assert len(models) == 1
    values = compiled.encoding.decode(sym.inputs, [models[0][b] for b in sym.inputs])
    assert values == compiled.encoding.input_values({"bot": want}) == {"cell_bot": want}
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    assert automaton_values(result.strategy)[0]["cell_bot"] == want


#:   8  9  # 11 12
#:  15 16 17 18 19     17: the only way between the rooms
#:  22 23  # 25 26
PASSAGE = grid_of("#######", "#..#..#", "#.....#", "#..#..#", "#######")


@pytest.mark.parametrize("others", ["ignore", "avoid"])
def test_another_agent_that_may_hold_the_only_passage_makes_crossing_unrealizable(others):
    """The environment may park the other agent in the passage for ever: it is told to stay
    there. Reported as a verdict, not an error; ignoring it, the patrol is realizable."""
    sc = scenario(PASSAGE, quad(8, patrol(8, 12), others=others), bot(17, Wait()))
    result = synthesize(compile_agent(sc, "quad"))
    want = Verdict.REALIZABLE if others == "ignore" else Verdict.UNREALIZABLE
    assert result.verdict is want
    assert (result.strategy is None) is (others == "avoid")


def test_a_staying_agent_elsewhere_may_wander_but_must_come_back():
    """A `stay` agent is assumed to return to its cell infinitely often, so it cannot be
    parked in the passage for ever, and the patrol through it is realizable."""
    sc = scenario(PASSAGE, quad(8, patrol(8, 12), others="avoid"), bot(26, Wait()))
    compiled = compile_agent(sc, "quad")
    assert formulas_of(compiled.structured, "ENV_LIVENESS")[0].startswith("cell_bot = 26 | ")
    assert synthesize(compiled).verdict is Verdict.REALIZABLE


#:  8  9 10 11 12      one row: nobody passes anybody
CORRIDOR = grid_of("#######", "#.....#", "#######")


def test_agent_cannot_win_by_shutting_the_other_out_of_its_targets():
    """me must pass the other agent to patrol 8 and 12, which it cannot. Parking in front of
    the other for ever would falsify a bare `[]<> cell_o = 12` and win; the assumption's
    exception (this agent in the only way there) takes that win away."""
    sc = scenario(CORRIDOR, bot(8, patrol(8, 12), "me"), bot(10, patrol(10, 12), "o"))
    compiled = compile_agent(sc, "me")
    live = formulas_of(compiled.structured, "ENV_LIVENESS")
    assert live[1].split(" | ") == [
        "cell_o = 12",
        "(cell_me = 9 & cell_o = 8)",
        "(cell_me = 10 & 8 <= cell_o & cell_o <= 9)",
        "(cell_me = 11 & 8 <= cell_o & cell_o <= 10)",
        "cell_me = 12",
    ]
    assert synthesize(compiled).verdict is Verdict.UNREALIZABLE
    bare = compiled.structured.replace(live[1], "cell_o = 12").replace(live[0], "cell_o = 10")
    assert solve_verified(parse_slugsin(compile_structured(bare))).verdict is Verdict.REALIZABLE


def test_three_agents_assume_the_other_two_never_meet_and_their_objectives_live():
    sc = scenario(
        OPEN,
        quad(6, patrol(6, 18), others="avoid"),
        bot(12, Visit((18, 8)), "v"),
        bot(16, Wait(), "s"),
    )
    compiled = compile_agent(sc, "quad")
    text = compiled.structured
    assert compiled.encoding.inputs == (Var("cell_v", 6, 18), Var("cell_s", 6, 18))
    assert "cell_v' != cell_s'" in formulas_of(text, "ENV_TRANS")
    # a visit ends at its last target, a stay at its cell; no cut cells in an open room
    assert formulas_of(text, "ENV_LIVENESS")[:2] == [
        "cell_v = 8 | cell_quad = 8",
        "cell_s = 16 | cell_quad = 16",
    ]
    # resynthesis: the objectives the others pursue now
    now = compile_agent(sc, "quad", other_objectives={"v": Reach((7, 11))})
    assert formulas_of(now.structured, "ENV_LIVENESS")[0] == "cell_v = 7 | cell_v = 11"
    # Two others can hold a cell for ever by taking turns (one leaves it as the other steps
    # in), running their errands in between; the assumption that they leave the quadcopter's
    # side infinitely often spares the cells next to where they rest (8, 16), which is every
    # way through this room: the patrol is unrealizable.
    assert synthesize(compiled).verdict is Verdict.UNREALIZABLE


@pytest.mark.parametrize("end,verdict", [(8, Verdict.REALIZABLE), (18, Verdict.UNREALIZABLE)])
def test_an_other_agent_whose_visit_ends_on_a_target_may_keep_it_for_ever(end, verdict):
    sc = scenario(OPEN, quad(6, patrol(6, 18), others="avoid"), bot(12, Visit((18, end))))
    assert synthesize(compile_agent(sc, "quad")).verdict is verdict


def test_an_unreachable_target_of_the_other_gives_no_assumption():
    # the quadcopter cannot push the known door, the only way to its patrol target 4
    sc = scenario(CHOKE, digit(0, E, patrol(0, 4), others="avoid"), quad(10, patrol(10, 4)))
    compiled = compile_agent(sc, "digit", known_obstacles=(HiddenObstacle(12, "door"),))
    text = compiled.structured
    assert "# quad cannot reach 4: no assumption" in section(text, "ENV_LIVENESS")
    assert formulas_of(text, "ENV_LIVENESS")[0].startswith("cell_quad = 10 | ")


# --- errors ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw,message",
    [
        ({"agent_name": "qaud"}, "unknown agent 'qaud'; agents are: quad"),
        ({"objective": patrol(4, 4)}, "patrol needs two different cells"),
        ({"objective": Visit(())}, "visit needs at least one cell"),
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


@pytest.mark.parametrize(
    "kw,message",
    [
        ({"others": {"bott": 8}}, "others: 'bott' is no agent; other agents are: bot"),
        ({"others": {"quad": 8}}, "others: 'quad' is the agent itself; other agents are: bot"),
        ({"other_objectives": {"x": Wait()}}, "other_objectives: 'x' is no agent"),
        ({"others": {"bot": 0}}, "others: agent 'bot' at 0, not a free cell"),
        ({"others": {"bot": 6}}, "agents 'quad' and 'bot' are both at 6; under others: avoid"),
        ({"known_obstacles": (8,)}, "agent 'bot' is at 8, on an obstacle it avoids"),
    ],
)
def test_bad_avoid_requests_are_clear_errors(kw, message):
    sc = scenario(OPEN, quad(6, patrol(6, 18), others="avoid"), bot(8, patrol(8, 16)))
    with pytest.raises(SpecCompileError, match=message):
        compile_agent(sc, "quad", **kw)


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
