"""Explanations of scenario agents (issue 12): a wall that cuts a patrol, a door nobody can
push, two agents that cannot both reach their targets under collision avoidance. Each names
the right cells, and its clauses sit at the right lines of the agent's structured slugs with
the Origin the compiler gave them; the run's operator-needed outcome carries one; the CLI
prints it, as JSON too, and writes the environment's play as a trace the viewers read."""

from __future__ import annotations

import json
from pathlib import Path

from support.cli_run import assert_one_error_line, run
from teamsynth.compiler.compile import compile_agent
from teamsynth.explain.explanation import Explanation, explain_agent
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.runtime.trace import read_trace
from teamsynth.scenario.load import load_scenario, parse_scenario
from teamsynth.scenario.model import HiddenObstacle

SCENARIOS = Path(__file__).parent / "scenarios"

TWO_ROOMS = """\
name: {name}
grid:
  map: |
    #######
    #..#..#
    #.....#
    #..#..#
    #######
obstacle_types:
  door: {{action: push, resolve_at: self}}
  uncertain: {{action: sense, resolve_at: neighbours}}
hidden:
  - {{cell: 17, type: {kind}}}
agents:
  quad: {{capabilities: [fly, sense], motion: omni, start: 8, patrol: [8, 12]}}
"""


def two_rooms(kind: str):
    return parse_scenario(TWO_ROOMS.format(name=kind, kind=kind), f"{kind}.yaml")


def assert_at_their_lines(e: Explanation, structured: str) -> None:
    """Every clause of the core is the formula on its line of the agent's structured slugs."""
    lines = structured.splitlines()
    for c in e.core:
        assert c.line is not None and lines[c.line - 1].strip() == c.text, c


def origins(e: Explanation, kind: str) -> list:
    return [c.origin for c in e.core if c.origin is not None and c.origin.kind == kind]


# --- a door nobody can push ----------------------------------------------------------------


def test_a_door_nobody_can_push_is_named_with_the_cell_every_route_passes():
    scenario = two_rooms("door")
    door = HiddenObstacle(17, "door")
    e = explain_agent(scenario, "quad", known=[door])
    assert not e.realizable
    assert e.sentence == (
        "quad cannot reach patrol target 12: every route from 8 passes 17, a door quad cannot push"
    )
    (obstacle,) = origins(e, "obstacle")
    assert (obstacle.cell, obstacle.detail) == (17, "door")
    # the motion rules of one room: the one the core shows no way out of but the door
    rooms = ({8, 9, 15, 16, 22, 23}, {11, 12, 18, 19, 25, 26})
    assert any({o.cell for o in origins(e, "motion")} <= room for room in rooms)
    assert_at_their_lines(e, compile_agent(scenario, "quad", known_obstacles=[door]).structured)


def test_a_run_that_meets_a_door_nobody_can_push_ends_with_the_explanation():
    result = simulate(two_rooms("door"), RunOptions())
    assert result.outcome is Outcome.OPERATOR_NEEDED
    why = result.trace.end["explanation"]
    assert why["agent"] == "quad" and why["verdict"] == "unrealizable"
    assert "passes 17, a door quad cannot push" in why["sentence"]
    assert why["why_no_teammate"] == "no other agent has the capability to push the door at cell 17"
    assert any(c["origin"] == {"kind": "obstacle", "agent": "quad", "cell": 17, "detail": "door"}
               for c in why["core"]["guarantees"])  # fmt: skip
    (needed,) = [e for _, e in result.trace.events("operator_needed")]
    assert needed["explanation"] == why


# --- a wall that cuts a patrol -------------------------------------------------------------


def test_a_wall_found_on_the_only_way_ends_the_run_explaining_the_cut_patrol():
    scenario = two_rooms("uncertain")
    scenario = parse_scenario(
        TWO_ROOMS.format(name="cut", kind="uncertain, traversable: false"), "cut.yaml"
    )
    result = simulate(scenario, RunOptions())
    assert result.outcome is Outcome.OPERATOR_NEEDED
    why = result.trace.end["explanation"]
    assert why["sentence"].startswith("quad cannot reach patrol target 12: every route from ")
    assert why["sentence"].endswith("passes 17, a known wall")
    walls = [c for c in why["core"]["guarantees"] if (c["origin"] or {}).get("kind") == "obstacle"]
    assert [(c["origin"]["cell"], c["text"]) for c in walls] == [(17, "!(cell_quad' = 17)")]


WALLED_IN = """\
name: walled
grid:
  map: |
    #######
    #.....#
    #######
    #..####
    #######
agents:
  rover: {capabilities: [walk], motion: omni, start: 8, patrol: [8, 12]}
"""


def test_a_start_the_walls_shut_in_is_said_so_with_the_cells_it_can_reach():
    scenario = parse_scenario(WALLED_IN, "walled.yaml")
    e = explain_agent(scenario, "rover", start=22)
    assert e.sentence == (
        "rover cannot reach patrol target 8: walls shut 22 in with the cells it can reach "
        "(22-23), and 8 is not among them"
    )
    assert origins(e, "obstacle") == []


# --- two agents that cannot both reach their targets ----------------------------------------


def test_two_walkers_in_a_corridor_name_the_cells_both_need_and_the_collision_rule():
    scenario = load_scenario(SCENARIOS / "corridor.yaml")
    e = explain_agent(scenario, "west")
    assert e.sentence == (
        "west cannot patrol 10 and 16 while keeping clear of east: every route from 10 to "
        "16 passes 11-15, which east too must pass or stand on to reach its targets 10 and 16"
    )
    (rule,) = origins(e, "collision")
    assert rule.other == "east"
    collision = next(c for c in e.guarantees if c.origin is rule)
    assert collision.text == "cell_west' != cell_east'"
    # the assumptions it needs are east's: its motion, its targets, never onto west
    kinds = {c.origin.kind for c in e.assumptions if c.origin is not None}
    assert {"teammate target", "teammate motion"} <= kinds
    assert all(c.origin is not None and c.origin.other == "east" for c in e.assumptions)
    assert_at_their_lines(e, compile_agent(scenario, "west").structured)
    # the environment's play: east holds its target 16, west never gets there
    assert e.play is not None and e.play.loop_from is not None
    assert {step["cell_east"] for step in e.play.inputs} == {16}
    assert 16 not in {step["cell_west"] for step in e.play.outputs}


# --- the command line ------------------------------------------------------------------------


def test_explain_prints_the_core_at_its_lines_and_the_sentence(tmp_path):
    r = run("explain", SCENARIOS / "corridor.yaml", "--agent", "west", "--no-color")
    assert r.exit_code == 1, r.output
    assert "corridor/west.structuredslugs (west): unrealizable" in r.stdout
    assert "west never moves where east moves to" in r.stdout
    assert "every route from 10 to 16 passes 11-15" in r.stdout
    assert "environment's winning play" in r.stdout


def test_explain_json_and_the_play_as_a_trace_the_viewers_read(tmp_path):
    trace = tmp_path / "play.jsonl"
    r = run("explain", SCENARIOS / "corridor.yaml", "--agent", "west", "--json", "--trace", trace)
    assert r.exit_code == 1, r.output
    data = json.loads(r.stdout)
    assert data["scenario"] == "corridor"
    (west,) = data["explanations"]
    assert west["agent"] == "west" and west["core"]["guarantees"]
    t = read_trace(trace)
    assert t.end["outcome"] == "unrealizable" and t.end["explanation"] == west
    assert len(t.ticks) == len(west["play"]["steps"])
    assert {tick.agents["east"].goal for tick in t.ticks} == {"environment"}
    assert [tick.agents["west"].cell for tick in t.ticks] == [
        s["system"]["cell_west"] for s in west["play"]["steps"]
    ]
    page = tmp_path / "play.html"
    assert run("replay", trace, "-o", page).exit_code == 0 and page.exists()


def test_explain_a_spec_file_shows_file_and_line(tmp_path):
    spec = tmp_path / "never.slugsin"
    spec.write_text("[INPUT]\n[OUTPUT]\nx\n[SYS_TRANS]\n! x'\n[SYS_LIVENESS]\nx\n")
    r = run("explain", spec, "--no-color")
    assert r.exit_code == 1, r.output
    assert f"{spec}:5  SYS_TRANS" in r.stdout and f"{spec}:7  SYS_LIVENESS" in r.stdout


def test_a_realizable_scenario_has_nothing_to_explain():
    r = run("explain", SCENARIOS / "corridor.yaml", "--agent", "west", "--known", "13")
    assert r.exit_code == 1  # still unrealizable, now walled off too
    r = run("explain", SCENARIOS / "doorway.yaml", "--json")
    assert r.exit_code == 0, r.output
    assert [e["verdict"] for e in json.loads(r.stdout)["explanations"]] == [
        "realizable",
        "realizable",
    ]


def test_bad_known_cells_and_agents_are_one_error_line():
    corridor = SCENARIOS / "corridor.yaml"
    assert_one_error_line(
        run("explain", corridor, "--known", "0"),
        r"error: --known 0: cell 0 is not a free cell of the map",
    )
    assert_one_error_line(
        run("explain", corridor, "--known", "12:door"),
        r"error: --known 12:door: unknown obstacle type 'door'; types are: none",
    )
    assert_one_error_line(
        run("explain", corridor, "--agent", "north"),
        r"error: unknown agent 'north'; agents are: west, east",
    )


def test_synthesize_explain_adds_the_explanation_to_an_unrealizable_result(tmp_path):
    r = run("synthesize", SCENARIOS / "corridor.yaml", "--explain", "--json", "-o", tmp_path)
    assert r.exit_code == 1, r.output
    rows = json.loads(r.stdout)["agents"]
    assert [row["explanation"]["agent"] for row in rows] == ["west", "east"]
    assert "keeping clear of west" in rows[1]["explanation"]["sentence"]
    spec = tmp_path / "never.slugsin"
    spec.write_text("[INPUT]\n[OUTPUT]\nx\n[SYS_TRANS]\n! x'\n[SYS_LIVENESS]\nx\n")
    r = run("synthesize", spec, "--explain", "--no-color")
    assert r.exit_code == 1 and f"{spec}:5  SYS_TRANS" in r.stdout
    assert "then step 0 again, for ever" in r.stdout
