"""Scenario YAML: the paper's case studies load, and every bad input is one located message."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teamsynth.errors import ScenarioError
from teamsynth.scenario.load import load_scenario, parse_scenario
from teamsynth.scenario.model import (
    Heading,
    HiddenObstacle,
    Motion,
    ObstacleType,
    Patrol,
    ResolveAt,
    Sight,
    Stay,
    Visit,
)
from teamsynth.scenario.validate import check_scenario

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
PAPER = ["door", "scouting", "chain", "door-flipped", "door-even"]

# A 5x5 world: a pillar at 12, a door at 8, one omni agent. Line numbers are used below.
SMALL = """\
name: small
grid:
  map: |
    #####
    #...#
    #.#.#
    #...#
    #####
obstacle_types:
  door: {action: push, resolve_at: self}
hidden:
  - {cell: 8, type: door}
agents:
  bot:
    capabilities: [push]
    motion: omni
    start: 6
    patrol: [16, 18]
"""

# A one-row corridor, cells 6, 7, 8: a heading agent cannot turn back in it.
CORRIDOR = """\
grid:
  map: |
    #####
    #...#
    #####
agents:
  digit: {capabilities: [], motion: heading, start: 6, heading: E, patrol: [8, 6]}
"""


# SMALL with the map cut into three columns: cells 6, 11, 16 | 8, 13, 18 (the pillar wall grows).
WALLED = SMALL.replace("#...#\n    #.#.#\n    #...#", "#.#.#\n    #.#.#\n    #.#.#")


def error(text: str) -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "s.yaml")
    return str(info.value)


def edit(old: str, new: str, text: str = SMALL) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


# -- good scenarios ----------------------------------------------------------------------------


def test_small_scenario_loads_into_the_model():
    s = parse_scenario(SMALL, "s.yaml")
    assert s.name == "small" and s.source == "s.yaml"
    assert (s.grid.rows, s.grid.cols, s.grid.cell_size) == (5, 5, 1.0)
    assert s.grid.walls == frozenset(range(25)) - {6, 7, 8, 11, 13, 16, 17, 18}
    assert s.obstacle_type("door").resolve_at is ResolveAt.SELF
    assert s.hidden == (HiddenObstacle(8, "door"),)
    bot = s.agent("bot")
    assert bot.capabilities == frozenset({"push"})
    assert (bot.motion, bot.start, bot.heading, bot.others) == (Motion.OMNI, 6, None, "ignore")
    assert bot.objective == Patrol(16, 18)
    assert str(bot.location) == "s.yaml:14:3"


def test_name_defaults_to_the_file_stem(tmp_path):
    path = tmp_path / "my-world.yaml"
    path.write_text(SMALL.replace("name: small\n", ""))
    assert load_scenario(path).name == "my-world"


def test_cells_may_be_written_as_row_and_column():
    s = parse_scenario(edit("start: 6", "start: [1, 1]", edit("[16, 18]", "[[3, 1], 18]")))
    assert s.agent("bot").start == 6
    assert s.agent("bot").objective.cells == (16, 18)


def test_agents_keep_scenario_order():
    text = SMALL + "  alpha: {capabilities: [], motion: omni, start: 7, stay: true}\n"
    text = text.replace("  bot:", "  zed:")
    assert [a.name for a in parse_scenario(text).agents] == ["zed", "alpha"]


def test_stay_true_stays_at_the_start_and_stay_cell_goes_there():
    assert parse_scenario(edit("patrol: [16, 18]", "stay: true")).agent("bot").objective == (
        Stay(6)
    )
    assert parse_scenario(edit("patrol: [16, 18]", "stay: [3, 3]")).agent("bot").objective == (
        Stay(18)
    )


def test_visit_keeps_the_cells_in_order():
    s = parse_scenario(edit("patrol: [16, 18]", "visit: [18, 7, 16]"))
    assert s.agent("bot").objective == Visit((18, 7, 16))


def test_heading_agent_others_and_cell_size():
    text = edit("motion: omni", "motion: heading\n    heading: S\n    others: avoid")
    text = edit("#####\nobstacle", "#####\n  cell_size: 0.5\nobstacle", text)
    s = parse_scenario(text)
    bot = s.agent("bot")
    assert (bot.motion, bot.heading, bot.others, s.grid.cell_size) == (
        Motion.HEADING,
        Heading.S,
        "avoid",
        0.5,
    )


def test_resolve_at_an_explicit_list_of_cells():
    s = parse_scenario(edit("resolve_at: self", "resolve_at: [7, [1, 1]]"))
    assert s.obstacle_type("door").cells == (7, 6)
    assert s.resolution_states(s.hidden[0]) == (7, 6)


def test_random_traversable_is_drawn_from_the_seed_at_load_time():
    def draw(seed: int) -> bool | None:
        hidden = f"{{cell: 8, type: door, traversable: random, seed: {seed}}}"
        return parse_scenario(edit("{cell: 8, type: door}", hidden)).hidden[0].traversable

    draws = [draw(seed) for seed in range(20)]
    assert draws == [draw(seed) for seed in range(20)]  # deterministic
    assert set(draws) == {True, False}  # and actually drawn


def test_traversable_true_or_false_is_kept():
    text = edit("{cell: 8, type: door}", "{cell: 8, type: door, traversable: false}")
    assert parse_scenario(text).hidden[0].traversable is False


# -- errors, each at the offending token -------------------------------------------------------

KEYS = "keys are: capabilities, motion, start, heading, patrol, visit, stay, others"

ERRORS = {
    "unknown top-level key": (
        edit("name: small", "nmae: small"),
        "s.yaml:1:1: unknown key 'nmae' in scenario (did you mean 'name'?); "
        "keys are: name, grid, obstacle_types, hidden, agents, collisions",
    ),
    "unknown agent key": (
        edit("capabilities", "capabilites"),
        f"s.yaml:15:5: unknown key 'capabilites' in agent 'bot' (did you mean 'capabilities'?); "
        f"{KEYS}",
    ),
    "unknown grid key": (
        edit("obstacle_types:", "  cellsize: 2\nobstacle_types:"),
        "s.yaml:9:3: unknown key 'cellsize' in grid (did you mean 'cell_size'?); "
        "keys are: map, cell_size",
    ),
    "unknown obstacle type key": (
        edit("resolve_at: self", "resolve: self"),
        "s.yaml:10:24: unknown key 'resolve' in obstacle type 'door' (did you mean "
        "'resolve_at'?); keys are: action, resolve_at",
    ),
    "unknown hidden obstacle key": (
        edit("type: door}", "type: door, kind: x}"),
        "s.yaml:12:27: unknown key 'kind' in hidden obstacle 1; "
        "keys are: cell, type, traversable, seed",
    ),
    "name of two lines": (
        edit("name: small", "name: |\n  two\n  lines"),
        "s.yaml:1:7: name must be one line of text, not 'two\\nlines\\n'",
    ),
    "missing top-level key": (
        SMALL.split("agents:")[0],
        "s.yaml:1:1: scenario has no 'agents'",
    ),
    "missing agent key": (
        edit("    start: 6\n", ""),
        "s.yaml:14:3: agent 'bot' has no 'start'",
    ),
    "cell of the wrong type": (
        edit("start: 6", "start: north"),
        "s.yaml:17:12: agent 'bot' start must be a cell (an index or [row, col]), not 'north'",
    ),
    "cell list of three": (
        edit("start: 6", "start: [1, 1, 1]"),
        "s.yaml:17:12: agent 'bot' start must be a cell (an index or [row, col]), not a list of 3",
    ),
    "capabilities not a list": (
        edit("[push]", "push"),
        "s.yaml:15:19: agent 'bot' capabilities must be a list of names, not 'push'",
    ),
    "capability not a name": (
        edit("[push]", "[push, 3d]"),
        "s.yaml:15:26: agent 'bot' capability must be a name (letters, digits, _), not '3d'",
    ),
    "negative cell size": (
        edit("obstacle_types:", "  cell_size: -1\nobstacle_types:"),
        "s.yaml:9:14: grid cell_size must be a positive number, not int -1",
    ),
    "map not text": (
        "grid:\n  map: 3\nagents: {}\n",
        "s.yaml:2:8: grid map must be text (map: |), not int 3",
    ),
    "ragged map row": (
        edit("    #.#.#", "    #.#."),
        "s.yaml:6:9: grid map row 2 has 4 columns, row 0 has 5; every row must be the same length",
    ),
    "unknown map character": (
        edit("    #.#.#", "    #.~.#"),
        "s.yaml:6:7: unknown map character '~' at row 2, column 2; "
        "use '#' for a wall and '.' for a free cell",
    ),
    "cell index outside the grid": (
        edit("start: 6", "start: 25"),
        "s.yaml:17:12: agent 'bot' start 25 is outside the 5x5 grid (cells 0..24)",
    ),
    "row and column outside the grid": (
        edit("start: 6", "start: [5, 0]"),
        "s.yaml:17:12: agent 'bot' start [5, 0] is outside the 5x5 grid (rows 0..4, columns 0..4)",
    ),
    "cell inside a wall": (
        edit("[16, 18]", "[16, 12]"),
        "s.yaml:18:18: agent 'bot' patrol target 12 [2, 2] is a wall",
    ),
    "hidden obstacle inside a wall": (
        edit("{cell: 8,", "{cell: 0,"),
        "s.yaml:12:12: hidden obstacle 1 cell 0 [0, 0] is a wall",
    ),
    "two hidden obstacles on one cell": (
        edit("type: door}", "type: door}\n  - {cell: [1, 3], type: door}"),
        "s.yaml:13:12: hidden obstacle 2: cell 8 already holds hidden obstacle 1 (door)",
    ),
    "agent starting on a hidden obstacle": (
        edit("start: 6", "start: 8"),
        "s.yaml:17:12: agent 'bot' starts on the hidden door at cell 8",
    ),
    "unknown obstacle type": (
        edit("type: door}", "type: dor}"),
        "s.yaml:12:21: unknown obstacle type 'dor'; types are: door",
    ),
    "unknown motion": (
        edit("motion: omni", "motion: walk"),
        "s.yaml:16:13: unknown motion 'walk' for agent 'bot'; motions are: omni, heading",
    ),
    "unknown heading": (
        edit("motion: omni", "motion: heading\n    heading: e"),
        "s.yaml:17:14: unknown heading 'e' for agent 'bot'; headings are: N, E, S, W",
    ),
    "unknown resolve_at": (
        edit("resolve_at: self", "resolve_at: neighbors"),
        "s.yaml:10:36: unknown resolve_at 'neighbors' for obstacle type 'door'; "
        "use self, neighbours or a list of cells",
    ),
    "unknown others setting": (
        edit("motion: omni", "motion: omni\n    others: dodge"),
        "s.yaml:17:13: unknown others setting 'dodge' for agent 'bot'; "
        "settings are: ignore, observe, avoid",
    ),
    "heading motion without a heading": (
        edit("motion: omni", "motion: heading"),
        "s.yaml:14:3: agent 'bot' has heading motion but no 'heading' (N, E, S or W)",
    ),
    "omni motion with a heading": (
        edit("motion: omni", "motion: omni\n    heading: N"),
        "s.yaml:17:5: agent 'bot' has omni motion, which has no heading",
    ),
    "no objective": (
        edit("    patrol: [16, 18]\n", ""),
        "s.yaml:14:3: agent 'bot' has no objective; give one of: patrol, visit, stay",
    ),
    "two objectives": (
        SMALL + "    stay: true\n",
        "s.yaml:19:5: agent 'bot' has two objectives (patrol and stay); give exactly one",
    ),
    "patrol of one cell": (
        edit("[16, 18]", "[16]"),
        "s.yaml:18:13: agent 'bot' patrol needs two different cells [A, B]",
    ),
    "stay false": (
        edit("patrol: [16, 18]", "stay: false"),
        "s.yaml:18:11: agent 'bot' stay must be true (stay at the start) or "
        "a cell (an index or [row, col])",
    ),
    "seed without random": (
        edit("type: door}", "type: door, seed: 3}"),
        "s.yaml:12:27: hidden obstacle 1: seed needs traversable: random",
    ),
    "duplicate agent name": (
        SMALL + "  bot: {capabilities: [], motion: omni, start: 7, stay: true}\n",
        "s.yaml:19:3: duplicate agent 'bot' in agents (first at line 14)",
    ),
    "duplicate key inside an agent": (
        edit("motion: omni", "motion: omni\n    motion: heading"),
        "s.yaml:17:5: duplicate key 'motion' in agent 'bot' (first at line 16)",
    ),
    "duplicate obstacle type": (
        edit("obstacle_types:", "obstacle_types:\n  door: {action: x, resolve_at: self}"),
        "s.yaml:11:3: duplicate obstacle type 'door' in obstacle_types (first at line 10)",
    ),
    "agent name that is no name": (
        edit("  bot:", "  my bot:"),
        "s.yaml:14:3: agents: 'my bot' is not a name (letters, digits, _)",
    ),
    "patrol target walled off from the other": (
        WALLED,
        "s.yaml:18:18: agent 'bot' cannot reach patrol target 18 from patrol target 16",
    ),
    "visit target walled off from the start": (
        edit("patrol: [16, 18]", "visit: [18]", WALLED),
        "s.yaml:18:13: agent 'bot' cannot reach visit target 18 from its start 6",
    ),
    "heading agent that would have to reverse": (
        CORRIDOR,
        "s.yaml:7:80: agent 'digit' cannot reach patrol target 6 from patrol target 8",
    ),
    "heading agent facing away from its first target": (
        edit("start: 6, heading: E, patrol: [8, 6]", "start: 7, heading: E, visit: [6]", CORRIDOR),
        "s.yaml:7:76: agent 'digit' cannot reach visit target 6 from its start 7 "
        "(heading motion never reverses)",
    ),
    "heading agent standing against a wall": (
        edit("motion: omni\n    start: 6", "motion: heading\n    heading: E\n    start: 18"),
        "s.yaml:19:14: agent 'bot' cannot reach patrol target 16 from its start 18 (it starts "
        "standing, facing E into a wall or the edge, and restarts only straight ahead)",
    ),
    "YAML syntax error": (
        edit("motion: omni", "motion: omni: x"),
        "s.yaml:16:17: invalid YAML: mapping values are not allowed here",
    ),
    "unclosed flow sequence": (
        edit("[16, 18]", "[16, 18"),
        "s.yaml:19:1: invalid YAML: expected ',' or ']', but got '<stream end>' "
        "(while parsing a flow sequence, line 18)",
    ),
    "unknown YAML tag": (
        edit("start: 6", "start: !cell 6"),
        "s.yaml:17:12: agent 'bot' start: could not determine a constructor for the tag '!cell'",
    ),
    "impossible date": (
        edit("start: 6", "start: 2001-13-45"),
        "s.yaml:17:12: agent 'bot' start: cannot read timestamp 2001-13-45",
    ),
    "control character": (
        edit("bot:", "bot\x07:"),
        "s.yaml:14:6: invalid YAML: character #x0007 is not allowed "
        "(special characters are not allowed)",
    ),
    "empty file": (
        "",
        "s.yaml:1:1: empty scenario; expected a mapping with keys: "
        "name, grid, obstacle_types, hidden, agents, collisions",
    ),
    "a list instead of a mapping": ("- 1\n", "s.yaml:1:1: scenario must be a mapping, not a list"),
    "no agents": (
        SMALL.split("agents:")[0] + "agents: {}\n",
        "s.yaml:13:9: agents: a scenario needs at least one agent",
    ),
}


# -- teammates: how each agent models the others, and who collides -------------------------

# SMALL's map with two agents: a walker and a flier. Line numbers are used below.
TEAM = """\
grid:
  map: |
    #####
    #...#
    #.#.#
    #...#
    #####
agents:
  bot:
    capabilities: [push]
    motion: omni
    start: 6
    patrol: [16, 18]
    others:
      quad:
        belief:
          radius: 4
          regions: {west: [6, [2, 1], 16], east: [{from: [1, 2], to: [3, 3]}]}
  quad: {capabilities: [fly], motion: omni, start: 18, patrol: [18, 6], others: observe}
collisions: {bot-quad: true}
"""


def test_teammates_load_with_their_models_regions_and_collisions():
    s = parse_scenario(TEAM, "t.yaml")
    bot, quad = s.agents
    model = bot.model_of("quad")
    assert (model.sight, model.radius) == (Sight.BELIEF, 4.0)
    assert [(r.name, r.cells) for r in model.regions] == [
        ("west", (6, 11, 16)),
        ("east", (7, 8, 13, 17, 18)),  # the rectangle's free cells: the wall at 12 left out
    ]
    assert quad.model_of("bot").sight is Sight.OBSERVE
    assert s.collide(bot, quad)  # the scenario's word over the capability rule
    assert not parse_scenario(TEAM.replace("collisions: {bot-quad: true}\n", "")).collide(bot, quad)


def test_others_ignore_and_avoid_still_mean_every_other_agent():
    for setting, sight in (("ignore", Sight.IGNORE), ("avoid", Sight.OBSERVE)):
        text = edit("others: observe", f"others: {setting}", TEAM)
        assert parse_scenario(text).agent("quad").model_of("bot").sight is sight
    # a per-agent mapping ignores those it does not list
    text = edit("    others:\n      quad:\n", "    others:\n      quad: observe\n", TEAM)
    text = text.replace("        belief:\n          radius: 4\n", "").replace(
        "          regions: {west: [6, [2, 1], 16], east: [{from: [1, 2], to: [3, 3]}]}\n", ""
    )
    assert parse_scenario(text).agent("bot").model_of("quad").sight is Sight.OBSERVE


def team(old: str, new: str) -> str:
    return edit(old, new, TEAM)


TEAM_ERRORS = {
    "unknown agent modelled": (
        team("      quad:\n        belief", "      qaud:\n        belief"),
        "s.yaml:15:7: agent 'bot' others: unknown agent 'qaud'; other agents are: quad",
    ),
    "an agent modelling itself": (
        team("others: observe", "others: {quad: observe}"),
        "s.yaml:19:82: agent 'quad' cannot model itself; other agents are: bot",
    ),
    "unknown model": (
        team("others: observe", "others: {bot: watch}"),
        "s.yaml:19:87: unknown model 'watch' for agent 'quad''s model of 'bot'; "
        "models are: ignore, observe, avoid, belief",
    ),
    "belief without its radius": (
        team("others: observe", "others: {bot: belief}"),
        "s.yaml:19:87: agent 'quad''s model of 'bot': belief needs {belief: {radius: R}}",
    ),
    "no radius": (
        team("          radius: 4\n", ""),
        "s.yaml:16:9: agent 'bot''s model of 'quad' belief has no 'radius'",
    ),
    "a radius that is no positive number": (
        team("radius: 4", "radius: 0"),
        "s.yaml:17:19: agent 'bot''s model of 'quad' belief radius must be a positive number "
        "of cells, not int 0",
    ),
    "a radius that is text": (
        team("radius: 4", "radius: far"),
        "s.yaml:17:19: agent 'bot''s model of 'quad' belief radius must be a positive number "
        "of cells, not 'far'",
    ),
    "regions that overlap": (
        team("16], east", "17], east"),
        "s.yaml:18:51: agent 'bot''s model of 'quad' belief regions: cell 17 [3, 2] is in both "
        "'west' and 'east'; regions must not overlap",
    ),
    "regions that leave out a free cell": (
        team("[6, [2, 1], 16]", "[6, [2, 1]]"),
        "s.yaml:18:20: agent 'bot''s model of 'quad' belief regions must cover every free "
        "cell; cell 16 [3, 1] is in none",
    ),
    "a region on a wall": (
        team("[6, [2, 1], 16]", "[6, [2, 1], 16, 12]"),
        "s.yaml:18:43: agent 'bot''s model of 'quad' belief regions 'west' cell 12 [2, 2] "
        "is a wall",
    ),
    "a region with no free cell": (
        team("{from: [1, 2], to: [3, 3]}", "{from: [1, 2], to: [3, 3]}], north: [{from: 2, to: 2}"),
        "s.yaml:18:80: agent 'bot''s model of 'quad' belief regions: region 'north' has no "
        "free cell",
    ),
    "a collision pair of one agent": (
        team("bot-quad: true", "bot-bot: true"),
        "s.yaml:20:14: collisions: 'bot-bot' pairs an agent with itself",
    ),
    "a collision pair naming no agent": (
        team("bot-quad: true", "bot-qaud: true"),
        "s.yaml:20:14: collisions: unknown agent 'qaud'; agents are: bot, quad",
    ),
    "a collision pair given twice": (
        team("bot-quad: true", "bot-quad: true, quad-bot: false"),
        "s.yaml:20:30: collisions: the pair 'quad-bot' is given twice",
    ),
    "a collision that is not true or false": (
        team("bot-quad: true", "bot-quad: often"),
        "s.yaml:20:24: collisions 'bot-quad' must be true or false, not 'often'",
    ),
    "a collision key that is no pair": (
        team("bot-quad: true", "bot: true"),
        "s.yaml:20:14: collisions: a key is two agent names joined by '-', not 'bot'",
    ),
}


@pytest.mark.parametrize("case", TEAM_ERRORS)
def test_bad_teammates_give_one_located_line(case):
    text, expected = TEAM_ERRORS[case]
    assert error(text) == expected


@pytest.mark.parametrize("case", ERRORS)
def test_bad_scenario_gives_one_located_line(case):
    text, expected = ERRORS[case]
    assert error(text) == expected
    assert "\n" not in expected


def test_heading_agent_starting_against_a_wall_fails_check_as_its_spec_is_unrealizable(tmp_path):
    """The spec starts a heading agent standing: its first move is straight ahead or none. So
    one facing a wall can never move; `check` says so (exit 2), where it used to pass a
    scenario whose spec is unrealizable. Facing into the room, the same agent is fine."""
    from click.testing import CliRunner

    from teamsynth.cli import main
    from teamsynth.compiler.compile import compile_agent
    from teamsynth.synth.builtin import BuiltinBackend
    from teamsynth.synth.result import SynthOptions, Verdict

    facing, message = ERRORS["heading agent standing against a wall"]
    path = tmp_path / "s.yaml"
    path.write_text(facing)
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == ["error: " + message.replace("s.yaml", str(path), 1)]
    # the spec agrees: a scenario that passes check with the agent turned round is realizable
    turned = parse_scenario(facing.replace("heading: E", "heading: N"))
    spec = compile_agent(turned, "bot").spec()
    assert BuiltinBackend().solve(spec, SynthOptions()).verdict is Verdict.REALIZABLE
    # and the one check refused is not: forced past the loader, it is unrealizable
    trapped = dataclasses.replace(turned.agent("bot"), heading=Heading.E)
    forced = dataclasses.replace(turned, agents=(trapped,))
    spec = compile_agent(forced, "bot").spec()
    assert BuiltinBackend().solve(spec, SynthOptions()).verdict is Verdict.UNREALIZABLE


def test_missing_file_is_a_scenario_error(tmp_path):
    path = tmp_path / "nope.yaml"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == f"{path}: cannot read file: No such file or directory"


def test_non_utf8_file_is_a_scenario_error(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == f"{path}: not a text file (byte 9 is not UTF-8)"


# -- warnings ----------------------------------------------------------------------------------


def test_a_valid_scenario_whose_obstacles_someone_resolves_has_no_warnings():
    assert check_scenario(parse_scenario(SMALL, "s.yaml")) == []


def test_an_obstacle_no_agent_can_resolve_needs_an_operator():
    warnings = [str(w) for w in check_scenario(parse_scenario(edit("[push]", "[grab]"), "s.yaml"))]
    assert warnings == [
        "s.yaml:10:3: obstacle type 'door' is resolved by 'push', which no agent has; "
        "capabilities are: grab",
        "s.yaml:12:5: hidden door at cell 8 cannot be resolved by any agent "
        "(no agent has 'push'): the run will need an operator",
        "s.yaml:14:3: capability 'grab' of agent 'bot' resolves no obstacle type; "
        "obstacle types' actions are: push",
    ]


def test_an_obstacle_out_of_the_capable_agents_reach_needs_an_operator():
    # The door at 8 is in the right column, the pusher walled into the left one.
    text = edit("patrol: [16, 18]", "patrol: [6, 16]", WALLED)
    warnings = [str(w) for w in check_scenario(parse_scenario(text, "s.yaml"))]
    assert warnings == [
        "s.yaml:12:5: hidden door at cell 8 cannot be resolved by any agent (no agent with "
        "'push' can reach a cell it is resolved from): the run will need an operator"
    ]


# -- the paper's case studies ------------------------------------------------------------------

FACTS = {
    # name: rows 1-5, hidden (cell, type, traversable), digit (start, patrol), quad (start, patrol)
    "door": (
        ["#.......#...#", "#.......#...#", "#...#.......#", "#.......#...#", "#.......#...#"],
        [(47, "door", None)],
        (71, (58, 28)),
        (14, (54, 49)),
    ),
    "scouting": (
        ["#.......#...#", "#...........#", "#...#...#...#", "#...........#", "#.......#...#"],
        [(34, "uncertain", False), (60, "uncertain", True)],
        (71, (41, 49)),
        (14, (28, 58)),
    ),
    "chain": (
        ["#...#...#...#", "#...#...#...#", "#...........#", "#...#...#...#", "#...#...#...#"],
        [(43, "uncertain", True), (47, "door", None)],
        (58, (41, 45)),
        (49, (22, 76)),
    ),
    "door-flipped": (
        ["#...#.......#", "#...#.......#", "#.......#...#", "#...#.......#", "#...#.......#"],
        [(43, "door", None)],
        (71, (32, 62)),
        (66, (40, 49)),
    ),
    "door-even": (
        ["#.....#.....#", "#.....#.....#", "#...........#", "#.....#.....#", "#.....#.....#"],
        [(45, "door", None)],
        (72, (60, 36)),
        (66, (28, 48)),
    ),
}


def walls_of(rows: list[str]) -> frozenset[int]:
    full = ["#" * 13, *rows, "#" * 13]
    return frozenset(
        r * 13 + c for r, row in enumerate(full) for c, ch in enumerate(row) if ch == "#"
    )


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenario_matches_the_papers_facts(name):
    rows, hidden, (digit_start, digit_patrol), (quad_start, quad_patrol) = FACTS[name]
    s = load_scenario(SCENARIOS / f"{name}.yaml")
    assert s.name == name
    assert (s.grid.rows, s.grid.cols) == (7, 13)
    assert s.grid.walls == walls_of(rows)
    assert [(h.cell, h.type, h.traversable) for h in s.hidden] == hidden
    assert s.obstacle_types == (
        ObstacleType("door", "push", ResolveAt.SELF),
        ObstacleType("uncertain", "sense", ResolveAt.NEIGHBOURS),
    )
    quad, digit = s.agents
    assert (quad.name, quad.capabilities, quad.motion, quad.heading) == (
        "quad",
        {"fly", "sense"},
        Motion.OMNI,
        None,
    )
    assert (digit.name, digit.capabilities, digit.motion, digit.heading) == (
        "digit",
        {"push", "grab"},
        Motion.HEADING,
        Heading.E,
    )
    assert (digit.start, digit.objective) == (digit_start, Patrol(*digit_patrol))
    assert (quad.start, quad.objective) == (quad_start, Patrol(*quad_patrol))


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenario_warns_only_about_grab(name):
    """'fly' resolves no obstacle either, but it is no action: it makes the quadcopter fly
    above Digit (Scenario.collide), so it is not warned about."""
    s = load_scenario(SCENARIOS / f"{name}.yaml")
    assert [w.message for w in check_scenario(s)] == [
        "capability 'grab' of agent 'digit' resolves no obstacle type; "
        "obstacle types' actions are: push, sense",
    ]


def test_door_scenario_hides_the_door_from_digits_patrol():
    s = load_scenario(SCENARIOS / "door.yaml")
    assert s.hidden == (HiddenObstacle(47, "door"),)
    assert s.resolution_states(s.hidden[0]) == (47,)
    assert s.agent("digit").start == 71 and s.agent("digit").objective.cells == (58, 28)


def test_scouting_uncertain_region_is_sensed_from_its_free_neighbours():
    s = load_scenario(SCENARIOS / "scouting.yaml")
    region = s.hidden[0]
    assert (region.cell, region.traversable) == (34, False)
    # N (21) and S (47) are walls; E then W, in N/E/S/W order.
    assert s.resolution_states(region) == (35, 33)


# -- never a traceback -------------------------------------------------------------------------

SEEDS = [SMALL, CORRIDOR, *((SCENARIOS / f"{n}.yaml").read_text() for n in PAPER[:2])]
SNIPPETS = st.sampled_from(
    list(":-[]{},#.&*!|>'\"?\n\t ")
    + [
        "0",
        "99",
        "-1",
        "true",
        "random",
        "~",
        "[1, 2]",
        "{}",
        "heading",
        "motion",
        "stay",
        "patrol: [6, 6]",
        "\n  - ",
        "\n    ",
        "!!int",
        "&a",
        "*a",
        "<<: ",
    ]
)


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = min(len(text), i + draw(st.integers(0, 6)))
        text = text[:i] + draw(st.one_of(st.just(""), SNIPPETS)) + text[j:]
    return text


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_scenarios_load_or_raise_a_located_scenario_error(text):
    try:
        parse_scenario(text, "m.yaml")
    except ScenarioError as e:
        assert e.location is not None and e.location.file == "m.yaml"
        assert "\n" not in e.message


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80))
def test_any_text_loads_or_raises_a_scenario_error(text):
    try:
        parse_scenario(text, "t.yaml")
    except ScenarioError:
        pass


def test_check_reports_a_bad_teammate_model_at_its_place_and_exits_2(tmp_path):
    from click.testing import CliRunner

    from teamsynth.cli import main

    path = tmp_path / "t.yaml"
    path.write_text(TEAM.replace("radius: 4", "radius: -1"))
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2
    assert f"{path}:17:19: agent 'bot''s model of 'quad' belief radius must be" in result.output
    path.write_text(TEAM)
    assert CliRunner().invoke(main, ["check", str(path)]).exit_code == 0
