"""The trace of a run as JSON Lines (DESIGN §3), its reader, and the golden-trace diff.

Line 1 is the header: `{"type": "header", "scenario", "teamsynth", "backend", "agents",
"options", "world"}`; `world` is the scenario itself (map, obstacle types, hidden obstacles,
agents), so a trace can be drawn or replayed without its YAML (`scenario_from_header`).
Then one line per tick, tick 0 being the initial configuration:
`{"type": "tick", "tick", "agents": {name: {"cell", "heading", "goal", "stack"}}, "events"}`;
an agent that models teammates through belief also has `"observed": {teammate: cell or
belief region's name}` (what it sees or believes of each from where it stands).
The last line is `{"type": "end", "outcome", "ticks", "message", ...}`.

Every event is `{"event": KIND, ...}`, one of the classes of `teamsynth.runtime.events`, which
the reader checks field by field (a trace with an unknown kind or field is refused, one line
naming the tick line and the field). Fields whose name ends in
`_s` are timings (seconds); they and the header's version are the only fields allowed to
differ between two runs of the same scenario with the same options, and `diff` ignores them.
"""

from __future__ import annotations

import difflib
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar, overload

from teamsynth.errors import Location, TeamsynthError
from teamsynth.io import read_text, write_atomically
from teamsynth.runtime.events import EVENTS, Event, event_from_json
from teamsynth.scenario.model import (
    Agent,
    BeliefRegion,
    CollisionRule,
    Grid,
    Heading,
    HiddenObstacle,
    Motion,
    Objective,
    ObstacleType,
    ResolveAt,
    Scenario,
    Sight,
    TeammateModel,
)

#: the event kinds, in the order summaries count them (the fields: runtime/events.py)
EVENT_KINDS = tuple(EVENTS)


E = TypeVar("E", bound=Event)


class TraceError(TeamsynthError):
    """A trace file that is not a teamsynth trace."""


@dataclass(frozen=True)
class AgentSnapshot:
    cell: int
    #: N/E/S/W for heading motion, None for omni
    heading: str | None
    #: the objective the agent pursues now, e.g. "patrol [54, 49]" or "stay 46"
    goal: str
    #: depth of the objective stack when this snapshot was taken
    stack: int
    #: only for an agent that models teammates through belief: per such teammate, its cell
    #: where the agent sees it from where it stands, else the name of its belief region
    observed: Mapping[str, int | str] | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "cell": self.cell,
            "heading": self.heading,
            "goal": self.goal,
            "stack": self.stack,
        }
        if self.observed is not None:
            out["observed"] = dict(self.observed)
        return out


@dataclass(frozen=True)
class Tick:
    tick: int
    agents: Mapping[str, AgentSnapshot]
    #: the tick's events; JSON records given here are read (and checked) as events
    events: tuple[Event, ...] = ()

    def __post_init__(self) -> None:
        if not all(isinstance(e, Event) for e in self.events):
            typed = tuple(e if isinstance(e, Event) else event_from_json(e) for e in self.events)
            object.__setattr__(self, "events", typed)

    def to_json(self) -> dict[str, Any]:
        return {
            "type": "tick",
            "tick": self.tick,
            "agents": {n: a.to_json() for n, a in self.agents.items()},
            "events": [e.to_json() for e in self.events],
        }


@dataclass(frozen=True)
class Trace:
    header: Mapping[str, Any]
    ticks: tuple[Tick, ...]
    end: Mapping[str, Any] = field(default_factory=dict)

    def lines(self) -> list[dict[str, Any]]:
        return [dict(self.header), *(t.to_json() for t in self.ticks), dict(self.end)]

    def to_jsonl(self) -> str:
        return "".join(json.dumps(line, sort_keys=False) + "\n" for line in self.lines())

    @overload
    def events(self, kind: type[E]) -> list[tuple[int, E]]: ...

    @overload
    def events(self, kind: str | None = None) -> list[tuple[int, Event]]: ...

    def events(self, kind: str | type[Event] | None = None) -> list[tuple[int, Any]]:
        """(tick, event) pairs in order: all, or of one kind (its class or its name)."""
        if isinstance(kind, str):
            if kind not in EVENTS:
                raise ValueError(f"unknown event kind '{kind}'; kinds are: {', '.join(EVENTS)}")
            kind = EVENTS[kind]
        return [
            (t.tick, e) for t in self.ticks for e in t.events if kind is None or isinstance(e, kind)
        ]


def write_trace(path: Path, trace: Trace) -> None:
    """All of the trace or nothing: written beside `path`, then renamed over it."""
    write_atomically(path, trace.to_jsonl())


def read_trace(path: str | Path) -> Trace:
    text = read_text(path, TraceError)
    if Path(path).suffix in (".yaml", ".yml"):
        raise TraceError(
            "this is a scenario, not a trace; make a trace with "
            f"`teamsynth simulate {path} --trace RUN.jsonl`",
            Location(str(path)),
        )
    return parse_trace(text, str(path))


def parse_trace(text: str, source: str = "<trace>") -> Trace:
    lines = []
    for number, raw in enumerate(text.splitlines(), 1):
        if not raw.strip():
            continue
        try:
            line = json.loads(raw)
        except json.JSONDecodeError as e:
            raise TraceError(f"not JSON: {e.msg}", Location(source, number, e.colno)) from None
        if not isinstance(line, dict) or "type" not in line:
            raise TraceError('a trace line is an object with a "type"', Location(source, number))
        lines.append((number, line))
    if not lines or lines[0][1]["type"] != "header":
        raise TraceError("a trace starts with a header line", Location(source, 1))
    ticks = []
    end: dict[str, Any] = {}
    for number, line in lines[1:]:
        kind = line["type"]
        if kind == "tick":
            try:
                agents = {n: AgentSnapshot(**a) for n, a in line["agents"].items()}
                tick = int(line["tick"])
            except (KeyError, TypeError, ValueError, AttributeError) as e:
                raise TraceError(f"malformed tick line ({e})", Location(source, number)) from None
            ticks.append(Tick(tick, agents, _events(line.get("events", []), source, number)))
        elif kind == "end":
            end = line
        else:
            raise TraceError(
                f"unknown line type '{kind}'; types are: header, tick, end",
                Location(source, number),
            )
    return Trace(lines[0][1], tuple(ticks), end)


def _events(records: Any, source: str, number: int) -> tuple[Event, ...]:
    if not isinstance(records, list):
        raise TraceError('a tick line\'s "events" is a list', Location(source, number))
    try:
        return tuple(event_from_json(r) for r in records)
    except TypeError as e:
        raise TraceError(f"a bad event: {e}", Location(source, number)) from None


def _untimed(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _untimed(v) for k, v in value.items() if not k.endswith("_s")}
    if isinstance(value, list):
        return [_untimed(v) for v in value]
    return value


def _flat(line: Mapping[str, Any]) -> list[str]:
    """One record as readable `where: field = value` lines, so a diff names what changed."""
    kind = line.get("type")
    if kind == "tick":
        where = f"tick {line.get('tick')}"
        out = [
            f"{where}: {name}.{key} = {json.dumps(value)}"
            for name, agent in line.get("agents", {}).items()
            for key, value in agent.items()
        ]
        out += [f"{where}: event {json.dumps(e, sort_keys=True)}" for e in line.get("events", [])]
        return out
    return [
        f"{kind}: {key} = {json.dumps(value, sort_keys=True)}"
        for key, value in line.items()
        if key != "type"
    ]


def comparable_lines(trace: Trace) -> list[str]:
    """The trace as lines with timing fields and the version left out."""
    out = []
    for line in trace.lines():
        line = _untimed(line)
        if line.get("type") == "header":
            line.pop("teamsynth", None)
        out += _flat(line)
    return out


def diff(a: Trace, b: Trace, names: Sequence[str] = ("a", "b")) -> list[str]:
    """A unified diff of two traces ignoring timings; empty when they are the same run."""
    return list(
        difflib.unified_diff(
            comparable_lines(a), comparable_lines(b), names[0], names[1], lineterm="", n=2
        )
    )


def summary_counts(events: Iterable[Event]) -> dict[str, int]:
    """How many events of each kind, in EVENT_KINDS order, kinds that occur only."""
    counts = {k: 0 for k in EVENT_KINDS}
    for e in events:
        counts[e.kind] += 1
    return {k: n for k, n in counts.items() if n}


def world_record(scenario: Scenario) -> dict[str, Any]:
    """The scenario as plain JSON data for the trace header."""
    g = scenario.grid
    rows = [
        "".join("#" if g.cell(r, c) in g.walls else "." for c in range(g.cols))
        for r in range(g.rows)
    ]
    record: dict[str, Any] = {
        "grid": {"rows": g.rows, "cols": g.cols, "map": rows, "cell_size": g.cell_size},
        "obstacle_types": {
            t.name: {"action": t.action, "resolve_at": t.resolve_at.value, "cells": list(t.cells)}
            for t in scenario.obstacle_types
        },
        "hidden": [
            {"cell": h.cell, "type": h.type, "traversable": h.traversable} for h in scenario.hidden
        ],
        "agents": [
            {
                "name": a.name,
                "capabilities": sorted(a.capabilities),
                "motion": a.motion.value,
                "start": a.start,
                "heading": a.heading.value if a.heading else None,
                "objective": a.objective.to_json(),
                "others": a.others,
                # per-teammate models only where the scenario gives them (older traces
                # stay as they were)
                **({"teammates": _teammates_record(a)} if a.teammates else {}),
            }
            for a in scenario.agents
        ],
    }
    if scenario.collisions:
        record["collisions"] = [
            {"agents": sorted(r.agents), "collide": r.collide} for r in scenario.collisions
        ]
    return record


def _teammates_record(agent: Agent) -> dict[str, Any]:
    """How `agent` models each teammate it lists: the sight, and for belief the radius and
    the regions (the pictures draw them; the reader checks an `observed` region's name)."""
    out: dict[str, Any] = {}
    for name, model in agent.teammates:
        entry: dict[str, Any] = {"sight": model.sight.value}
        if model.sight is Sight.BELIEF:
            entry["radius"] = model.radius
            entry["regions"] = {r.name: list(r.cells) for r in model.regions}
        out[name] = entry
    return out


def _teammates_from(record: Mapping[str, Any]) -> tuple[tuple[str, TeammateModel], ...]:
    return tuple(
        (
            name,
            TeammateModel(
                Sight(m["sight"]),
                float(m.get("radius", 0.0)),
                tuple(BeliefRegion(r, tuple(cells)) for r, cells in m.get("regions", {}).items()),
            ),
        )
        for name, m in record.items()
    )


def scenario_from_header(header: Mapping[str, Any], source: str = "<trace>") -> Scenario:
    """The scenario a trace was made from, rebuilt from its header's `world` record."""
    try:
        w = header["world"]
        g = w["grid"]
        walls = frozenset(
            r * g["cols"] + c
            for r, line in enumerate(g["map"])
            for c, ch in enumerate(line)
            if ch == "#"
        )
        grid = Grid(g["rows"], g["cols"], walls, float(g["cell_size"]))
        types = tuple(
            ObstacleType(name, t["action"], ResolveAt(t["resolve_at"]), tuple(t["cells"]))
            for name, t in w["obstacle_types"].items()
        )
        hidden = tuple(HiddenObstacle(h["cell"], h["type"], h["traversable"]) for h in w["hidden"])
        agents = tuple(
            Agent(
                a["name"],
                frozenset(a["capabilities"]),
                Motion(a["motion"]),
                a["start"],
                Heading(a["heading"]) if a["heading"] else None,
                Objective.from_json(a["objective"]),
                a.get("others", "ignore"),
                teammates=_teammates_from(a.get("teammates", {})),
            )
            for a in w["agents"]
        )
        collisions = tuple(
            CollisionRule(frozenset(r["agents"]), bool(r["collide"]))
            for r in w.get("collisions", [])
        )
    except (KeyError, TypeError, ValueError) as e:
        raise TraceError(
            f"the header has no usable world record ({type(e).__name__}: {e})",
            Location(source, 1),
        ) from None
    name = str(header.get("scenario", "?"))
    return Scenario(name, grid, types, hidden, agents, source, collisions)
