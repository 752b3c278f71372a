"""The team's world in a live run: the obstacles robots have reported, nothing else (the
scenario's hidden list is the actual world, the robots' to find)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from teamsynth.runtime.world import Obstacle, World
from teamsynth.scenario.model import Agent, HiddenObstacle


@dataclass(frozen=True)
class LiveWorld(World):
    """The team's world in a live run: the obstacles robots reported, nothing else.
    `awaiting` are reported obstacles whose truth (traversable or not) only an action will
    tell: the blocks may not resolve them before a robot's report of that action."""

    awaiting: frozenset[int] = frozenset()

    def resolvable_from(self, agent: Agent, cell: int) -> list[Obstacle]:
        return [o for o in super().resolvable_from(agent, cell) if o.cell not in self.awaiting]

    def to_act_on(self, agent: Agent, cell: int) -> list[Obstacle]:
        """Obstacles `agent` at `cell` could resolve but whose outcome must be found out."""
        return [o for o in super().resolvable_from(agent, cell) if o.cell in self.awaiting]

    def reported(self, cell: int, type_: str, status: str) -> LiveWorld:
        """The world with an obstacle a robot sensed: its first report counts, and a later
        one that tells the truth the first did not."""
        if cell in self.obstacles:
            told = status in ("traversable", "not traversable")
            return self.told(cell, status) if told else self
        truth = {"traversable": True, "not traversable": False}.get(status)
        obstacles = {**self.obstacles, cell: Obstacle(HiddenObstacle(cell, type_, truth))}
        awaiting = self.awaiting | ({cell} if status == "unknown" else set())
        return dataclasses.replace(self, obstacles=obstacles, awaiting=awaiting)

    def told(self, cell: int, outcome: str) -> LiveWorld:
        """The world once an action on `cell` reported its outcome."""
        if cell not in self.awaiting:
            return self
        o = self.obstacles[cell]
        hidden = dataclasses.replace(o.hidden, traversable=outcome == "traversable")
        obstacles = {**self.obstacles, cell: dataclasses.replace(o, hidden=hidden)}
        return dataclasses.replace(self, obstacles=obstacles, awaiting=self.awaiting - {cell})
