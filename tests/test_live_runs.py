"""The three case studies run live: `teamsynth run --live` against `teamsynth robot-sim`, two
real processes, on each transport. Each completes with the paper's narrative, and with robots
of equal speeds makes exactly `simulate`'s decisions (its golden trace's events); a run whose
robots differ in speed still completes, the fast one taking more turns."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from support.live import live_run, narrative, untimed
from teamsynth.runtime.trace import read_trace

GOLDEN = Path(__file__).parent / "golden"
TRANSPORTS = ("jsonl", "lcm")
DOOR_YAML = "scenarios/door.yaml"


def golden_events(case: str) -> list[dict]:
    trace = read_trace(f"{GOLDEN}/{case}.jsonl")
    return [e.to_json() for _, e in trace.events()]


@pytest.mark.parametrize("transport", TRANSPORTS)
@pytest.mark.parametrize("case", ["door", "scouting", "chain"])
def test_case_study_live_with_equal_speeds_makes_simulates_decisions(case, transport, tmp_path):
    """Each case study completes live with the paper's story, and with robots of equal
    speeds the very events of `simulate` (its golden trace), in the same order: the tick
    numbers may differ (an agent after the quadcopter waits for its sensing report in a tick
    of its own), not what is decided."""
    run = live_run(f"scenarios/{case}.yaml", transport, tmp_path)
    assert (run.returncode, run.end["outcome"]) == (0, "completed"), run.stderr
    assert narrative(run.events()) == narrative(golden_events(case))
    assert untimed(run.events()) == untimed(golden_events(case))
    assert run.end["rejected"] == 0
    ticks = [line for line in run.trace if line["type"] == "tick"]
    assert all("wall_s" in t for t in ticks)
    assert [t["wall_s"] for t in ticks] == sorted(t["wall_s"] for t in ticks)


def test_robots_of_different_speeds_advance_independently(tmp_path):
    """Digit at a quarter of the quadcopter's speed: the quadcopter takes its turns while
    Digit crosses a cell, and the run completes as the paper tells it."""
    run = live_run(
        "scenarios/door.yaml",
        "jsonl",
        tmp_path,
        sim_args=("--speed", "40", "--speed-of", "digit=10"),
    )
    assert (run.returncode, run.end["outcome"]) == (0, "completed"), run.stderr
    assert narrative(run.events()) == narrative(golden_events("door"))
    gotos = [c for c in run.commands if c["kind"] == "goto"]
    quad, digit = (sum(c["agent"] == a for c in gotos) for a in ("quad", "digit"))
    # the quadcopter is not made to wait for Digit at every step: in the time Digit takes to
    # walk its waypoints, the quadcopter is sent more of its own than in lockstep
    ticks = [line for line in run.trace if line["type"] == "tick"]
    moved_alone = sum(
        1
        for a, b in zip(ticks, ticks[1:], strict=False)
        if a["agents"]["quad"]["cell"] != b["agents"]["quad"]["cell"]
        and a["agents"]["digit"] == b["agents"]["digit"]
    )
    assert moved_alone > 5, (quad, digit)


def test_a_live_trace_replays_plots_and_diffs(tmp_path):
    """The live trace is simulate's: `trace diff` reads it and ignores its wall-clock stamps,
    `plot` draws it and `replay` makes its HTML page."""
    from click.testing import CliRunner

    from teamsynth.cli import main

    run = live_run("scenarios/door.yaml", "jsonl", tmp_path)
    assert run.returncode == 0, run.stderr
    trace = tmp_path / "door-jsonl.jsonl"
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    assert lines[0]["live"]["transport"] == "jsonl"
    later = tmp_path / "later.jsonl"  # the same run, stamped an hour later
    later.write_text(
        "".join(
            json.dumps({**line, "wall_s": line["wall_s"] + 3600} if "wall_s" in line else line)
            + "\n"
            for line in lines
        )
    )
    same = CliRunner().invoke(main, ["trace", "diff", str(trace), str(later)])
    assert same.exit_code == 0 and "are the same run" in same.output, same.output
    moved = [line for line in lines if line["type"] == "tick"][-1]
    moved["agents"]["quad"]["cell"] += 1
    later.write_text("".join(json.dumps(line) + "\n" for line in lines))
    differs = CliRunner().invoke(main, ["trace", "diff", str(trace), str(later)])
    assert differs.exit_code == 1 and "quad.cell" in differs.output
    for command, out in (("plot", tmp_path / "door.png"), ("replay", tmp_path / "door.html")):
        result = CliRunner().invoke(main, [command, str(trace), "-o", str(out)])
        assert result.exit_code == 0, result.output
        assert out.stat().st_size > 0


def test_the_assignable_coordination_runs_live_too(tmp_path):
    """Specs synthesized once, their wait and goal inputs set at run time: the door live
    makes the events of its assignable golden trace."""
    run = live_run(DOOR_YAML, "jsonl", tmp_path, run_args=("--coordination", "assignable"))
    assert (run.returncode, run.end["outcome"]) == (0, "completed"), run.stderr
    assert untimed(run.events()) == untimed(golden_events("door-assignable"))
