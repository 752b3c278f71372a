"""Agents without inputs solved by graph search: the same verdicts and the same automata,
byte for byte, as the fixpoint engine on the compiled text; the motion graph is the motion
model; a run keeps no strategy it no longer uses."""

from __future__ import annotations

import dataclasses
import gc
import random
from pathlib import Path

import pytest

from support.bench_modules import bench_module
from support.builders import TYPES
from teamsynth.compiler.compile import compile_agent
from teamsynth.compiler.graph import graph_game
from teamsynth.runtime.automaton_controller import AutomatonController
from teamsynth.runtime.executor import RunOptions, simulate
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController
from teamsynth.runtime.trace import diff
from teamsynth.scenario import motion as mm
from teamsynth.scenario.load import load_scenario
from teamsynth.scenario.model import (
    Agent,
    Grid,
    Heading,
    HiddenObstacle,
    Motion,
    Patrol,
    Reach,
    Scenario,
    Sight,
    Stay,
    Visit,
    Wait,
)
from teamsynth.slugs.automaton import automaton_to_json
from teamsynth.synth.agent import by_graph, solve_agent
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.graph import GraphStrategy, solve_graph
from teamsynth.synth.result import SynthOptions, Verdict
from teamsynth.synth.slugs_backend import SlugsBackend

SCENARIOS = sorted(Path(__file__).parent.parent.joinpath("scenarios").glob("*.yaml"))


def random_scenario(seed: int) -> Scenario:
    """A small map with random walls, one agent of either motion model, a random objective
    and random known obstacles: realizable or not, as it falls."""
    rng = random.Random(seed)
    rows, cols = rng.randint(2, 5), rng.randint(3, 7)
    walls = frozenset(c for c in range(rows * cols) if rng.random() < 0.25)
    free = [c for c in range(rows * cols) if c not in walls] or [0]
    walls -= {free[0]}
    grid = Grid(rows, cols, walls)
    free = list(grid.free_cells)
    kind = rng.choice(["patrol", "visit", "stay", "stay at", "reach"])
    pick = lambda k: tuple(rng.choice(free) for _ in range(k))  # noqa: E731
    if kind == "patrol" and len(free) >= 2:
        objective = Patrol(*rng.sample(free, 2))
    elif kind == "visit":
        objective = Visit(pick(rng.randint(1, 3)))
    elif kind == "stay at":
        objective = Stay(*pick(1))
    elif kind == "reach":
        objective = Reach(pick(rng.randint(1, 2)))
    else:
        objective = Wait()
    start = rng.choice(free)
    if rng.random() < 0.5:
        agent = Agent("quad", frozenset({"sense"}), Motion.OMNI, start, None, objective)
    else:
        heading = rng.choice(list(Heading))
        agent = Agent("digit", frozenset({"push"}), Motion.HEADING, start, heading, objective)
    hidden = tuple(
        HiddenObstacle(c, rng.choice(["door", "uncertain"]), True)
        for c in sorted(set(free) - {start})
        if rng.random() < 0.15
    )
    return Scenario(f"random{seed}", grid, TYPES, hidden, (agent,))


def input_free(scenario: Scenario, agent: Agent) -> bool:
    """Whether the agent's spec has no inputs, the only kind graph search solves: it models
    no teammate (a belief scenario's Digit has the quadcopter as an input)."""
    return all(
        agent.model_of(other.name).sight is Sight.IGNORE
        for other in scenario.agents
        if other.name != agent.name
    )


def cases():
    """(scenario, agent, objective, known obstacles): every input-free case-study agent under
    its own, a stay, a reach and a visit objective, with and without the hidden obstacles
    known; and random small scenarios."""
    for path in SCENARIOS:
        scenario = load_scenario(str(path))
        cells = [h.cell for h in scenario.hidden] or [scenario.agents[0].start]
        for agent in filter(lambda a: input_free(scenario, a), scenario.agents):
            for objective in (
                None,
                Wait(),
                Reach(tuple(cells)),
                Visit((agent.start, *cells)),
            ):
                for known in ((), scenario.hidden):
                    yield pytest.param(scenario, agent.name, objective, known, id=f"{path.stem}")
    for seed in range(120):
        scenario = random_scenario(seed)
        yield pytest.param(scenario, scenario.agents[0].name, None, scenario.hidden, id=f"r{seed}")


@pytest.mark.parametrize("scenario, agent, objective, known", list(cases()))
def test_graph_search_writes_the_engines_automaton_byte_for_byte(scenario, agent, objective, known):
    compiled = compile_agent(scenario, agent, objective, known)
    text = compiled.slugsin()
    by_search = solve_graph(graph_game(compiled), SynthOptions(), text)
    by_fixpoints = BuiltinBackend().solve(compiled.spec(), SynthOptions())
    assert by_search.verdict is by_fixpoints.verdict
    if by_fixpoints.strategy is not None:
        assert by_search.strategy is not None
        assert automaton_to_json(by_search.strategy) == automaton_to_json(by_fixpoints.strategy)
        assert by_search.sizes == dataclasses.replace(by_fixpoints.sizes, winning_bdd_nodes=None)


def test_random_scenarios_cover_both_verdicts():
    verdicts = set()
    for seed in range(120):
        s = random_scenario(seed)
        compiled = compile_agent(s, s.agents[0].name, known_obstacles=s.hidden)
        verdicts.add(solve_graph(graph_game(compiled), SynthOptions()).verdict)
    assert verdicts == {Verdict.REALIZABLE, Verdict.UNREALIZABLE}


@pytest.mark.parametrize("seed", range(40))
@pytest.mark.parametrize("motion", list(Motion))
def test_the_motion_graph_is_the_motion_model(seed, motion):
    grid = random_scenario(seed).grid
    g = mm.motion_graph(grid, motion)
    assert [g.state(i) for i in range(g.size)] == list(mm.states(motion, grid))
    for i in range(g.size):
        state = g.state(i)
        assert g.index(state) == i
        successors = {g.state(int(j)) for j in g.succ[g.ptr[i] : g.ptr[i + 1]]}
        assert successors == set(mm.moves(motion, grid, state)), state


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_a_safe_action_is_admitted_exactly_when_the_symbolic_check_admits_it(path):
    """The check safe action replanning makes (the move obeys SYS_TRANS and lands in the
    winning set), on every node of every agent's strategy and every move of its model."""
    scenario = load_scenario(str(path))
    for agent in filter(lambda a: input_free(scenario, a), scenario.agents):
        compiled = compile_agent(scenario, agent.name, known_obstacles=scenario.hidden[:1])
        graph = solve_graph(graph_game(compiled), SynthOptions())
        symbolic = BuiltinBackend().solve(compiled.spec(), SynthOptions())
        if symbolic.strategy is None:
            continue
        assert isinstance(graph.symbolic, GraphStrategy)
        assert isinstance(symbolic.symbolic, SymbolicStrategy)
        stepper = Stepper(symbolic.symbolic)
        controller = AutomatonController(
            agent.name, compiled.objective, compiled.encoding, symbolic.strategy, ()
        )
        for node in range(len(symbolic.strategy.nodes)):
            here = controller.moved_to(node)
            sym = SymbolicController(
                agent.name, compiled.objective, compiled.encoding, stepper, (), here.bits()
            )
            for move in mm.moves(agent.motion, scenario.grid, here.state):
                expected = sym.accepts(move, {}) is not None
                assert graph.symbolic.admits(here.values(), move) is expected, (node, move)


def test_only_the_builtin_engine_searches_and_only_specs_without_inputs():
    scenario = load_scenario(str(DOOR))
    compiled = compile_agent(scenario, scenario.agents[0].name)
    assert by_graph(compiled, BuiltinBackend(), SynthOptions())
    assert not by_graph(compiled, BuiltinBackend(), SynthOptions(graph=False))
    assert not by_graph(compiled, SlugsBackend(), SynthOptions())
    avoiding = dataclasses.replace(
        scenario, agents=tuple(dataclasses.replace(a, others="avoid") for a in scenario.agents)
    )
    assert not by_graph(compile_agent(avoiding, "quad"), BuiltinBackend(), SynthOptions())


DOOR = Path(__file__).parent.parent / "scenarios" / "door.yaml"


def test_an_unrealizable_agent_still_gets_its_counterstrategy():
    """The quadcopter's patrol crosses the door it cannot open."""
    scenario = load_scenario(str(DOOR))
    walled = compile_agent(scenario, "quad", known_obstacles=scenario.hidden)
    result = solve_agent(walled, BuiltinBackend(), SynthOptions(counterstrategy=True))
    assert result.verdict is Verdict.UNREALIZABLE
    assert result.counterstrategy is not None


def test_a_run_is_the_same_with_graph_search_on_or_off():
    scenario = load_scenario(str(DOOR))
    on = simulate(scenario, RunOptions(cycles=1))
    off = simulate(scenario, RunOptions(cycles=1, synth=SynthOptions(graph=False)))
    assert on.outcome is off.outcome
    assert diff(on.trace, off.trace) == []


def test_a_run_keeps_no_strategy_once_it_is_replaced():
    """Memory stays flat across resyntheses: the run's records hold no result."""

    def strategies() -> set[int]:
        gc.collect()
        return {id(o) for o in gc.get_objects() if isinstance(o, GraphStrategy | SymbolicStrategy)}

    scenario = load_scenario(str(DOOR))
    before = strategies()  # other tests' may still be alive
    for synth in (SynthOptions(), SynthOptions(graph=False)):
        result = simulate(scenario, RunOptions(cycles=1, synth=synth))
        assert len(result.syntheses) > len(scenario.agents)
        assert strategies() - before == set()


def test_strategies_found_by_search_on_a_generated_building_pass_the_verifier():
    """A 15×15 four-room building, every agent with the hidden obstacles known: each
    graph strategy is checked against the compiled text by `teamsynth verify`'s checks."""
    from teamsynth.scenario.load import parse_scenario
    from teamsynth.synth.result import Semantics
    from teamsynth.synth.verify import verify

    text = bench_module("scalegen").scenario(15, agents=4, seed=1)
    scenario = parse_scenario(text, "scale15.yaml")
    checked = 0
    for agent in scenario.agents:
        for known in ((), scenario.hidden):
            compiled = compile_agent(scenario, agent.name, known_obstacles=known)
            result = solve_graph(graph_game(compiled), SynthOptions())
            if result.strategy is None:
                continue
            report = verify(compiled.spec(), result.strategy, Semantics.STANDARD)
            assert report.ok, report.problems
            checked += 1
    assert checked >= len(scenario.agents)


def test_graph_search_keeps_to_the_budget_and_names_its_phase():
    """A clock that advances a second per look: the search is cut off between two layers."""
    import itertools

    from teamsynth.budget import Budget

    scenario = load_scenario(str(DOOR))
    game = graph_game(compile_agent(scenario, "digit"))
    ticks = itertools.count()
    with Budget(3, clock=lambda: float(next(ticks))).active():
        result = solve_graph(game, SynthOptions())
    assert result.verdict is Verdict.TIMEOUT
    assert result.message == "timed out after 3 s while solving (graph search)"
    assert solve_graph(game, SynthOptions()).verdict is Verdict.REALIZABLE


def test_synthesize_scenario_reports_all_the_time_an_agent_took(tmp_path):
    """The table's time covers compiling the texts and writing the files, not the solve
    alone (which graph search makes the smallest part)."""
    import json

    from support.cli_run import run

    result = run("synthesize", DOOR, "-o", tmp_path / "door", "--json")
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["agents"]
    assert [r["agent"] for r in rows] == ["quad", "digit"]
    for row in rows:
        assert row["seconds"] >= row["realizability_s"] + row["extraction_s"]
        assert all(Path(f).exists() for f in row["files"])


def test_no_graph_gives_the_same_strategy_files(tmp_path):
    from support.cli_run import run

    assert run("synthesize", DOOR, "-o", tmp_path / "on", "-q").exit_code == 0
    assert run("synthesize", DOOR, "-o", tmp_path / "off", "-q", "--no-graph").exit_code == 0
    for name in ("quad.json", "digit.json", "digit.slugsin"):
        assert (tmp_path / "on" / name).read_bytes() == (tmp_path / "off" / name).read_bytes()
