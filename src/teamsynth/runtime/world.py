"""The actual environment of a run: the hidden obstacles and what has become of them.

An obstacle is HIDDEN until an agent discovers it, then KNOWN (to the whole team) until an
agent with its action resolves it: a door (no `traversable` truth) OPENs; an uncertain region
becomes OPEN when it is traversable and a WALL, known to everyone, when it is not. Whether an
agent may occupy a cell follows the paper's eq. 3: an unresolved obstacle blocks exactly the
agents that lack its action, and a wall blocks everyone.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from teamsynth.graphs import distances
from teamsynth.scenario.model import Agent, HiddenObstacle, Scenario
from teamsynth.scenario.motion import State, motion_graph


class Status(enum.Enum):
    HIDDEN = "hidden"
    KNOWN = "known"
    OPEN = "open"
    WALL = "wall"


@dataclass(frozen=True)
class Obstacle:
    hidden: HiddenObstacle
    status: Status = Status.HIDDEN

    @property
    def cell(self) -> int:
        return self.hidden.cell

    @property
    def type(self) -> str:
        return self.hidden.type

    @property
    def unresolved(self) -> bool:
        return self.status in (Status.HIDDEN, Status.KNOWN)


@dataclass(frozen=True)
class World:
    scenario: Scenario
    obstacles: Mapping[int, Obstacle]

    @classmethod
    def initial(cls, scenario: Scenario) -> World:
        return cls(scenario, {h.cell: Obstacle(h) for h in scenario.hidden})

    def action(self, obstacle: Obstacle) -> str:
        return self.scenario.obstacle_type(obstacle.type).action

    def can_resolve(self, agent: Agent, obstacle: Obstacle) -> bool:
        return obstacle.unresolved and self.action(obstacle) in agent.capabilities

    def blocks(self, agent: Agent, cell: int) -> Obstacle | None:
        """The obstacle that keeps `agent` out of `cell` in the actual world, if any."""
        o = self.obstacles.get(cell)
        if o is None or o.status is Status.OPEN:
            return None
        if o.status is Status.WALL or self.action(o) not in agent.capabilities:
            return o
        return None

    def known_blocks(self, agent: Agent, cell: int) -> bool:
        """What the team knows: a discovered obstacle or a wall keeps `agent` out of `cell`."""
        o = self.blocks(agent, cell)
        return o is not None and o.status is not Status.HIDDEN

    def avoided(self, agent: Agent) -> tuple[int, ...]:
        """The cells `agent` must keep out of by what the team knows (eq. 1 and eq. 3)."""
        return tuple(c for c in sorted(self.obstacles) if self.known_blocks(agent, c))

    def cell_distances(self, agent: Agent, start: State) -> dict[int, int]:
        """Fewest moves from `start` into every cell the agent can reach under its motion
        model, keeping out of the cells it knows it cannot occupy."""
        g = motion_graph(self.scenario.grid, agent.motion)
        blocked = [c for c in self.obstacles if self.known_blocks(agent, c)]
        sources = np.zeros(g.size, dtype=bool)
        sources[g.index(start)] = True
        level = distances(g.ptr, g.succ, sources, allowed=~np.isin(g.cell, blocked))
        reached = level >= 0
        nearest = np.full(len(g.free_index), np.iinfo(np.int64).max)
        np.minimum.at(nearest, g.cell[reached], level[reached])  # the nearest pose per cell
        cells = np.unique(g.cell[reached])
        return dict(zip(cells.tolist(), nearest[cells].tolist(), strict=True))

    def known(self) -> tuple[int | HiddenObstacle, ...]:
        """The obstacles the spec compiler is told about: walls as cells (eq. 1), unresolved
        discovered obstacles typed (eq. 3 decides per agent whether they are avoided)."""
        out: list[int | HiddenObstacle] = []
        for cell in sorted(self.obstacles):
            o = self.obstacles[cell]
            if o.status is Status.WALL:
                out.append(cell)
            elif o.status is Status.KNOWN:
                out.append(o.hidden)
        return tuple(out)

    def with_status(self, cell: int, status: Status) -> World:
        obstacles = dict(self.obstacles)
        obstacles[cell] = dataclasses.replace(obstacles[cell], status=status)
        return dataclasses.replace(self, obstacles=obstacles)

    def discover(self, cell: int) -> World:
        return self.with_status(cell, Status.KNOWN)

    def resolve(self, cell: int) -> tuple[World, str]:
        """The world after the obstacle at `cell` is resolved, and the outcome's name."""
        truth = self.obstacles[cell].hidden.traversable
        if truth is None:
            return self.with_status(cell, Status.OPEN), "opened"
        if truth:
            return self.with_status(cell, Status.OPEN), "traversable"
        return self.with_status(cell, Status.WALL), "not traversable"

    def resolvable_from(self, agent: Agent, cell: int) -> list[Obstacle]:
        """Known obstacles `agent` can resolve standing at `cell`, by cell."""
        return [
            o
            for c, o in sorted(self.obstacles.items())
            if o.status is Status.KNOWN
            and self.can_resolve(agent, o)
            and cell in self.scenario.resolution_states(o.hidden)
        ]
