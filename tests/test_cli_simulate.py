"""`teamsynth simulate` and `teamsynth trace diff` on the command line, and the live grid view."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import pytest
from rich.console import Console

from support.cli_run import assert_one_error_line, run
from teamsynth.cli import runs
from teamsynth.errors import TeamsynthError
from teamsynth.runtime.trace import AgentSnapshot, Tick, read_trace
from teamsynth.runtime.world import World
from teamsynth.scenario.load import load_scenario
from teamsynth.view.live import agent_letters, frame

ROOT = Path(__file__).parents[1]
DOOR = ROOT / "scenarios" / "door.yaml"
ANSI = re.compile(r"\x1b\[")
FORCED = {"FORCE_COLOR": "1", "TERM": "xterm-256color", "NO_COLOR": None}


@pytest.fixture(scope="module")
def door(tmp_path_factory):
    """One run of the door case study with --trace and --waypoints (CliRunner: not a TTY)."""
    out = tmp_path_factory.mktemp("door")
    trace, waypoints = out / "door.jsonl", out / "door.csv"
    result = run("simulate", DOOR, "--trace", trace, "--waypoints", waypoints)
    return result, trace, waypoints


# --- simulate: the door case study ------------------------------------------------------------


def test_simulating_the_door_completes_and_writes_a_trace_that_reads_back(door):
    result, trace_path, _ = door
    assert result.exit_code == 0, result.output
    trace = read_trace(trace_path)
    assert trace.end["outcome"] == "completed"
    assert trace.header["scenario"] == "door"
    assert [t.tick for t in trace.ticks] == list(range(len(trace.ticks)))
    assert trace.events("discovered")[0][1]["cell"] == 47


def test_waypoints_have_a_row_per_tick_and_agent_at_the_cell_centres(door):
    _, trace_path, waypoints = door
    trace = read_trace(trace_path)
    rows = list(csv.DictReader(waypoints.read_text().splitlines()))
    assert len(rows) == len(trace.ticks) * 2
    # tick 0: quad starts at 14 (row 1, col 1), digit at 71 (row 5, col 6) of the 7x13 grid
    assert rows[0] == {"tick": "0", "agent": "quad", "cell": "14", "x": "1.5", "y": "5.5"}
    assert rows[1] == {"tick": "0", "agent": "digit", "cell": "71", "x": "6.5", "y": "1.5"}
    by_tick_agent = {(int(r["tick"]), r["agent"]): int(r["cell"]) for r in rows}
    assert all(by_tick_agent[t.tick, n] == a.cell for t in trace.ticks for n, a in t.agents.items())


def test_without_a_terminal_stdout_is_the_plain_event_log_then_the_summary(door):
    result, _, _ = door
    lines = result.stdout.splitlines()
    assert re.search(r"^tick 12\s+quad\s+discovered door at 47 from 46$", result.stdout, re.M)
    assert re.search(
        r"^tick \d+\s+digit\s+resolved the door at 47 from 47: opened$", result.stdout, re.M
    )
    log = [line for line in lines if line.startswith("tick ")]
    assert log and not any("synthesized" in line for line in log)  # summary counts them
    assert "##" not in result.stdout  # no grid
    assert not ANSI.search(result.stdout)
    summary = result.stdout[result.stdout.index("simulation door") :]
    for row in (
        r"outcome\s+│ completed",
        r"ticks\s+│ \d+",
        r"syntheses\s+│ \d+ \([\d.]+ s in all",
        r"discovered\s+│ 1\b",
        r"synthesis\s+│ \d+",
    ):
        assert re.search(row, summary), row


def test_json_prints_only_the_end_record_with_event_counts(tmp_path):
    result = run("simulate", DOOR, "--steps", "3", "--json")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert len(lines) == 1, result.stdout
    doc = json.loads(lines[0])
    assert doc["outcome"] == "step limit"
    assert doc["ticks"] == 3
    assert doc["events"]["synthesis"] == doc["syntheses"] >= 2
    assert doc["synthesis_max_s"] <= doc["synthesis_s"]


def test_an_obstacle_nobody_can_resolve_exits_1_with_operator_needed(tmp_path):
    scenario = tmp_path / "nopush.yaml"
    scenario.write_text(DOOR.read_text().replace("[push, grab]", "[grab]"))
    result = run("simulate", scenario, "--trace", tmp_path / "t.jsonl")
    assert result.exit_code == 1, result.output
    assert re.search(
        r"quad\s+operator needed: no other agent has the capability to push the door at cell 47; "
        r"it blocks quad's objective patrol \[54, 49\]",
        result.stdout,
    )
    assert read_trace(tmp_path / "t.jsonl").end["outcome"] == "operator needed"


def test_on_a_terminal_the_live_view_draws_the_grid(monkeypatch):
    monkeypatch.setattr(runs, "_stdout_is_terminal", lambda: True)
    result = run("simulate", DOOR, "--steps", "13", "--delay", "0")
    assert result.exit_code == 0, result.output
    # a non-interactive console keeps only Live's last frame: tick 13, quad waiting at the door
    assert "door  tick 13" in result.stdout
    assert "##. . . ##. . Q !!. . . ##" in result.stdout
    assert not re.search(r"^tick 12\s+quad\s+discovered", result.stdout, re.M)
    assert "step limit" in result.stdout


def test_quiet_on_a_terminal_is_the_plain_log(monkeypatch):
    monkeypatch.setattr(runs, "_stdout_is_terminal", lambda: True)
    result = run("simulate", DOOR, "--steps", "12", "-q")
    assert result.exit_code == 0, result.output
    assert re.search(r"^tick 12\s+quad\s+discovered door at 47 from 46$", result.stdout, re.M)
    assert "door  tick" not in result.stdout


def test_every_option_reaches_the_run_options(monkeypatch):
    import teamsynth.runtime.executor as executor

    def refuse(scenario, options, on_tick=None):
        raise TeamsynthError(f"options {options!r}")

    monkeypatch.setattr(executor, "simulate", refuse)
    result = run(
        "simulate",
        DOOR,
        "--cycles",
        "3",
        "--steps",
        "7",
        "--sensing-range",
        "2",
        "--assign",
        "first",
        "--coordination",
        "assignable",
        "--deadlock-ticks",
        "5",
        "--robotics-semantics",
        "--no-recycle",
        "--timeout",
        "9",
    )
    assert result.exit_code == 2, result.output
    for field in (
        "cycles=3",
        "steps=7",
        "sensing_range=2",
        "assign='first'",
        "coordination='assignable'",
        "deadlock_ticks=5",
        "backend='builtin'",
        "Semantics.ROBOTICS",
        "recycle=False",
        "timeout=9.0",
    ):
        assert field in result.stderr, field


# --- simulate: bad input ----------------------------------------------------------------------


def _typo(tmp_path: Path) -> Path:
    path = tmp_path / "typo.yaml"
    path.write_text(DOOR.read_text().replace("patrol: [54, 49]", "patrl: [54, 49]"))
    return path


@pytest.mark.parametrize(
    "args, pattern",
    [
        (lambda d: [d / "absent.yaml"], r"error: .*absent\.yaml: cannot read file: .+"),
        (_typo, r"error: .*typo\.yaml:\d+:\d+: unknown key 'patrl' .*did you mean 'patrol'.*"),
        (lambda d: [DOOR, "--cycles", "0"], r"error: --cycles must be at least 1, got 0"),
        (lambda d: [DOOR, "--deadlock-ticks", "0"], r"error: --deadlock-ticks must be .+"),
        (lambda d: [DOOR, "--sensing-range", "-1"], r"error: --sensing-range must be .+"),
    ],
    ids=["missing file", "scenario typo", "cycles 0", "deadlock ticks 0", "negative range"],
)
def test_bad_input_is_one_error_line_exit_2_and_no_trace(tmp_path, args, pattern):
    made = args(tmp_path)
    argv = made if isinstance(made, list) else [made]
    out = tmp_path / "out"
    result = run("simulate", *argv, "--trace", out / "t.jsonl", "--waypoints", out / "w.csv")
    assert_one_error_line(result, pattern)
    assert not out.exists()


def test_a_backend_that_is_not_there_is_exit_2_and_leaves_no_trace(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", "")
    monkeypatch.delenv("TEAMSYNTH_SLUGS", raising=False)
    trace = tmp_path / "t.jsonl"
    result = run("simulate", DOOR, "--backend", "slugs", "--trace", trace)
    assert_one_error_line(result, r"error: no slugs binary found.+")
    assert list(tmp_path.iterdir()) == []


def test_an_unknown_assignment_rule_is_a_usage_error(tmp_path):
    result = run("simulate", DOOR, "--assign", "closest")
    assert result.exit_code == 2
    assert "'closest' is not one of 'nearest', 'first'" in result.stderr


# --- trace diff -------------------------------------------------------------------------------


def _edit(source: Path, target: Path, change) -> Path:
    lines = [json.loads(line) for line in source.read_text().splitlines()]
    change(lines)
    target.write_text("".join(json.dumps(line) + "\n" for line in lines))
    return target


def test_a_trace_is_the_same_run_as_itself(door):
    _, trace, _ = door
    result = run("trace", "diff", trace, trace)
    assert result.exit_code == 0, result.output
    assert "same run" in result.stdout


def test_traces_that_differ_only_in_timings_are_the_same_run(door, tmp_path):
    _, trace, _ = door

    def slower(lines):
        synthesis = next(
            e for line in lines for e in line.get("events", ()) if e["event"] == "synthesis"
        )
        synthesis["time_s"] += 12.5
        lines[-1]["synthesis_s"] += 12.5
        lines[0]["teamsynth"] = "99.0"

    result = run("trace", "diff", trace, _edit(trace, tmp_path / "slow.jsonl", slower))
    assert result.exit_code == 0, result.output


def test_a_changed_agent_cell_is_a_difference_naming_the_tick_and_field(door, tmp_path):
    _, trace, _ = door

    def moved(lines):
        tick = next(line for line in lines if line.get("tick") == 5)
        tick["agents"]["quad"]["cell"] += 1

    other = _edit(trace, tmp_path / "moved.jsonl", moved)
    result = run("trace", "diff", trace, other)
    assert result.exit_code == 1, result.output
    removed = [line for line in result.stdout.splitlines() if line.startswith("-tick")]
    added = [line for line in result.stdout.splitlines() if line.startswith("+tick")]
    assert len(removed) == len(added) == 1, result.stdout
    assert re.fullmatch(r"-tick 5: quad\.cell = \d+", removed[0])
    assert re.fullmatch(r"\+tick 5: quad\.cell = \d+", added[0])
    assert f"--- {trace}" in result.stdout
    assert not ANSI.search(result.stdout)  # not a terminal: no colour


def test_the_diff_is_coloured_when_colour_is_forced_and_plain_with_no_color(door, tmp_path):
    _, trace, _ = door
    other = _edit(
        trace, tmp_path / "moved.jsonl", lambda lines: lines[1]["agents"]["digit"].update(cell=72)
    )
    assert ANSI.search(run("trace", "diff", trace, other, env=FORCED).stdout)
    plain = run("trace", "diff", trace, other, "--no-color", env=FORCED)
    assert plain.exit_code == 1
    assert "+tick 0: digit.cell = 72" in plain.stdout
    assert not ANSI.search(plain.stdout)


def test_quiet_diff_prints_nothing_but_keeps_the_exit_status(door, tmp_path):
    _, trace, _ = door
    other = _edit(trace, tmp_path / "x.jsonl", lambda lines: lines[-1].update(ticks=0))
    result = run("trace", "diff", trace, other, "-q")
    assert result.exit_code == 1
    assert result.stdout == ""


def test_a_file_that_is_not_a_trace_is_one_error_line_exit_2(door, tmp_path):
    _, trace, _ = door
    bad = tmp_path / "waypoints.csv"
    bad.write_text("tick,agent,cell,x,y\n")
    assert_one_error_line(
        run("trace", "diff", trace, bad), rf"error: {re.escape(str(bad))}:1:\d+: not JSON: .+"
    )
    headless = tmp_path / "headless.jsonl"
    headless.write_text('{"type": "tick", "tick": 0, "agents": {}}\n')
    assert_one_error_line(
        run("trace", "diff", headless, trace),
        r"error: .*headless\.jsonl:1: a trace starts with a header line",
    )
    assert_one_error_line(
        run("trace", "diff", trace, tmp_path / "absent.jsonl"),
        r"error: .*absent\.jsonl: cannot read file: .+",
    )


# --- the live view's frame --------------------------------------------------------------------


def test_a_frame_draws_walls_free_cells_agents_and_a_known_door():
    scenario = load_scenario(DOOR)
    world = World.initial(scenario).discover(47)
    agents = {
        "quad": AgentSnapshot(46, None, "wait at 46", 1),
        "digit": AgentSnapshot(71, "E", "reach one of [47]", 1),
    }
    tick = Tick(
        12,
        agents,
        ({"event": "discovered", "agent": "quad", "cell": 47, "obstacle": "door", "from": 46},),
    )
    console = Console(record=True, width=100, color_system=None)
    console.print(frame(tick, world))
    lines = console.export_text().splitlines()
    assert lines[0] == "door  tick 12"
    grid = lines[1:8]
    assert grid[0] == grid[6] == "##" * 13  # the north and south walls
    assert grid[1] == "##" + ". " * 7 + "##" + ". " * 3 + "##"
    # row 3 (cells 39..51): the wall at 43, quad at 46, the known door at 47
    assert grid[3] == "##. . . ##. . Q !!. . . ##"
    # row 5 (cells 65..77): digit at 71 heading east
    assert grid[5] == "##. . . . . D>. ##. . . ##"
    text = "\n".join(lines)
    assert re.search(r"Q\s+quad\s+46\s+wait at 46\s+1", text)
    assert re.search(r"D\s+digit\s+71\s+E\s+reach one of \[47\]\s+1", text)
    assert "door at 47: known" in text
    assert re.search(r"tick 12\s+quad\s+discovered door at 47 from 46", text)


def test_a_hidden_obstacle_looks_like_a_free_cell_until_discovered():
    scenario = load_scenario(DOOR)
    agents = {"quad": AgentSnapshot(14, None, "", 0), "digit": AgentSnapshot(71, "E", "", 0)}
    console = Console(record=True, width=100, color_system=None)
    console.print(frame(Tick(0, agents), World.initial(scenario)))
    text = console.export_text()
    assert text.splitlines()[4] == "##. . . ##. . . . . . . ##"  # row 3: no door at 47
    assert "obstacles: none known" in text


def test_agents_get_distinct_letters_even_with_one_initial():
    assert agent_letters(["quad", "digit", "drone", "dd"]) == {
        "quad": "Q",
        "digit": "D",
        "drone": "R",
        "dd": "A",
    }


def test_layers_attractor_runs_a_belief_case_study_to_the_same_discovery_and_outcome(tmp_path):
    """The attractor route's strategy (a belief Digit's, stepped on its BDDs): the same
    discoveries and outcome as with SLUGS's layers, the moves its own."""
    trace = tmp_path / "run.jsonl"
    study = ROOT / "scenarios" / "door-belief.yaml"
    result = run("simulate", study, "--layers", "attractor", "--json", "--trace", trace)
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["outcome"] == "completed"
    assert [e.cell for _, e in read_trace(trace).events("discovered")] == [47]
