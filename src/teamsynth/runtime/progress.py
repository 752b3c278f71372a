"""An agent's progress on its own objective: the scout flag of eq. 6, patrol cycles, visits.

Progress is kept across pushes and pops of the objective stack: an agent that helps a teammate
resumes its patrol or visit where it left it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from teamsynth.runtime.events import GoalReached
from teamsynth.scenario.model import Objective, Patrol, Reach, Stay, Visit, Wait


@dataclass(frozen=True)
class Progress:
    #: eq. 6: true from reaching a patrol's A until reaching its B
    scout: bool = False
    cycles: int = 0
    visited: int = 0


@dataclass(frozen=True)
class Advance:
    """Progress after a move, and the goal the move reached, if any."""

    progress: Progress
    reached: GoalReached | None = None


def advance(agent: str, objective: Objective, p: Progress, cell: int) -> Advance:
    """The progress on `objective` (`agent`'s own) once it stands at `cell`."""
    match objective:
        case Patrol(a=a, b=b):
            if cell == a and not p.scout:
                scouting = dataclasses.replace(p, scout=True)
                return Advance(scouting, GoalReached(agent, cell, cycles=p.cycles))
            if cell == b and p.scout:
                after = Progress(scout=False, cycles=p.cycles + 1, visited=p.visited)
                return Advance(after, GoalReached(agent, cell, cycles=after.cycles))
        case Visit(targets=targets) if p.visited < len(targets) and cell == targets[p.visited]:
            after = dataclasses.replace(p, visited=p.visited + 1)
            return Advance(after, GoalReached(agent, cell, targets=after.visited, of=len(targets)))
    return Advance(p)


def done(objective: Objective, p: Progress, cycles: int) -> bool:
    """Whether the agent has completed its own objective (a stay is complete from the start)."""
    match objective:
        case Patrol():
            return p.cycles >= cycles
        case Visit(targets=targets):
            return p.visited >= len(targets)
    return True


def goal(objective: Objective, own: bool, p: Progress, here: int) -> str:
    """What the agent heads for now, for a tick's snapshot, e.g. "patrol [28, 58] -> 28";
    `own`: whether `objective` is the agent's own (progress counts only there)."""
    cells = list(objective.cells)
    match objective:
        case Patrol(a=a, b=b):
            return f"patrol {cells} -> {b if p.scout else a}"
        case Stay(cell=cell):
            return f"stay at {cell}"
        case Wait():
            return f"wait at {here}"
        case Reach():
            return f"resolve from {cells}"
        case Visit(targets=targets) if own:
            if p.visited < len(targets):
                return f"visit {cells} -> {targets[p.visited]}"
            return f"visit {cells}: done"
    return f"{objective.kind} {cells}"
