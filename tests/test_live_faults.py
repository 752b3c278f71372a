"""Live mode's faults: none crashes the service. A malformed or unknown message is counted and
logged; a robot that stops reporting is held and, after --robot-timeout, the run ends with an
operator needed naming it; messages are applied in the order of their stamps; Ctrl-C stops
every robot (hold commands go out) and writes the trace."""

from __future__ import annotations

import json
from pathlib import Path

from support.live import FAST, live_run, narrative
from teamsynth.live.connect import End
from teamsynth.live.messages import Observation, encode_json, observation_from_json
from teamsynth.live.service import LiveOptions, LiveService
from teamsynth.runtime.trace import parse_trace, read_trace
from teamsynth.scenario.load import load_scenario

ROOT = Path(__file__).resolve().parents[1]
DOOR = "scenarios/door.yaml"


def door_narrative() -> list[tuple]:
    return narrative(
        [e.to_json() for _, e in read_trace(ROOT / "tests/golden/door.jsonl").events()]
    )


def test_malformed_and_unknown_messages_are_counted_and_logged_not_fatal(tmp_path):
    garbage = (
        b"this is not JSON\n",
        b'{"v": 1, "kind": "teleport", "agent": "quad", "stamp": 1}\n',
        b'{"v": 1, "kind": "position", "agent": "qaud", "stamp": 1, "cell": 14}\n',
        b'{"v": 2, "kind": "position", "agent": "quad", "stamp": 1, "cell": 14}\n',
        b'{"v": 1, "kind": "position", "agent": "quad", "stamp": 1, "cell": 9999}\n',
        b'{"v": 1, "kind": "sensed", "agent": "quad", "stamp": 1, "cell": 3, "obstacle": "lava",'
        b' "status": "closed"}\n',
    )
    run = live_run(DOOR, "jsonl", tmp_path, garbage=garbage)
    assert (run.returncode, run.end["outcome"]) == (0, "completed"), run.stderr
    assert run.end["rejected"] == len(garbage)
    assert "unknown agent 'qaud'; agents are: quad, digit" in run.stderr
    assert "unknown observation 'teleport'" in run.stderr
    assert "unknown type 'lava'" in run.stderr
    assert narrative(run.events()) == door_narrative()


def test_a_robot_that_stops_reporting_is_held_and_an_operator_is_needed(tmp_path):
    run = live_run(
        DOOR,
        "jsonl",
        tmp_path,
        run_args=("--robot-timeout", "0.5"),
        sim_args=(*FAST, "--silent", "digit=0.6"),
    )
    assert (run.returncode, run.end["outcome"]) == (1, "operator needed"), run.stderr
    last = run.events()[-1]
    assert (last["event"], last["agent"]) == ("operator_needed", "digit")
    assert "robot digit has not reported for 0.5 s" in last["reason"]
    tail = [(c["kind"], c["agent"]) for c in run.commands[-3:]]
    assert tail == [("hold", "quad"), ("hold", "digit"), ("end", "*")]
    # held at half the timeout, before the run ended: nothing but that hold went to it since
    to_digit = [c["kind"] for c in run.commands[:-3] if c["agent"] == "digit"]
    assert to_digit[-1] == "hold"
    assert "robot digit silent for" in run.stderr and ": held" in run.stderr


def test_messages_are_applied_in_the_order_of_their_stamps():
    """Two reports received newest first are applied oldest first, and an older position
    does not override a newer one."""

    class Inbox:
        closed = False

        def __init__(self, batches):
            self.batches = list(batches)

        def receive(self, timeout):
            return self.batches.pop(0) if self.batches else []

        def send(self, data):
            pass

        def close(self):
            pass

    later = Observation("position", "quad", 2.0, 15)
    earlier = Observation("position", "quad", 1.0, 28)
    inbox = Inbox([[(0.0, encode_json(later)), (0.0, encode_json(earlier))]])
    service = LiveService(
        load_scenario(ROOT / DOOR),
        End(inbox, encode_json, observation_from_json),
        live=LiveOptions(reorder_window=0.0),
    )
    applied = []
    observe = service.observe
    service.observe = lambda o, received: (applied.append(o.stamp), observe(o, received))
    service.pump(0.0)
    assert applied == [1.0, 2.0]
    assert service.robots["quad"].cell == 15


def test_delayed_messages_out_of_order_still_make_the_run(tmp_path):
    """Every message of the robots held back up to 20 ms: they arrive out of order, the
    service orders them by stamp within its reorder window and the door run completes."""
    run = live_run(
        DOOR,
        "jsonl",
        tmp_path,
        run_args=("--reorder-window", "0.03"),
        sim_args=(*FAST, "--delay", "0.02", "--drop", "0.05", "--noise", "0.1"),
    )
    assert (run.returncode, run.end["outcome"]) == (0, "completed"), run.stderr
    assert narrative(run.events()) == door_narrative()


def test_ctrl_c_holds_every_robot_and_writes_the_trace(tmp_path):
    run = live_run(DOOR, "jsonl", tmp_path, sim_args=("--speed", "3"), interrupt_after=1.5)
    assert run.returncode == 130, run.stderr
    assert run.end["outcome"] == "interrupted"
    tail = [(c["kind"], c["agent"]) for c in run.commands[-3:]]
    assert tail == [("hold", "quad"), ("hold", "digit"), ("end", "*")]
    trace = parse_trace((tmp_path / "door-jsonl.jsonl").read_text())
    assert trace.ticks and trace.end["outcome"] == "interrupted"
    assert json.loads((tmp_path / "door-jsonl.jsonl").read_text().splitlines()[1])["wall_s"] > 0
