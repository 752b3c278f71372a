"""The validated scenario, as immutable data. Loading and validation live in `load`.

Cells are indices, row-major: cell = row * cols + col, row 0 is north (as in the paper).
Every field keeps the user's source location so later stages can report errors there.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar

from teamsynth.errors import Location


class Heading(enum.Enum):
    N = "N"
    E = "E"
    S = "S"
    W = "W"


@dataclass(frozen=True)
class Grid:
    rows: int
    cols: int
    #: walls as a frozenset of cell indices
    walls: frozenset[int]
    cell_size: float = 1.0

    def cell(self, row: int, col: int) -> int:
        return row * self.cols + col

    def row_col(self, cell: int) -> tuple[int, int]:
        return divmod(cell, self.cols)

    def inside(self, row: int, col: int) -> bool:
        return 0 <= row < self.rows and 0 <= col < self.cols

    def free(self, cell: int) -> bool:
        return 0 <= cell < self.rows * self.cols and cell not in self.walls

    @property
    def free_cells(self) -> tuple[int, ...]:
        return tuple(c for c in range(self.rows * self.cols) if c not in self.walls)

    def neighbour(self, cell: int, heading: Heading) -> int | None:
        """The free cell one step from `cell` towards `heading`, or None (edge or wall)."""
        row, col = self.row_col(cell)
        dr, dc = _STEP[heading]
        if not self.inside(row + dr, col + dc):
            return None
        n = self.cell(row + dr, col + dc)
        return n if self.free(n) else None

    def neighbours(self, cell: int) -> tuple[int, ...]:
        """Free N/E/S/W neighbours, in that order."""
        if 0 <= cell < self.rows * self.cols:
            return self._neighbours[cell]
        return self._around(cell)

    @cached_property
    def _neighbours(self) -> tuple[tuple[int, ...], ...]:
        """Every cell's free N/E/S/W neighbours, worked out once per grid: compiling a
        belief spec asks for them thousands of times (0.3 s of a 2 s first synthesis)."""
        return tuple(self._around(c) for c in range(self.rows * self.cols))

    def _around(self, cell: int) -> tuple[int, ...]:
        return tuple(n for h in Heading if (n := self.neighbour(cell, h)) is not None)


#: a heading's step as (rows, columns)
_STEP = {Heading.N: (-1, 0), Heading.E: (0, 1), Heading.S: (1, 0), Heading.W: (0, -1)}


class ResolveAt(enum.Enum):
    SELF = "self"  # S_r = {r}
    NEIGHBOURS = "neighbours"  # S_r = free N/E/S/W neighbours of r
    CELLS = "cells"  # an explicit list


@dataclass(frozen=True)
class ObstacleType:
    name: str
    #: the capability that resolves it (push opens a door, sense scouts an uncertain region)
    action: str
    resolve_at: ResolveAt
    #: only for ResolveAt.CELLS
    cells: tuple[int, ...] = ()
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class HiddenObstacle:
    """Present at run time, unknown at synthesis time."""

    cell: int
    type: str
    #: for uncertain regions: whether the region turns out traversable once sensed
    #: (None where the type has no such truth; `random` in YAML is drawn at load time)
    traversable: bool | None = None
    location: Location | None = field(default=None, compare=False)


class Motion(enum.Enum):
    OMNI = "omni"  # stay or move N/E/S/W (the quadcopter)
    HEADING = "heading"  # forward, turn left/right into the side cell, stop; never reverse


@dataclass(frozen=True)
class Objective:
    """What an agent pursues: a scenario's `Patrol`, `Visit` or `Stay`, or the runtime's
    `Wait` (a blocked agent) and `Reach` (a helper heading for resolution states)."""

    #: the name a scenario file and a trace give this kind
    kind: ClassVar[str]
    location: Location | None = field(default=None, compare=False, kw_only=True)

    @property
    def cells(self) -> tuple[int, ...]:
        """The cells the objective names, in its order."""
        raise NotImplementedError

    def describe(self) -> str:
        """The objective in a run's events and messages, e.g. "patrol [28, 58]"."""
        raise NotImplementedError

    def to_json(self) -> dict[str, object]:
        return {"kind": self.kind, "cells": list(self.cells)}

    @staticmethod
    def from_json(record: Mapping[str, Any]) -> Objective:
        """The objective `to_json` wrote (a trace header's); a ValueError saying what is
        wrong with the record."""
        kind, cells = str(record["kind"]), record["cells"]
        if not isinstance(cells, list) or not all(type(c) is int for c in cells):
            raise ValueError(f"an objective's cells are a list of cells, not {cells!r}")
        if kind == "patrol" and len(cells) == 2:
            return Patrol(cells[0], cells[1])
        if kind == "visit":
            return Visit(tuple(cells))
        if kind == "stay" and len(cells) == 1:
            return Stay(cells[0])
        if kind == "wait" and not cells:
            return Wait()
        if kind == "reach":
            return Reach(tuple(cells))
        if kind in OBJECTIVE_KINDS:
            raise ValueError(f"{kind} cannot have the cells {cells}")
        valid = ", ".join(OBJECTIVE_KINDS)
        raise ValueError(f"unknown objective '{kind}'; objectives are: {valid}")


@dataclass(frozen=True)
class Patrol(Objective):
    """Forever alternately: A, then B (the paper's eq. 6)."""

    kind = "patrol"
    a: int
    b: int

    @property
    def cells(self) -> tuple[int, ...]:
        return (self.a, self.b)

    def describe(self) -> str:
        return f"patrol {list(self.cells)}"


@dataclass(frozen=True)
class Visit(Objective):
    """The cells in order, then stay at the last."""

    kind = "visit"
    targets: tuple[int, ...]

    @property
    def cells(self) -> tuple[int, ...]:
        return self.targets

    def describe(self) -> str:
        return f"visit {list(self.targets)}"


@dataclass(frozen=True)
class Stay(Objective):
    """Go to a cell and stay there."""

    kind = "stay"
    cell: int

    @property
    def cells(self) -> tuple[int, ...]:
        return (self.cell,)

    def describe(self) -> str:
        return f"stay at {self.cell}"


@dataclass(frozen=True)
class Wait(Objective):
    """Stay wherever the agent stands when the objective is synthesized (a blocked agent)."""

    kind = "wait"

    @property
    def cells(self) -> tuple[int, ...]:
        return ()

    def describe(self) -> str:
        return "wait"


@dataclass(frozen=True)
class Reach(Objective):
    """Reach one of the cells (a helper heading for an obstacle's resolution states, eq. 8/10)."""

    kind = "reach"
    targets: tuple[int, ...]

    @property
    def cells(self) -> tuple[int, ...]:
        return self.targets

    def describe(self) -> str:
        return f"reach one of {list(self.targets)}"


OBJECTIVE_KINDS = ("patrol", "visit", "stay", "wait", "reach")


class Sight(enum.Enum):
    """How an agent models another agent in its spec."""

    IGNORE = "ignore"  # not at all (the paper's quadcopter flies above Digit)
    OBSERVE = "observe"  # its cell, always seen (`avoid` is the older spelling)
    BELIEF = "belief"  # its cell while in sight, else the belief region it is in


@dataclass(frozen=True)
class BeliefRegion:
    """A named part of a belief partition: "out of sight, somewhere in these cells"."""

    name: str
    cells: tuple[int, ...]


@dataclass(frozen=True)
class TeammateModel:
    """How one agent models one other agent. `radius` (Euclidean, in cells) and `regions`
    are for BELIEF only; no regions means one region of every free cell."""

    sight: Sight
    radius: float = 0.0
    regions: tuple[BeliefRegion, ...] = ()
    location: Location | None = field(default=None, compare=False)

    def partition(self, grid: Grid) -> tuple[BeliefRegion, ...]:
        """The belief regions, the default one spelled out."""
        return self.regions or (BeliefRegion("anywhere", grid.free_cells),)


#: the scalar `others` settings and what each means for every other agent
OTHERS_SETTINGS = {"ignore": Sight.IGNORE, "observe": Sight.OBSERVE, "avoid": Sight.OBSERVE}


@dataclass(frozen=True)
class Agent:
    name: str
    capabilities: frozenset[str]
    motion: Motion
    start: int
    heading: Heading | None
    objective: Objective
    #: the scalar `others` setting for every other agent: "ignore" (default), "observe" or
    #: "avoid" (its older spelling); `teammates` overrides it per agent
    others: str = "ignore"
    location: Location | None = field(default=None, compare=False)
    #: `others` given per agent: (other agent's name, model), in the file's order; an agent
    #: not listed is ignored
    teammates: tuple[tuple[str, TeammateModel], ...] = ()

    def model_of(self, other: str) -> TeammateModel:
        """How this agent models the agent named `other` (the one place that decides)."""
        for name, model in self.teammates:
            if name == other:
                return model
        if self.teammates:
            return TeammateModel(Sight.IGNORE)
        return TeammateModel(OTHERS_SETTINGS[self.others])


#: the capability of agents that fly above the others
FLY = "fly"


@dataclass(frozen=True)
class CollisionRule:
    """A scenario's word on whether two agents can collide, over the capability rule."""

    agents: frozenset[str]
    collide: bool
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Scenario:
    name: str
    grid: Grid
    obstacle_types: tuple[ObstacleType, ...]
    hidden: tuple[HiddenObstacle, ...]
    #: in the scenario's order (the order agents move in a tick)
    agents: tuple[Agent, ...]
    source: str = "<scenario>"
    #: overrides of `collide`'s capability rule, one per pair at most
    collisions: tuple[CollisionRule, ...] = ()

    def collide(self, a: Agent, b: Agent) -> bool:
        """Whether agents `a` and `b` can collide: a flier (capability `fly`) flies above a
        non-flier, so those two cannot; two fliers or two walkers can; a CollisionRule of
        the scenario decides over that."""
        for rule in self.collisions:
            if rule.agents == {a.name, b.name}:
                return rule.collide
        return (FLY in a.capabilities) == (FLY in b.capabilities)

    def agent(self, name: str) -> Agent:
        for a in self.agents:
            if a.name == name:
                return a
        raise KeyError(name)

    def obstacle_type(self, name: str) -> ObstacleType:
        for t in self.obstacle_types:
            if t.name == name:
                return t
        raise KeyError(name)

    def resolution_states(self, obstacle: HiddenObstacle) -> tuple[int, ...]:
        """S_r: the cells from which an agent with the action can resolve `obstacle`."""
        kind = self.obstacle_type(obstacle.type)
        if kind.resolve_at is ResolveAt.SELF:
            return (obstacle.cell,)
        if kind.resolve_at is ResolveAt.NEIGHBOURS:
            return self.grid.neighbours(obstacle.cell)
        return kind.cells
