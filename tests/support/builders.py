"""Small scenarios built in code for the compiler and motion tests: a grid drawn as rows of
text, the paper's two agents and its two obstacle types."""

from __future__ import annotations

from typing import Any

from teamsynth.scenario.model import (
    Agent,
    Grid,
    Heading,
    Motion,
    Objective,
    ObstacleType,
    ResolveAt,
)

#: the paper's: a door Digit pushes open from inside it, a region the quadcopter senses from
#: a neighbouring cell
TYPES = (
    ObstacleType("door", "push", ResolveAt.SELF),
    ObstacleType("uncertain", "sense", ResolveAt.NEIGHBOURS),
)


def grid_of(*rows: str) -> Grid:
    """A grid drawn row by row, `#` a wall and anything else free."""
    cols = len(rows[0])
    walls = frozenset(
        r * cols + c for r, row in enumerate(rows) for c, ch in enumerate(row) if ch == "#"
    )
    return Grid(len(rows), cols, walls)


def quad(start: int, objective: Objective, **kw: Any) -> Agent:
    """The quadcopter: flies over anything the grid lets it, senses, moves in any direction."""
    return Agent("quad", frozenset({"fly", "sense"}), Motion.OMNI, start, None, objective, **kw)


def digit(start: int, heading: Heading, objective: Objective, **kw: Any) -> Agent:
    """Digit: walks forward or turns (never reverses), pushes doors and grabs."""
    caps = frozenset({"push", "grab"})
    return Agent("digit", caps, Motion.HEADING, start, heading, objective, **kw)
