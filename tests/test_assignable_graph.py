"""The assignable spec solved by explicit search (synth/assignable_graph.py) against the
fixpoints on its text: the same verdict, the same winning set on every state, the same moves
under any waits and goals the coordination layer may set; its strategy checked on its own
(every move legal by the spec's BDDs, a rank that falls until the guarantee is met); its
controller held to the controller contract; and None where the search is not exact."""

from __future__ import annotations

import functools
import random
from collections import deque

import pytest

from support.controller_contract import RING, ControllerContract, ring
from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.compiler.assignable import AssignableAgent, compile_assignable
from teamsynth.compiler.encoding import encode
from teamsynth.errors import MemoryLimitExceeded
from teamsynth.runtime.assignable_graph_controller import AssignableGraphController
from teamsynth.runtime.controller import Controller
from teamsynth.runtime.executor import RunOptions, simulate
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import Scenario
from teamsynth.scenario.motion import cell_of
from teamsynth.synth.assignable_graph import AssignableStrategy, Step, solve_assignable
from teamsynth.synth.assignable_ranks import INF
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.result import SynthOptions, Verdict

#: two loops joined in the middle; a flier patrols across it (its walker's assignable spec is
#: unrealizable, the fixpoints say, and only the flier is solved here)
LOOPS = """\
name: loops
grid:
  map: |
    #######
    #.....#
    #.#.#.#
    #.....#
    #######
agents:
  quad: {capabilities: [fly], motion: omni, start: 8, patrol: [12, 22]}
  digit: {capabilities: [push], motion: heading, start: 22, heading: E, patrol: [8, 10]}
"""

LOOPS_QUAD = "\n".join(line for line in LOOPS.splitlines() if "digit" not in line) + "\n"

#: a pocket a walker can enter and never leave: a goal there is one it must not be sent to
POCKET = """\
name: pocket
grid:
  map: |
    #####
    #...#
    #.#.#
    #...#
    ##.##
    #####
agents:
  digit: {capabilities: [push], motion: heading, start: 6, heading: E, patrol: [6, 16]}
"""

OPTIONS = SynthOptions(explicit=False)


@functools.cache
def scenario(text: str) -> Scenario:
    return parse_scenario(text, "test.yaml")


@functools.cache
def solved(text: str, agent: str) -> tuple[AssignableAgent, AssignableStrategy, SymbolicStrategy]:
    spec = compile_assignable(scenario(text), agent)
    mine = solve_assignable(spec, OPTIONS)
    theirs = BuiltinBackend().solve(spec.compiled.spec(), OPTIONS)
    assert mine is not None and mine.verdict is theirs.verdict is Verdict.REALIZABLE
    assert isinstance(mine.symbolic, AssignableStrategy)
    assert isinstance(theirs.symbolic, SymbolicStrategy)
    return spec, mine.symbolic, theirs.symbolic


#: the ring's walker told to stay: with the goal inputs it returns to its cell again and again
RING_STAY = RING.replace("patrol: [12, 22]", "stay: 12")


def cases() -> list[tuple[str, str]]:
    return [(RING, "digit"), (RING_STAY, "digit"), (LOOPS, "quad")]


@pytest.mark.parametrize("text,agent", cases())
def test_the_winning_set_is_the_fixpoints_on_every_state(text, agent):
    """On every agent state, under every value of the goal inputs (a goal is a free cell)."""
    spec, mine, theirs = solved(text, agent)
    sym = theirs.spec
    mgr = sym.mgr
    inputs = {spec.assigned.name, spec.goal.name}

    def cube(values: dict) -> object:
        bits = encode([v for v in sym.pre if v.split("@")[0] not in inputs], values)
        return mgr.cube(bits)

    goal_bits = [v for v in sym.pre if v.split("@")[0] == spec.goal.name]
    goals = mgr.false
    for g in mine.game.goals:
        goals |= mgr.cube(encode(goal_bits, {spec.goal.name: int(g)}))
    states = won = mgr.false
    for x in range(mine.game.size):
        here = cube(mine.values(Step(x, False, int(mine.game.goals[0]))))
        states |= here
        if mine.winning[x]:
            won |= here
    assert theirs.iterates.winning & states & goals == won & goals
    assert won != mgr.false
    if spec.free is not None:  # a walker stopped facing a wall never moves again
        assert won != states


def requests(rnd: random.Random, goals: list[int], steps: int):
    """A run's worth of wait and goal requests, changing now and then."""
    wait, goal = False, None
    for _ in range(steps):
        if rnd.random() < 0.1:
            wait = not wait
        if rnd.random() < 0.1:
            goal = rnd.choice(goals) if rnd.random() < 0.8 else None
        yield wait, goal


@pytest.mark.parametrize("text,agent", cases())
def test_it_moves_as_the_fixpoints_strategy_whatever_the_waits_and_goals(text, agent):
    spec, mine, theirs = solved(text, agent)
    c = spec.compiled
    goals = [int(g) for g in mine.game.goals]
    for seed in range(3):
        bdd = SymbolicController(
            agent, c.objective, c.encoding, Stepper(theirs), c.avoided, initial_bits(theirs)
        )
        explicit = AssignableGraphController.started(agent, c.objective, mine)
        assert explicit.values() == bdd.values()
        for i, (wait, goal) in enumerate(requests(random.Random(seed), goals, 150)):
            inputs = spec.next_inputs(bdd.values(), wait, goal)
            expected, bdd = bdd.propose(inputs)
            got, explicit = explicit.propose(inputs)
            assert got == expected, (seed, i, inputs)
            assert explicit.values() == bdd.values() and explicit.step.rank == bdd.rank


def legal_inputs(spec: AssignableAgent, strategy: AssignableStrategy, step: Step):
    """Every next input the environment assumptions allow from `step`."""
    values = strategy.values(step)
    cells = [int(g) for g in strategy.game.goals]
    for wait in (False, True):
        for goal in (None, *cells):
            inputs = spec.next_inputs(values, wait, goal)
            if strategy.successors(step, inputs) is not None:
                yield inputs


@pytest.mark.parametrize("text,agent", [(RING, "digit"), (LOOPS, "quad")])
def test_its_strategy_is_legal_and_its_ranks_fall_until_each_guarantee_is_met(text, agent):
    """The check a verifier makes, on every (state, guarantee) the strategy reaches from the
    start under any legal inputs: a move for every input; from a state meeting the guarantee
    pursued, into W; otherwise 2 * rank + wait falls, or stays with the agent held (the
    environment must release it, so it cannot hold forever). So every guarantee is met
    again and again. A sample of the moves is checked against the spec's own ENV_TRANS and
    SYS_TRANS (its BDDs)."""
    spec, mine, theirs = solved(text, agent)
    wait = spec.wait.name
    start = Step(mine.initial, False, cell_of(spec.compiled.start))
    seen = {start}
    todo = deque([start])
    moves = []
    while todo:
        step = todo.popleft()
        for inputs in legal_inputs(spec, mine, step):
            after = mine.move(step, inputs)
            assert after is not None, (mine.values(step), inputs)
            moves.append((step, after))
            j = step.rank
            if mine.holds(j, step):
                assert mine.winning[after.x], (mine.values(step), mine.values(after))
            else:
                before = 2 * mine.rank_of(j, step.x, step.assigned, step.goal) + step_waits(
                    mine, step
                )
                now = 2 * mine.rank_of(j, after.x, after.assigned, after.goal) + inputs[wait]
                assert before < 2 * INF and (now < before or (now == before and inputs[wait]))
                assert after.rank == j
            if after not in seen:
                seen.add(after)
                todo.append(after)
    assert {s.rank for s in seen} == set(range(len(mine.ranks)))
    sym = theirs.spec
    for step, after in random.Random(0).sample(moves, min(len(moves), 300)):
        here, there = mine.values(step), mine.values(after)
        bits = {**encode(sym.pre, here), **encode(sym.pre, there, primed=True)}
        assert sym.mgr.let(bits, sym.env_trans) == sym.mgr.true, (here, there)
        assert sym.mgr.let(bits, sym.sys_trans) == sym.mgr.true, (here, there)


def step_waits(strategy: AssignableStrategy, step: Step) -> int:
    return int(strategy.game.waiting[step.x])


def test_where_a_goal_would_strand_the_agent_the_search_leaves_it_to_the_fixpoints():
    """A goal in the pocket traps a walker sent there (it never reverses), so winning
    depends on the goal named: the search answers None, and the run solves the spec's
    text, which no strategy wins."""
    spec = compile_assignable(scenario(POCKET), "digit")
    assert solve_assignable(spec, OPTIONS) is None
    run = simulate(scenario(POCKET), RunOptions(coordination="assignable"))
    assert [e["verdict"] for _, e in run.trace.events("synthesis")] == ["unrealizable"]


def test_without_graph_search_the_fixpoints_solve_it(monkeypatch):
    def refused(*_):
        raise AssertionError("--no-graph: no explicit search")

    monkeypatch.setattr("teamsynth.runtime.assignable.solve_assignable", refused)
    options = RunOptions(coordination="assignable", steps=6, synth=SynthOptions(graph=False))
    run = simulate(scenario(LOOPS_QUAD), options)
    assert [e["verdict"] for _, e in run.trace.events("synthesis")] == ["realizable"]


class TestAssignableGraphController(ControllerContract):
    follows_safe_actions = True

    def start(self, scenario: Scenario, agent: str) -> AssignableGraphController:
        spec = compile_assignable(scenario, agent)
        result = solve_assignable(spec, OPTIONS)
        assert result is not None and isinstance(result.symbolic, AssignableStrategy)
        return AssignableGraphController.started(agent, spec.compiled.objective, result.symbolic)

    def inputs(self, controller: Controller) -> dict[str, int | bool]:
        # go (no wait), no assigned goal: the agent's own objective
        return _ring_spec(controller.agent).next_inputs(controller.values(), False, None)


@functools.cache
def _ring_spec(agent: str) -> AssignableAgent:
    return compile_assignable(ring(), agent)


def open_room(size: int) -> str:
    rows = ["#" * size, *("#" + "." * (size - 2) + "#" for _ in range(size - 2)), "#" * size]
    grid = "\n".join("    " + r for r in rows)
    far = (size - 2) * size + size - 2
    return (
        f"name: room\ngrid:\n  map: |\n{grid}\nagents:\n  digit: {{capabilities: [push], "
        f"motion: heading, start: {size + 1}, heading: E, patrol: [{size + 1}, {far}]}}\n"
    )


def test_a_goal_game_too_big_for_the_memory_limit_is_refused_before_it_is_built():
    """20x20: 324 goals x 15,552 agent states, some 60 MB of arrays, against the 8 MiB a
    limit below what the process holds leaves."""
    spec = compile_assignable(parse_scenario(open_room(20), "room.yaml"), "digit")
    with pytest.raises(MemoryLimitExceeded) as e, budget.watching_memory(1), Budget().active():
        solve_assignable(spec, OPTIONS)
    assert e.value.message == (
        "memory limit of 1 MiB reached while solving (assignable graph search)"
    )
