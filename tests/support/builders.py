"""Small scenarios built in code for the compiler, motion and runtime tests: a grid drawn as
rows of text, the paper's two agents and its two obstacle types, or a scenario file's text."""

from __future__ import annotations

import textwrap
from typing import Any

from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import (
    Agent,
    Grid,
    Heading,
    Motion,
    Objective,
    ObstacleType,
    ResolveAt,
    Scenario,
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


def scenario_from_yaml(map_: str, agents: str, hidden: str = "", name: str = "t") -> Scenario:
    """A scenario as its file would say it, with the paper's two obstacle types: `map_` the
    map's rows (indented four), `agents` the agents' lines (indented two), `hidden` the
    hidden list's YAML, a flow list or `- ` lines (none by default)."""
    return parse_scenario(
        f"""\
name: {name}
grid:
  map: |
{map_}
obstacle_types:
  door:      {{action: push,  resolve_at: self}}
  uncertain: {{action: sense, resolve_at: neighbours}}
hidden:
{textwrap.indent(hidden or "[]", "  ")}
agents:
{agents}
""",
        f"{name}.yaml",
    )
