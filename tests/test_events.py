"""The trace's event vocabulary: each kind a class whose fields are checked where an event is
made or read, its JSON record as the trace has it, its own description, and the README's
event table naming the same kinds and fields."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from teamsynth.runtime.events import (
    EVENTS,
    Deadlock,
    Discovered,
    GoalReached,
    HelperAssigned,
    InputsSet,
    Livelock,
    MoveReplaced,
    ObjectivesPushed,
    Resolved,
    Synthesis,
    TickLimit,
    event_from_json,
    json_fields,
)
from teamsynth.runtime.trace import TraceError, parse_trace

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = sorted((ROOT / "tests" / "golden").glob("*.jsonl"))


def golden_records() -> list[dict]:
    return [
        e
        for path in GOLDEN
        for line in path.read_text().splitlines()
        for e in json.loads(line).get("events", [])
    ]


def test_every_golden_event_reads_as_its_class_and_writes_back_the_same_record():
    records = golden_records()
    assert {r["event"] for r in records} >= {"discovered", "resolved", "helper_assigned"}
    for record in records:
        e = event_from_json(record)
        assert type(e) is EVENTS[record["event"]]
        # same keys in the same order: the trace file's bytes do not change
        assert list(e.to_json().items()) == list(record.items())


def test_a_record_with_a_misspelt_field_fails_at_once_naming_it():
    with pytest.raises(
        TypeError,
        match=r"discovered event: no field 'cel'; its fields are: "
        r"agent, cell, obstacle, from",
    ):
        event_from_json(
            {"event": "discovered", "agent": "quad", "cel": 47, "obstacle": "door", "from": 46}
        )


def test_a_record_without_a_field_fails_naming_the_missing_one():
    with pytest.raises(TypeError, match="resolved event: field 'outcome' is missing"):
        event_from_json(
            {"event": "resolved", "agent": "digit", "cell": 47, "obstacle": "door", "from": 47}
        )


def test_a_field_of_the_wrong_type_fails_instead_of_rendering_as_none():
    with pytest.raises(TypeError, match="move_replaced event: cell is None, not int"):
        MoveReplaced("quad", 47, 46, "door", None)
    with pytest.raises(TypeError, match="inputs_set event: wait is 1"):
        event_from_json({"event": "inputs_set", "agent": "quad", "wait": 1, "goal": None})


def test_an_unknown_kind_lists_the_kinds_there_are():
    with pytest.raises(
        TypeError,
        match=r"unknown event kind 'discoverd'; kinds are: "
        r"synthesis, discovered, ",
    ):
        event_from_json({"event": "discoverd", "agent": "quad"})


def test_goal_reached_is_either_a_patrols_cycles_or_a_visits_targets():
    patrol = GoalReached("quad", 54, cycles=1)
    visit = GoalReached("scout", 12, targets=2, of=3)
    assert patrol.to_json() == {"event": "goal_reached", "agent": "quad", "cell": 54, "cycles": 1}
    assert visit.to_json() == {
        "event": "goal_reached",
        "agent": "scout",
        "cell": 12,
        "targets": 2,
        "of": 3,
    }
    with pytest.raises(TypeError, match="either cycles"):
        GoalReached("quad", 54, cycles=1, targets=2, of=3)
    with pytest.raises(TypeError, match="either cycles"):
        GoalReached("quad", 54)


def test_each_event_describes_itself_in_the_logs_words():
    cases = [
        (Discovered("quad", 47, "door", 46), "discovered door at 47 from 46"),
        (Resolved("digit", 47, "door", "opened", 47), "resolved the door at 47 from 47: opened"),
        (
            HelperAssigned("digit", 47, "door", (47,), 7),
            "assigned to the door at 47: resolve from [47] (distance 7)",
        ),
        (
            ObjectivesPushed(1, {"quad": "wait", "digit": "x"}),
            "objectives pushed, stack depth 1: quad: wait; digit: x",
        ),
        (InputsSet("quad", False, None), "inputs set: go, its own objective"),
        (GoalReached("scout", 12, targets=2, of=3), "reached 12 (target 2 of 3)"),
        (Deadlock(20), "deadlock: nothing moved or was resolved for 20 ticks"),
        (
            Livelock(4),
            "livelock: the team is where it was at tick 4, with no progress since",
        ),
        (TickLimit(6), "tick limit: the run did not end within 6 ticks"),
        (
            Synthesis("quad", "wait", "realizable", 6, 1, 0.25),
            "synthesized wait: realizable, 1 node, 0.25 s",
        ),
    ]
    for e, words in cases:
        assert e.describe() == words
    assert cases[0][0].actor == "quad"
    assert cases[3][0].actor is None  # the team's event


def test_every_kind_describes_itself():
    # one instance per kind: from the golden traces, and by hand for the ends they lack
    seen = {r["event"]: r for r in golden_records()}
    seen["operator_needed"] = {
        "event": "operator_needed",
        "agent": "quad",
        "cell": 3,
        "obstacle": None,
        "objective": "patrol [1, 2]",
        "reason": "no agent can push the door at 4",
    }
    seen["deadlock"] = {"event": "deadlock", "ticks": 20}
    seen["livelock"] = {"event": "livelock", "since": 0}
    seen["tick_limit"] = {"event": "tick_limit", "ticks": 10_000}
    assert set(seen) == set(EVENTS)
    for record in seen.values():
        words = event_from_json(record).describe()
        assert words and "None" not in words, words


def test_an_event_reads_as_its_record_and_a_name_no_event_has_is_a_key_error():
    e = Discovered("quad", 47, "door", 46)
    assert e["from"] == 46 and e["event"] == "discovered" and dict(e) == e.to_json()
    assert e == {"event": "discovered", "agent": "quad", "cell": 47, "obstacle": "door", "from": 46}
    assert (
        e != Discovered("quad", 47, "door", 45)
        and len({e, Discovered("quad", 47, "door", 46)}) == 1
    )
    assert e.get("targets") is None  # a field other kinds have
    with pytest.raises(KeyError, match="no event kind has a field 'cel'"):
        e.get("cel")
    with pytest.raises(KeyError):
        e["targets"]


def test_a_trace_with_a_misspelt_event_field_is_refused_naming_the_line():
    lines = (ROOT / "tests" / "golden" / "door.jsonl").read_text().splitlines()
    number, line = next((n, json.loads(t)) for n, t in enumerate(lines, 1) if '"discovered"' in t)
    found = next(e for e in line["events"] if e["event"] == "discovered")
    found["cel"] = found.pop("cell")
    lines[number - 1] = json.dumps(line)
    with pytest.raises(TraceError, match="discovered event: no field 'cel'") as error:
        parse_trace("\n".join(lines), "door.jsonl")
    assert error.value.location.line == number


# --- the README's table ------------------------------------------------------------------------


def readme_event_table() -> dict[str, set[str]]:
    """{kind: fields} from the README's trace-format table (its comments in parentheses and
    braces left out; `;` and `or` separate fields like commas)."""
    readme = (ROOT / "README.md").read_text()
    table = readme[readme.index("| kind | fields |") :].split("\n\n")[0]
    out = {}
    for row in table.splitlines()[2:]:
        kinds, fields = (cell.strip() for cell in row.strip().strip("|").split("|"))
        plain = re.sub(r"\([^)]*\)|\{[^}]*\}", "", fields)
        names = {n.strip() for n in re.split(r",|;|\bor\b", plain) if n.strip()}
        for kind in re.findall(r"`(\w+)`", kinds):
            out[kind] = names
    return out


def test_the_readme_event_table_has_every_kind_with_its_fields():
    assert readme_event_table() == {kind: set(json_fields(cls)) for kind, cls in EVENTS.items()}
