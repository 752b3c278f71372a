"""The trace's events: one frozen dataclass per kind, its JSON record and its description.

This module is the one place an event's fields are named. The runtime makes events by their
classes (`Discovered(agent, cell, obstacle, from_cell)`), the trace reader through
`event_from_json`; every event checks its fields' types, and the reader their names too, so a
misspelt, missing or mistyped field fails where it is made instead of rendering as "None" in
a log, a picture or a page. A field's JSON name is its
attribute's name except where `json_name` says otherwise (`from`, a Python keyword).

An event also reads as its JSON record (`e["cell"]`, `e.get("targets")`, `e == {...}`), for
scripts that treat a trace as data; asking for a name that no event kind has raises
`KeyError`.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import types
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar


def _from() -> Any:
    """The cell an agent stood on when it sensed or resolved (JSON `from`)."""
    return field(metadata={"json_name": "from"})


def _optional() -> Any:
    """A field that only some events of the kind carry: left out of the record when None."""
    return field(default=None, metadata={"omit_if_none": True})


@dataclass(frozen=True, eq=False)
class Event(Mapping[str, Any]):
    """What every event kind shares: its `kind`, its JSON record, a description in words."""

    kind: ClassVar[str]

    def __post_init__(self) -> None:
        hints = _hints(type(self))
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not _is(value, hints[f.name]):
                raise TypeError(
                    f"{self.kind} event: {_json_name(f)} is {value!r}, "
                    f"not {_type_words(hints[f.name])}"
                )

    @property
    def actor(self) -> str | None:
        """The agent the event happened to, or None for the team's (stack, deadlock)."""
        return getattr(self, "agent", None)

    def describe(self) -> str:
        """The event in words, e.g. 'discovered door at 47 from 46' (without the agent)."""
        raise NotImplementedError

    def to_json(self) -> dict[str, Any]:
        record: dict[str, Any] = {"event": self.kind}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is None and f.metadata.get("omit_if_none"):
                continue
            record[_json_name(f)] = _plain(value)
        return record

    # -- read as the JSON record --------------------------------------------------------------
    def __getitem__(self, key: str) -> Any:
        record = self.to_json()
        if key not in record:
            _check_known(key)
        return record[key]

    def get(self, key: str, default: Any = None) -> Any:
        _check_known(key)
        return self.to_json().get(key, default)

    def __iter__(self) -> Iterator[str]:
        return iter(self.to_json())

    def __len__(self) -> int:
        return len(self.to_json())

    # equal to an event or a record with the same fields (so each event class has eq=False)
    def __eq__(self, other: object) -> bool:
        if isinstance(other, Mapping):
            return self.to_json() == dict(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(json.dumps(self.to_json(), sort_keys=True))


@dataclass(frozen=True, eq=False)
class Synthesis(Event):
    kind = "synthesis"
    agent: str
    objective: str
    verdict: str
    variables: int
    #: None when there is no strategy (unrealizable)
    nodes: int | None
    time_s: float

    def describe(self) -> str:
        n = self.nodes
        nodes = "" if n is None else f", {n} node{'' if n == 1 else 's'}"
        return f"synthesized {self.objective}: {self.verdict}{nodes}, {self.time_s:.2f} s"


@dataclass(frozen=True, eq=False)
class Discovered(Event):
    kind = "discovered"
    agent: str
    cell: int
    #: the obstacle's type
    obstacle: str
    from_cell: int = _from()

    def describe(self) -> str:
        return f"discovered {self.obstacle} at {self.cell} from {self.from_cell}"


@dataclass(frozen=True, eq=False)
class MoveReplaced(Event):
    kind = "move_replaced"
    agent: str
    planned: int
    safe: int
    obstacle: str
    cell: int

    def describe(self) -> str:
        return f"move to {self.planned} replaced by {self.safe} ({self.obstacle} at {self.cell})"


@dataclass(frozen=True, eq=False)
class HelpRequested(Event):
    kind = "help_requested"
    agent: str
    cell: int
    obstacle: str
    action: str

    def describe(self) -> str:
        return f"requests help: {self.action} the {self.obstacle} at {self.cell}"


@dataclass(frozen=True, eq=False)
class HelperAssigned(Event):
    kind = "helper_assigned"
    #: the helper
    agent: str
    cell: int
    obstacle: str
    resolution_states: tuple[int, ...]
    distance: int | None

    def describe(self) -> str:
        return (
            f"assigned to the {self.obstacle} at {self.cell}: resolve from "
            f"{list(self.resolution_states)} (distance {self.distance})"
        )


@dataclass(frozen=True, eq=False)
class _StackChange(Event):
    """A push or a pop of the objective stack: its depth after the change and the
    objectives the team then has."""

    #: what happened to the stack, in the description
    change: ClassVar[str]
    depth: int
    objectives: Mapping[str, str]

    def describe(self) -> str:
        return f"objectives {self.change}, stack depth {self.depth}: {_objectives(self.objectives)}"


@dataclass(frozen=True, eq=False)
class ObjectivesPushed(_StackChange):
    kind = "objectives_pushed"
    change = "pushed"


@dataclass(frozen=True, eq=False)
class ObjectivesPopped(_StackChange):
    kind = "objectives_popped"
    change = "popped"


@dataclass(frozen=True, eq=False)
class Resolved(Event):
    kind = "resolved"
    agent: str
    cell: int
    obstacle: str
    #: opened | traversable | not traversable
    outcome: str
    from_cell: int = _from()

    def describe(self) -> str:
        return f"resolved the {self.obstacle} at {self.cell} from {self.from_cell}: {self.outcome}"


@dataclass(frozen=True, eq=False)
class InputsSet(Event):
    """Assignable mode: what the coordination layer set an agent's inputs to."""

    kind = "inputs_set"
    agent: str
    wait: bool
    #: None: the agent's own objective
    goal: int | None

    def describe(self) -> str:
        goal = "its own objective" if self.goal is None else f"goal {self.goal}"
        return f"inputs set: {'wait' if self.wait else 'go'}, {goal}"


@dataclass(frozen=True, eq=False)
class GoalReached(Event):
    """A patrol's target (`cycles` done so far) or a visit's (`targets` reached, `of` all)."""

    kind = "goal_reached"
    agent: str
    cell: int
    cycles: int | None = _optional()
    targets: int | None = _optional()
    of: int | None = _optional()

    def __post_init__(self) -> None:
        super().__post_init__()
        patrol = self.cycles is not None and self.targets is None and self.of is None
        visit = self.cycles is None and self.targets is not None and self.of is not None
        if not (patrol or visit):
            raise TypeError(
                "goal_reached event: either cycles (a patrol) or targets and of (a visit), "
                f"not cycles={self.cycles!r}, targets={self.targets!r}, of={self.of!r}"
            )

    def describe(self) -> str:
        if self.targets is not None:
            return f"reached {self.cell} (target {self.targets} of {self.of})"
        return f"reached {self.cell} (cycles {self.cycles})"


@dataclass(frozen=True, eq=False)
class OperatorNeeded(Event):
    kind = "operator_needed"
    agent: str
    cell: int
    #: the blocking obstacle's type, None when no obstacle is to blame
    obstacle: str | None
    objective: str
    reason: str
    #: why the blocked objective is unrealizable and no teammate can resolve it, as
    #: `teamsynth explain --json` says it (runtime/explained.py), where there is one
    explanation: Mapping[str, object] | None = _optional()

    def describe(self) -> str:
        return f"operator needed: {self.reason}"


@dataclass(frozen=True, eq=False)
class Deadlock(Event):
    kind = "deadlock"
    #: how many ticks nothing moved or was resolved
    ticks: int
    #: why no agent can move on, where the team's specs show it (agents that cannot pass
    #: each other); none when the run saw nothing move for --deadlock-ticks ticks
    reason: str | None = _optional()

    def describe(self) -> str:
        if self.reason is not None:
            return f"deadlock: {self.reason}"
        return f"deadlock: nothing moved or was resolved for {self.ticks} ticks"


@dataclass(frozen=True, eq=False)
class Livelock(Event):
    """The team came back to a configuration it was in, with no progress since: it would go
    round forever."""

    kind = "livelock"
    #: the tick the team was last in this configuration
    since: int

    def describe(self) -> str:
        return f"livelock: the team is where it was at tick {self.since}, with no progress since"


@dataclass(frozen=True, eq=False)
class GaveWay(Event):
    """Deadlock resolution: an agent in a teammate's way steps towards a pocket off the
    teammate's path, a move its own strategy allows."""

    kind = "gave_way"
    agent: str
    #: the teammate given way to
    to: str
    #: the cell off the teammate's path the agent heads for
    pocket: int
    #: the cell the agent stepped to
    cell: int

    def describe(self) -> str:
        return f"gave way to {self.to}: stepped to {self.cell}, towards {self.pocket}"


@dataclass(frozen=True, eq=False)
class PressedOn(Event):
    """Deadlock resolution: of the agents waiting for each other, the first in the
    scenario's order steps nearer its target, a move its winning set allows."""

    kind = "pressed_on"
    agent: str
    #: the cell the agent stepped to
    cell: int

    def describe(self) -> str:
        return f"went first: stepped to {self.cell}"


@dataclass(frozen=True, eq=False)
class Held(Event):
    """Deadlock resolution's last resort (runtime/deadlock_hold.py): where no move the
    strategies allow parts two agents standing still, the agent is resynthesized to wait
    where it stands, and the teammate to pass it as a blocked cell."""

    kind = "held"
    agent: str
    #: the teammate that passes it
    to: str
    #: where the agent waits
    cell: int

    def describe(self) -> str:
        return f"holds still at {self.cell} for {self.to} to pass"


@dataclass(frozen=True, eq=False)
class Released(Event):
    """The end of a hold: the held agent and the teammate that passed it are resynthesized
    for their own objectives, modelling each other again."""

    kind = "released"
    agent: str
    #: the teammate that passed it
    to: str
    #: where the agent waited
    cell: int
    #: where the teammate stands
    at: int

    def describe(self) -> str:
        return f"released at {self.cell}: {self.to} passed, at {self.at}"


@dataclass(frozen=True, eq=False)
class TickLimit(Event):
    """--max-ticks reached before the run ended by itself."""

    kind = "tick_limit"
    ticks: int

    def describe(self) -> str:
        return f"tick limit: the run did not end within {self.ticks} ticks"


#: every event class by its kind, in the order summaries list them
EVENTS: dict[str, type[Event]] = {
    cls.kind: cls
    for cls in (
        Synthesis,
        Discovered,
        MoveReplaced,
        HelpRequested,
        HelperAssigned,
        ObjectivesPushed,
        ObjectivesPopped,
        Resolved,
        InputsSet,
        GoalReached,
        GaveWay,
        PressedOn,
        Held,
        Released,
        OperatorNeeded,
        Deadlock,
        Livelock,
        TickLimit,
    )
}


def json_fields(cls: type[Event]) -> tuple[str, ...]:
    """The names an event class's records use for its fields, in record order."""
    return tuple(_json_name(f) for f in dataclasses.fields(cls))


def event_from_json(record: Mapping[str, Any]) -> Event:
    """The event a trace record describes; a TypeError naming the kind and the field when
    the kind is unknown or a field unknown, missing or of the wrong type."""
    if not isinstance(record, Mapping) or "event" not in record:
        raise TypeError('an event is an object with an "event" kind')
    kind = str(record["event"])
    cls = EVENTS.get(kind)
    if cls is None:
        raise TypeError(f"unknown event kind '{kind}'; kinds are: {', '.join(EVENTS)}")
    names = {_json_name(f): f for f in dataclasses.fields(cls)}
    fields = {k: v for k, v in record.items() if k != "event"}
    unknown = [k for k in fields if k not in names]
    if unknown:
        raise TypeError(
            f"{kind} event: no field '{unknown[0]}'; its fields are: {', '.join(names)}"
        )
    missing = [n for n, f in names.items() if n not in fields and not _has_default(f)]
    if missing:
        raise TypeError(f"{kind} event: field '{missing[0]}' is missing")
    return cls(**{names[k].name: _immutable(v) for k, v in fields.items()})


# --- field checks ------------------------------------------------------------------------------


def _json_name(f: dataclasses.Field[Any]) -> str:
    return f.metadata.get("json_name", f.name)


def _has_default(f: dataclasses.Field[Any]) -> bool:
    return f.default is not dataclasses.MISSING


@functools.cache
def _hints(cls: type[Event]) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _immutable(value: Any) -> Any:
    """JSON's lists as the tuples the dataclasses hold (so events stay immutable)."""
    return tuple(value) if isinstance(value, list) else value


def _is(value: Any, hint: Any) -> bool:
    """Whether `value` fits the field type `hint` (the few shapes events use)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (types.UnionType, typing.Union):
        return any(_is(value, a) for a in args)
    if hint is type(None):
        return value is None
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if origin is tuple:
        return isinstance(value, tuple) and all(_is(v, args[0]) for v in value)
    if origin is Mapping:
        return isinstance(value, Mapping) and all(
            _is(k, args[0]) and _is(v, args[1]) for k, v in value.items()
        )
    return isinstance(value, hint)


def _type_words(hint: Any) -> str:
    if typing.get_origin(hint) is None and isinstance(hint, type):
        return hint.__name__
    return str(hint).replace("collections.abc.", "").replace("typing.", "")


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return list(value)
    if isinstance(value, Mapping):
        return dict(value)
    return value


def _objectives(objectives: Mapping[str, str]) -> str:
    return "; ".join(f"{agent}: {goal}" for agent, goal in objectives.items())


#: every name an event's record can have, for the mapping view's KeyError
_KNOWN = frozenset({"event", *(n for cls in EVENTS.values() for n in json_fields(cls))})


def _check_known(key: str) -> None:
    if key not in _KNOWN:
        raise KeyError(
            f"no event kind has a field '{key}'; fields are: {', '.join(sorted(_KNOWN))}"
        )
