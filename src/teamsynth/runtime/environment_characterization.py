"""Environment characterization: notice, before a move happens, that it would violate what
the team now knows (the augmented specification, the paper's eq. 3).

An agent discovers a hidden obstacle when it is about to enter the obstacle's cell, or,
with a sensing range N > 0, when the obstacle is within N steps (Manhattan distance) of the
cell it stands in. A planned move violates when its cell holds a discovered obstacle the agent
cannot occupy: one whose action it lacks, or a wall. A discovery can also violate an agent's
objective without blocking its next move: the objective is then unrealizable with what is
known, and `blocking` finds the obstacle that, once resolved, would make it realizable again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Agent


@dataclass(frozen=True)
class Characterization:
    """What an agent about to move learns: the obstacles it discovers (by cell), the world
    that knows them, and the known obstacle its planned move violates (None: the move is
    safe)."""

    discovered: tuple[Obstacle, ...]
    world: World
    violation: Obstacle | None


def environment_characterization(
    world: World, agent: Agent, here: int, planned: int, sensing_range: int
) -> Characterization:
    """Discover what `agent` at `here`, about to enter `planned`, can see, and check the move
    against what the team then knows."""
    found = tuple(discoveries(world, here, planned, sensing_range))
    for o in found:
        world = world.discover(o.cell)
    return Characterization(found, world, violation(world, agent, planned))


def discoveries(world: World, here: int, planned: int, sensing_range: int = 0) -> list[Obstacle]:
    """Hidden obstacles the agent at `here`, about to enter `planned`, discovers (by cell)."""
    grid = world.scenario.grid
    r0, c0 = grid.row_col(here)
    out = []
    for cell, o in sorted(world.obstacles.items()):
        if o.status is not Status.HIDDEN:
            continue
        r, c = grid.row_col(cell)
        if cell == planned or abs(r - r0) + abs(c - c0) <= sensing_range:
            out.append(o)
    return out


def violation(world: World, agent: Agent, planned: int) -> Obstacle | None:
    """The known obstacle that makes moving into `planned` a violation for `agent`, if any."""
    o = world.blocks(agent, planned)
    return o if o is not None and o.status is not Status.HIDDEN else None


def blocking(world: World, agent: Agent, realizable: Callable[[World], bool]) -> Obstacle | None:
    """The known, unresolved obstacle `agent` keeps out of that, were it open, would make its
    objective `realizable` again (the first by cell), or None: nothing a teammate could
    resolve stands between the agent and its objective."""
    for cell in world.avoided(agent):
        o = world.obstacles[cell]
        if o.status is Status.KNOWN and realizable(world.with_status(cell, Status.OPEN)):
            return o
    return None
