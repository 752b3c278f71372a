"""One trace reader and one replay for every picture, page and diff: `plot`, `animate`,
`replay` and `trace diff` accept and refuse the same traces, with the same one line, and
the obstacles they show are the replay's."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth.runtime.events import Discovered, Resolved
from teamsynth.runtime.replay import read_replay, replay
from teamsynth.runtime.trace import TraceError, read_trace
from teamsynth.runtime.world import Status
from teamsynth.view.html import embedded_data, replay_html
from teamsynth.view.palette import LOOKS

DOOR = Path(__file__).resolve().parent / "golden" / "door.jsonl"


def edited(tmp_path: Path, name: str, change) -> Path:
    lines = [json.loads(line) for line in DOOR.read_text().splitlines()]
    lines = change(lines) or lines
    path = tmp_path / name
    path.write_text("".join(json.dumps(line) + "\n" for line in lines))
    return path


def with_a_stranger(lines):
    lines[3]["agents"]["ghost"] = lines[3]["agents"]["quad"]


def without_the_end(lines):
    return lines[:-1]


def with_ticks_out_of_order(lines):
    lines[2], lines[3] = lines[3], lines[2]


def with_a_discovery_where_nothing_is_hidden(lines):
    lines[4]["events"].append(
        {"event": "discovered", "agent": "quad", "cell": 14, "obstacle": "door", "from": 15}
    )


BAD = {
    "unknown agent": (
        with_a_stranger,
        r"tick 2: unknown agent 'ghost'; the world record's agents are: quad, digit",
    ),
    "no end line": (without_the_end, r"the trace has no end line \(the run's outcome\).*"),
    "ticks out of order": (with_ticks_out_of_order, r"tick lines are numbered 0, 1, 2, .*"),
    "event off the obstacles": (
        with_a_discovery_where_nothing_is_hidden,
        r"tick 3: a discovered event at cell 14, where the world record has no hidden .*",
    ),
}
COMMANDS = {
    "plot": ("plot", "{trace}", "-o", "{out}/x.png"),
    "animate": ("animate", "{trace}", "-o", "{out}/x.gif"),
    "replay": ("replay", "{trace}", "-o", "{out}/x.html"),
    "trace diff": ("trace", "diff", str(DOOR), "{trace}"),
}


@pytest.mark.parametrize("case", BAD, ids=str)
@pytest.mark.parametrize("command", COMMANDS, ids=str)
def test_every_reader_refuses_a_trace_the_replay_refuses_with_the_same_one_line(
    tmp_path, case, command
):
    change, message = BAD[case]
    trace = edited(tmp_path, "bad.jsonl", change)
    out = tmp_path / "out"
    out.mkdir()
    args = [a.format(trace=trace, out=out) for a in COMMANDS[command]]
    assert_one_error_line(run(*args), f"error: {re.escape(str(trace))}: {message}")
    assert list(out.iterdir()) == []


def test_the_replay_follows_the_door_from_hidden_to_known_to_open_at_its_events():
    door = read_replay(DOOR)
    ((found_at, found),) = door.trace.events(Discovered)
    ((opened_at, opened),) = door.trace.events(Resolved)
    assert found.cell == opened.cell
    statuses = [door.world_after(t).obstacles[found.cell].status for t in range(door.last + 1)]
    assert statuses == (
        [Status.HIDDEN] * found_at
        + [Status.KNOWN] * (opened_at - found_at)
        + [Status.OPEN] * (door.last + 1 - opened_at)
    )
    assert door.world_after(-1) is door.initial
    assert door.world_after(door.last + 5) is door.worlds[-1]


def test_the_replay_page_shows_each_obstacle_as_the_replay_has_it():
    trace = read_trace(DOOR)
    door = replay(trace, str(DOOR))
    data = embedded_data(replay_html(trace, str(DOOR)))
    for track in data["obstacles"]:
        door_like = track["traversable"] is None
        assert track["looks"] == [
            LOOKS[door_like, w.obstacles[track["cell"]].status] for w in door.worlds
        ]


def test_an_unknown_agent_is_refused_in_memory_too(tmp_path):
    trace = read_trace(edited(tmp_path, "ghost.jsonl", with_a_stranger))
    with pytest.raises(TraceError, match="unknown agent 'ghost'"):
        replay(trace)
