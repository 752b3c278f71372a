"""The live message schema, version 1: observations a robot sends, commands it receives.

One schema, two encodings: a JSON object per line (`to_json`/`observation_from_json`), and the
LCM types of lcmtypes/*.lcm (`to_lcm`/`observation_from_lcm`), whose Python classes lcm-gen
generated into `teamsynth.live.teamsynth_lcm`. The README's "Connecting a robot" documents the
fields; both encodings carry the same ones.

Observations (robot -> service): `position` (a cell, or x/y in metres), `arrived` (at the
cell of its last waypoint), `sensed` (an obstacle's cell, type and status), `done` (an action
performed, with its outcome). Commands (service -> robot): `goto` (a waypoint: cell, x/y of the
cell's centre, heading for a heading robot), `act` (an action on an obstacle's cell), `hold`
(stop where you are), `end` (the run is over; agent "*").
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from struct import error as struct_error
from typing import Any

from teamsynth.errors import TeamsynthError
from teamsynth.live.teamsynth_lcm import command_t, observation_t

VERSION = 1

OBSERVATIONS = ("position", "arrived", "sensed", "done")
COMMANDS = ("goto", "act", "hold", "end")
#: what a robot may say of an obstacle it senses
STATUSES = ("closed", "unknown", "traversable", "not traversable")
#: what an action done may report
OUTCOMES = ("opened", "traversable", "not traversable")


class MessageError(TeamsynthError):
    """A message that does not follow the schema: counted and logged, never fatal."""


@dataclass(frozen=True)
class Observation:
    kind: str
    agent: str
    #: seconds on the sender's clock
    stamp: float
    cell: int | None = None
    x: float | None = None
    y: float | None = None
    obstacle: str = ""
    status: str = ""
    action: str = ""
    outcome: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"v": VERSION, "kind": self.kind, "agent": self.agent}
        out["stamp"] = self.stamp
        if self.cell is not None:
            out["cell"] = self.cell
        if self.x is not None and self.y is not None:
            out["x"], out["y"] = self.x, self.y
        for key in ("obstacle", "status", "action", "outcome"):
            if getattr(self, key):
                out[key] = getattr(self, key)
        return out


@dataclass(frozen=True)
class Command:
    kind: str
    agent: str
    stamp: float
    seq: int
    cell: int | None = None
    x: float | None = None
    y: float | None = None
    heading: str = ""
    action: str = ""
    outcome: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"v": VERSION, "kind": self.kind, "agent": self.agent}
        out["stamp"], out["seq"] = self.stamp, self.seq
        if self.cell is not None:
            out["cell"] = self.cell
        if self.x is not None and self.y is not None:
            out["x"], out["y"] = self.x, self.y
        for key in ("heading", "action", "outcome"):
            if getattr(self, key):
                out[key] = getattr(self, key)
        return out


# ---- JSON lines -----------------------------------------------------------------------
def encode_json(message: Observation | Command) -> bytes:
    return json.dumps(message.to_json(), separators=(",", ":")).encode() + b"\n"


def _record(line: bytes | str) -> dict[str, Any]:
    try:
        record = json.loads(line)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise MessageError(f"not JSON: {e}") from None
    if not isinstance(record, dict):
        raise MessageError("a message is a JSON object")
    if record.get("v") != VERSION:
        raise MessageError(f"unknown schema version {record.get('v')!r}; this is version {VERSION}")
    return record


def _field(record: dict[str, Any], key: str, kind: type | tuple[type, ...], default: Any = None):
    """`record[key]` if it is of `kind` (a bool is no number), `default` when absent or null."""
    value = record.get(key)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, kind):
        raise MessageError(f"'{key}' must be {_name(kind)}, not {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise MessageError(f"'{key}' must be a finite number")
    return value


def _name(kind: type | tuple[type, ...]) -> str:
    names = {int: "an integer", float: "a number", str: "a string"}
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(
        names.get(k, k.__name__) for k in kinds if k is not int or float not in kinds
    )


def observation_from_json(line: bytes | str) -> Observation:
    r = _record(line)
    x, y = _field(r, "x", (int, float)), _field(r, "y", (int, float))
    return checked_observation(
        Observation(
            _field(r, "kind", str, ""),
            _field(r, "agent", str, ""),
            float(_field(r, "stamp", (int, float), math.nan)),
            _field(r, "cell", int),
            None if x is None else float(x),
            None if y is None else float(y),
            _field(r, "obstacle", str, ""),
            _field(r, "status", str, ""),
            _field(r, "action", str, ""),
            _field(r, "outcome", str, ""),
        )
    )


def command_from_json(line: bytes | str) -> Command:
    r = _record(line)
    x, y = _field(r, "x", (int, float)), _field(r, "y", (int, float))
    command = Command(
        _field(r, "kind", str, ""),
        _field(r, "agent", str, ""),
        float(_field(r, "stamp", (int, float), 0.0)),
        _field(r, "seq", int, 0),
        _field(r, "cell", int),
        None if x is None else float(x),
        None if y is None else float(y),
        _field(r, "heading", str, ""),
        _field(r, "action", str, ""),
        _field(r, "outcome", str, ""),
    )
    if command.kind not in COMMANDS:
        raise MessageError(f"unknown command '{command.kind}'; commands are: {', '.join(COMMANDS)}")
    return command


def checked_observation(o: Observation) -> Observation:
    """`o` if it has what its kind needs, else a MessageError saying what is missing."""
    if o.kind not in OBSERVATIONS:
        raise MessageError(
            f"unknown observation '{o.kind}'; observations are: {', '.join(OBSERVATIONS)}"
        )
    if not o.agent:
        raise MessageError(f"a {o.kind} observation names its agent")
    if not math.isfinite(o.stamp):
        raise MessageError(f"a {o.kind} observation has a finite 'stamp' (seconds)")
    if o.kind == "position" and o.cell is None and (o.x is None or o.y is None):
        raise MessageError("a position has a 'cell' or both 'x' and 'y' (metres)")
    if o.kind in ("arrived", "sensed", "done") and o.cell is None:
        raise MessageError(f"an '{o.kind}' observation has a 'cell'")
    if o.kind == "sensed" and (not o.obstacle or o.status not in STATUSES):
        raise MessageError(
            "a sensed obstacle has an 'obstacle' type and a 'status', one of: "
            + ", ".join(STATUSES)
        )
    if o.kind == "done" and (not o.action or o.outcome not in OUTCOMES):
        raise MessageError(
            f"an action done has its 'action' and an 'outcome', one of: {', '.join(OUTCOMES)}"
        )
    return o


# ---- LCM ------------------------------------------------------------------------------
def observation_to_lcm(o: Observation) -> bytes:
    m = observation_t()
    m.version, m.stamp, m.agent, m.kind = VERSION, o.stamp, o.agent, o.kind
    m.cell = -1 if o.cell is None else o.cell
    m.x, m.y = (math.nan, math.nan) if o.x is None or o.y is None else (o.x, o.y)
    m.obstacle, m.status, m.action, m.outcome = o.obstacle, o.status, o.action, o.outcome
    return m.encode()


def observation_from_lcm(data: bytes) -> Observation:
    try:
        m = observation_t.decode(data)
    except (ValueError, struct_error, UnicodeDecodeError) as e:
        raise MessageError(f"not an observation_t: {e}") from None
    if m.version != VERSION:
        raise MessageError(f"unknown schema version {m.version}; this is version {VERSION}")
    metric = math.isfinite(m.x) and math.isfinite(m.y)
    return checked_observation(
        Observation(
            m.kind,
            m.agent,
            m.stamp,
            None if m.cell < 0 else m.cell,
            m.x if metric else None,
            m.y if metric else None,
            m.obstacle,
            m.status,
            m.action,
            m.outcome,
        )
    )


def command_to_lcm(c: Command) -> bytes:
    m = command_t()
    m.version, m.stamp, m.seq, m.agent, m.kind = VERSION, c.stamp, c.seq, c.agent, c.kind
    m.cell = -1 if c.cell is None else c.cell
    m.x, m.y = (math.nan, math.nan) if c.x is None or c.y is None else (c.x, c.y)
    m.heading, m.action, m.outcome = c.heading, c.action, c.outcome
    return m.encode()


def command_from_lcm(data: bytes) -> Command:
    try:
        m = command_t.decode(data)
    except (ValueError, struct_error, UnicodeDecodeError) as e:
        raise MessageError(f"not a command_t: {e}") from None
    if m.version != VERSION:
        raise MessageError(f"unknown schema version {m.version}; this is version {VERSION}")
    metric = math.isfinite(m.x) and math.isfinite(m.y)
    return Command(
        m.kind,
        m.agent,
        m.stamp,
        m.seq,
        None if m.cell < 0 else m.cell,
        m.x if metric else None,
        m.y if metric else None,
        m.heading,
        m.action,
        m.outcome,
    )
