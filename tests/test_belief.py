"""Teammates through belief (issue 11): the compiled transitions, state by state, against the
visibility rule computed here on the other agent's true positions; collisions by capability."""

from __future__ import annotations

import pytest

from support.builders import TYPES, digit, grid_of, quad
from teamsynth.compiler.compile import CompiledAgent, compile_agent
from teamsynth.compiler.encoding import decode, encode
from teamsynth.errors import InvariantViolation
from teamsynth.scenario.model import (
    Agent,
    BeliefRegion,
    CollisionRule,
    Heading,
    Motion,
    Patrol,
    Scenario,
    Sight,
    TeammateModel,
)
from teamsynth.scenario.visibility import visible
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.backend import SynthOptions
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Verdict
from teamsynth.synth.symbolic import build

#:   0  1  2  3  4
#:   5  #  7  #  9
#:  10 11 12 13 14
GRID = grid_of(".....", ".#.#.", ".....")
RADIUS = 2.0
WEST = BeliefRegion("west", (0, 1, 5, 10, 11))
EAST = BeliefRegion("east", (2, 3, 4, 7, 9, 12, 13, 14))


def walker(name: str, start: int, objective: Patrol, **kw) -> Agent:
    return Agent(name, frozenset({"push"}), Motion.OMNI, start, None, objective, **kw)


def believing(regions: tuple[BeliefRegion, ...] = ()) -> tuple[tuple[str, TeammateModel], ...]:
    return (("bot", TeammateModel(Sight.BELIEF, RADIUS, regions)),)


def scenario(me: Agent, *rules: CollisionRule) -> Scenario:
    bot = walker("bot", 14, Patrol(14, 10))
    return Scenario("belief", GRID, TYPES, (), (me, bot), collisions=rules)


def expected_next(
    c: int, d: int, value: int, regions: tuple[BeliefRegion, ...], first: int, collide: bool
):
    """The values the other agent's input may take next, from where it may truly be: at
    `value`, or (a belief value) anywhere in its region that the agent, at `d` a step ago,
    did not see; it stays or steps N/E/S/W, onto the agent's cell `c` only if they cannot
    collide; the agent at `c` sees it there or not."""
    if value < first:
        truly = {value}
    else:
        region = regions[value - first]
        truly = {x for x in region.cells if not visible(GRID, d, x, RADIUS)}
    out = set()
    for x in truly:
        for y in {x, *GRID.neighbours(x)} - ({c} if collide else set()):
            if visible(GRID, c, y, RADIUS):
                out.add(y)
            else:
                out.add(first + next(k for k, r in enumerate(regions) if y in r.cells))
    return out


def compiled_next(compiled: CompiledAgent):
    """For every (own cell, own cell a step ago, input value), the next input values ENV_TRANS
    allows, read off its BDD."""
    spec = compiled.spec()
    sym = build(spec, reorder=False)
    enc = compiled.encoding
    (var,) = enc.inputs
    assert enc.prev is not None
    known = {enc.cell.name, enc.prev.name, var.name}
    fixed = [b for b in spec.variables if b.split("@")[0] in known]
    free = [b for b in spec.variables if b not in fixed]
    post = [b + "'" for b in spec.inputs]
    u = sym.mgr.exist(set(free), sym.env_trans)
    (b,) = enc.beliefs
    values = [*GRID.free_cells, *range(b.first, b.first + len(b.regions))]
    out = {}
    for c in GRID.free_cells:
        for d in {c, *GRID.neighbours(c)}:
            for v in values:
                now = {enc.cell.name: c, enc.prev.name: d, var.name: v}
                here = sym.mgr.let(encode(fixed, now), u)
                nexts = set()
                for model in sym.mgr.pick_iter(here, care_vars=set(post)):
                    nexts.add(decode(spec.inputs, [model[p] for p in post])[var.name])
                out[c, d, v] = nexts
    return out, b


@pytest.mark.parametrize("motion", ["omni", "heading"])
@pytest.mark.parametrize(
    "regions", [(), (WEST, EAST)], ids=["one region of every cell", "west and east"]
)
def test_compiled_belief_transitions_equal_the_visibility_rule_state_by_state(regions, motion):
    if motion == "omni":
        me = quad(0, Patrol(0, 4), teammates=believing(regions))
    else:
        me = digit(0, Heading.E, Patrol(0, 4), teammates=believing(regions))
    s = scenario(me)
    collide = s.collide(me, s.agent("bot"))
    assert collide is (motion == "heading")  # Digit walks, as the other agent does
    got, b = compiled_next(compile_agent(s, me.name))
    assert b.regions == (regions or (BeliefRegion("anywhere", GRID.free_cells),))
    assert b.first == 15
    for (c, d, v), nexts in got.items():
        assert nexts == expected_next(c, d, v, b.regions, b.first, collide), (c, d, v)


def test_a_belief_value_may_become_any_cell_the_other_could_reach_from_where_it_was_unseen():
    """A spot check of the rule: the quadcopter at 0, a step ago at 1, Digit out of sight."""
    me = quad(0, Patrol(0, 4), teammates=believing())
    got, b = compiled_next(compile_agent(scenario(me), "quad"))
    # from 1, radius 2, it saw 0-3 and 5, 7; 11 is behind the wall at 6, the rest too far
    unseen_from_1 = {x for x in GRID.free_cells if not visible(GRID, 1, x, RADIUS)}
    assert unseen_from_1 == {4, 9, 10, 11, 12, 13, 14}
    # a step from there: those or 3, 5, 7; from 0 it sees 5 and 10 among them, not 11 (sqrt 5)
    assert got[0, 1, b.first] == {5, 10, b.first}


def test_collision_rule_is_on_for_two_walkers_and_off_for_a_flier_above_a_walker():
    flier = quad(0, Patrol(0, 4), teammates=believing())
    text = compile_agent(scenario(flier), "quad").structured
    assert "cell_quad' != cell_bot'" not in text
    assert "cell_bot' != cell_quad" not in text
    me = walker("me", 0, Patrol(0, 4), teammates=believing())
    text = compile_agent(scenario(me), "me").structured
    assert "cell_me' != cell_bot'" in text
    assert "cell_bot' != cell_me" in text
    # the scenario's word decides over the capabilities
    forced = scenario(flier, CollisionRule(frozenset({"quad", "bot"}), True))
    assert "cell_quad' != cell_bot'" in compile_agent(forced, "quad").structured


def test_walkers_collide_fliers_collide_a_flier_and_a_walker_do_not():
    a, b = walker("a", 0, Patrol(0, 4)), walker("b", 14, Patrol(14, 10))
    f, g = quad(0, Patrol(0, 4)), Agent("g", frozenset({"fly"}), Motion.OMNI, 4, None, Patrol(4, 0))
    s = Scenario("c", GRID, TYPES, (), (a, b, f, g))
    assert s.collide(a, b) and s.collide(f, g)
    assert not s.collide(a, f) and not s.collide(f, b)
    off = Scenario(
        "c", GRID, TYPES, (), (a, b), collisions=(CollisionRule(frozenset("ab"), False),)
    )
    assert not off.collide(a, b) and not off.collide(b, a)


@pytest.mark.parametrize("me_name", ["quad", "me"])
def test_a_belief_spec_is_structured_slugs_that_parses_back_and_is_realizable(me_name):
    if me_name == "quad":
        me = quad(0, Patrol(0, 4), teammates=believing((WEST, EAST)))
    else:
        me = walker("me", 0, Patrol(0, 4), teammates=believing((WEST, EAST)))
    compiled = compile_agent(scenario(me), me_name)
    text = compiled.structured
    spec = parse_slugsin(compile_structured(text, compiled.source), compiled.source)
    assert {b.split("@")[0] for b in spec.inputs} == {"cell_bot"}
    assert f"prev_{me_name}" in {b.split("@")[0] for b in spec.outputs}
    assert "# input cell_bot: bot's cell within sight (radius 2), else 15 + " in text
    result = BuiltinBackend().solve(spec, SynthOptions())
    assert result.verdict is Verdict.REALIZABLE


def test_the_first_look_is_from_the_start_the_other_out_of_sight_is_its_regions_value():
    far = quad(0, Patrol(0, 4), teammates=believing((WEST, EAST)))
    compiled = compile_agent(scenario(far), "quad")
    assert "cell_bot = 16" in compiled.structured  # 14, unseen from 0: east's value
    near = compile_agent(scenario(far), "quad", start=13)
    assert "cell_bot = 14" in near.structured  # seen from 13
    assert "prev_quad = 13" in near.structured


SMALL_TEAM = """\
grid:
  map: |
    .....
    .#.#.
    .....
agents:
  quad: {capabilities: [fly], motion: omni, start: 0, patrol: [0, 4]}
  bot:
    capabilities: [push]
    motion: omni
    start: 14
    patrol: [14, 10]
    others:
      quad: {belief: {radius: 2, regions: {west: [{from: [0, 0], to: [2, 1]}],
                                           east: [{from: [0, 2], to: [2, 4]}]}}}
collisions: {bot-quad: true}
"""


def test_compile_writes_a_belief_spec_that_parses_back_and_synthesize_decides_it(tmp_path):
    from click.testing import CliRunner

    from teamsynth.cli import main

    path = tmp_path / "team.yaml"
    path.write_text(SMALL_TEAM)
    out = tmp_path / "specs"
    compiled = CliRunner().invoke(main, ["compile", str(path), "-o", str(out)])
    assert compiled.exit_code == 0, compiled.output
    text = (out / "bot.structuredslugs").read_text()
    assert "[INPUT]\ncell_quad:0...16\n" in text  # 15 cells' codes, then west and east
    assert "cell_bot' != cell_quad'" in text  # the scenario says they collide
    parse_slugsin(compile_structured(text, "bot.structuredslugs"))
    result = CliRunner().invoke(main, ["synthesize", str(path), "-q", "--json", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert '"verdict": "realizable"' in result.stdout


def test_input_values_give_a_believed_agent_as_seen_from_where_the_agent_stood():
    me = quad(0, Patrol(0, 4), teammates=believing((WEST, EAST)))
    enc = compile_agent(scenario(me), "quad").encoding
    assert enc.input_values({"bot": 14}, seen_from=13) == {"cell_bot": 14}  # in sight
    assert enc.input_values({"bot": 14}, seen_from=0) == {"cell_bot": 16}  # east, unseen
    assert enc.input_values({"bot": 11}, seen_from=1) == {"cell_bot": 15}  # behind the wall
    with pytest.raises(InvariantViolation, match="cell_bot is a belief input"):
        enc.input_values({"bot": 14})
