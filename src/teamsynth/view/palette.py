"""The one palette of every picture: `plot`'s PNG/SVG/PDF, `animate`'s frames and the HTML
replay all take their colours from here, so a cell looks the same in each.

An obstacle cell is coloured by its *look*, what the team knows of it at a tick (the names the
replay page puts in its `data-state`): hidden until discovered (drawn as a free cell with a
dashed outline), then a door closed or an uncertain region unknown, then a door open, a region
sensed free, or a region sensed wall.
"""

from __future__ import annotations

from collections.abc import Sequence

from teamsynth.runtime.world import Obstacle, Status

FREE = "#ffffff"
GRID_LINE = "#d4d4d4"
WALL = "#3f3f46"
NUMBER = "#9a9a9a"
DOOR_CLOSED = "#9c5b2e"
DOOR_OPEN = "#f0d9bd"
UNKNOWN = "#f5c542"  # an uncertain region the team knows of, not yet sensed
UNKNOWN_EDGE = "#c99a06"  # a hidden uncertain region's dashed outline
SENSED_FREE = "#c8e6c0"
SENSED_WALL = "#77728c"
#: agents in scenario order (then round again); none of them is an obstacle's colour
AGENT_COLOURS = (
    "#1f5fbf",
    "#d62728",
    "#7b3fb5",
    "#0f9b9b",
    "#ef7d00",
    "#d6449e",
    "#6b8e23",
    "#555555",
)
#: an agent's visible region: its colour at this opacity over the cells, light enough that
#: what each cell is still shows through
SIGHT_ALPHA = 0.2
#: a believed region is hatched in the believed teammate's colour, one direction per
#: agent that believes (in scenario order), so two agents' beliefs stay apart
BELIEF_HATCHES = ("//", "\\\\", "||", "--")

#: an obstacle's look by (is it door-like, i.e. has no `traversable` truth; its status)
LOOKS = {
    (True, Status.HIDDEN): "hidden",
    (True, Status.KNOWN): "closed",
    (True, Status.OPEN): "open",
    (False, Status.HIDDEN): "hidden",
    (False, Status.KNOWN): "unknown",
    (False, Status.OPEN): "free",
    (False, Status.WALL): "wall",
}
#: an obstacle cell's fill by its look
LOOK_FILL = {
    "hidden": FREE,
    "closed": DOOR_CLOSED,
    "open": DOOR_OPEN,
    "unknown": UNKNOWN,
    "free": SENSED_FREE,
    "wall": SENSED_WALL,
}
#: the dashed outline of a hidden obstacle, by whether it is door-like
HIDDEN_EDGE = {True: DOOR_CLOSED, False: UNKNOWN_EDGE}

#: the colours by the names the replay page's style sheet gives them (`--wall`, ...)
NAMED = {
    "free": FREE,
    "line": GRID_LINE,
    "wall": WALL,
    "number": NUMBER,
    "door-closed": DOOR_CLOSED,
    "door-open": DOOR_OPEN,
    "unknown": UNKNOWN,
    "unknown-edge": UNKNOWN_EDGE,
    "sensed-free": SENSED_FREE,
    "sensed-wall": SENSED_WALL,
}


def is_door_like(obstacle: Obstacle) -> bool:
    """Doors have no truth to find out (they open); uncertain regions have one."""
    return obstacle.hidden.traversable is None


def look(obstacle: Obstacle) -> str:
    return LOOKS[is_door_like(obstacle), obstacle.status]


def agent_colours(names: Sequence[str]) -> dict[str, str]:
    return {n: AGENT_COLOURS[i % len(AGENT_COLOURS)] for i, n in enumerate(names)}


def css_variables() -> str:
    """The palette as CSS custom properties, for the replay page's style sheet."""
    return " ".join(f"--{name}: {colour};" for name, colour in NAMED.items())
