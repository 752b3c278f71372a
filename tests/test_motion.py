"""The motion models: the rules themselves, the moves a compiled spec allows (exactly the
rules, state by state), and the moves synthesized automata make (only rule moves)."""

from __future__ import annotations

import pytest

from support.builders import digit, grid_of, quad
from support.verified import solve_verified
from teamsynth.compiler.compile import CompiledAgent, compile_agent
from teamsynth.compiler.encoding import automaton_values, decode, encode
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import Agent, Grid, Heading, Motion, Patrol, Scenario, Visit
from teamsynth.synth.result import Verdict
from teamsynth.synth.symbolic import build

N, E, S, W = Heading.N, Heading.E, Heading.S, Heading.W


#: 3 x 4 with one wall: a ring around cell 5
#:   0  1  2  3
#:   4  #  6  7
#:   8  9 10 11
RING = grid_of("....", ".#..", "....")


def scenario(grid: Grid, agent: Agent) -> Scenario:
    return Scenario("test", grid, (), (), (agent,))


# --- the rules ------------------------------------------------------------------------------


def test_omni_stays_or_steps_to_a_free_neighbour_and_can_reverse():
    assert mm.omni(RING, 4) == {4, 0, 8}  # 5 is a wall
    assert mm.omni(RING, 0) == {0, 1, 4}
    assert mm.omni(RING, 6) == {6, 2, 7, 10}


def test_standing_digit_restarts_straight_ahead_or_keeps_standing():
    assert mm.heading(RING, mm.Pose(0, E)) == {mm.Pose(0, E), mm.Pose(1, E, True)}
    # facing the wall: it can only keep standing
    assert mm.heading(RING, mm.Pose(4, E)) == {mm.Pose(4, E)}


def test_walking_digit_goes_forward_turns_into_the_side_cell_or_stops_never_reverses():
    got = mm.heading(RING, mm.Pose(1, E, True))
    assert got == {mm.Pose(1, E), mm.Pose(2, E, True)}  # north is the edge, south the wall
    got = mm.heading(RING, mm.Pose(9, E, True))
    assert got == {mm.Pose(9, E), mm.Pose(10, E, True)}
    got = mm.heading(RING, mm.Pose(6, S, True))
    assert got == {mm.Pose(6, S), mm.Pose(10, S, True), mm.Pose(7, E, True)}
    for pose in mm.states(Motion.HEADING, RING):
        for nxt in mm.heading(RING, pose):
            back = RING.neighbour(pose.cell, mm.right_of(mm.right_of(pose.heading)))
            assert back is None or nxt.cell != back


# --- the spec allows exactly the rules --------------------------------------------------------


def spec_successors(compiled: CompiledAgent) -> dict:
    """For every motion state, the motion states SYS_TRANS allows next (the objective's own
    variables, before and after, quantified away), read off the transition relation's BDD."""
    spec = compiled.spec()
    sym = build(spec, reorder=False)
    enc = compiled.encoding
    motion_names = {v.name for v in (enc.cell, enc.heading, enc.moving) if v is not None}
    motion_bits = [b for b in spec.outputs if b.split("@")[0] in motion_names]
    other = [b for b in spec.outputs if b not in motion_bits]
    u = sym.sys_trans
    if other:
        u = sym.mgr.exist(set(other) | {b + "'" for b in other}, u)
    out = {}
    for state in mm.states(enc.motion, compiled.grid):
        here = sym.mgr.let(encode(motion_bits, enc.values(state)), u)
        post = [b + "'" for b in motion_bits]
        nexts = set()
        for model in sym.mgr.pick_iter(here, care_vars=set(post)):
            bits = [model[b] for b in post]
            nexts.add(enc.state(decode(motion_bits, bits)))
        out[state] = nexts
    return out


def compile_on(grid: Grid, agent: Agent, **kw) -> CompiledAgent:
    return compile_agent(scenario(grid, agent), agent.name, **kw)


LSHAPE = grid_of("#...", "..#.", "#...")
AGENTS = {
    "omni": quad(0, Patrol(0, 11)),
    "heading": digit(0, E, Patrol(0, 11)),
}


@pytest.mark.parametrize("grid", [RING, LSHAPE], ids=["ring", "lshape"])
@pytest.mark.parametrize("model", ["omni", "heading"])
def test_spec_allows_exactly_the_motion_rules(model, grid):
    agent = AGENTS[model]
    start = 1 if grid is LSHAPE else 0
    objective = Patrol(start, 11)
    agent = Agent(agent.name, agent.capabilities, agent.motion, start, agent.heading, objective)
    compiled = compile_on(grid, agent)
    allowed = spec_successors(compiled)
    for state, nexts in allowed.items():
        assert nexts == set(mm.moves(agent.motion, grid, state)), state


def test_spec_allows_the_rules_minus_known_obstacles():
    compiled = compile_on(RING, quad(0, Patrol(0, 11)), known_obstacles=(6,))
    for state, nexts in spec_successors(compiled).items():
        assert nexts == set(mm.omni(RING, state)) - {6}, state


# --- synthesized automata move only by the rules -----------------------------------------------


def synthesize(compiled: CompiledAgent):
    return solve_verified(compiled.spec())


def automaton_moves(compiled: CompiledAgent, automaton) -> set:
    values = automaton_values(automaton)
    states = [compiled.encoding.state(v) for v in values]
    return {(states[i], states[j]) for i, n in enumerate(automaton.nodes) for j in n.trans}


@pytest.mark.parametrize(
    "agent",
    [
        quad(0, Patrol(3, 8)),
        quad(4, Visit((11, 0, 7))),
        digit(0, E, Patrol(3, 8)),
        digit(8, N, Visit((11, 2, 9))),
    ],
    ids=["omni-patrol", "omni-visit", "heading-patrol", "heading-visit"],
)
def test_automaton_moves_are_motion_rule_moves(agent):
    compiled = compile_on(RING, agent)
    result = synthesize(compiled)
    assert result.verdict is Verdict.REALIZABLE
    moves = automaton_moves(compiled, result.strategy)
    assert moves
    for a, b in moves:
        assert b in mm.moves(agent.motion, RING, a), (a, b)
    values = automaton_values(result.strategy)
    start = compiled.encoding.state(values[0])
    assert start == (
        agent.start if agent.motion is Motion.OMNI else mm.Pose(agent.start, agent.heading)
    )
