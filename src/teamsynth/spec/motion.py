"""The two motion models as pure functions over a Grid: the rules the compiled specs encode
and the reference the tests hold synthesized automata to.

`omni` (the quadcopter): a state is a cell; each step stay, or move N/E/S/W into a free cell.
It can reverse, i.e. turn 180° in one region.

`heading` (Digit): a state is a `Pose` (cell, heading, moving). Walking (`moving`), each step
goes forward, turns 90° left or right while stepping into that side cell (the new heading is
the side's), or stops (same cell and heading, no longer moving). Standing (not `moving`), it
restarts straight ahead or keeps standing. It never reverses and never turns on the spot.
Only free cells are entered; walls and the grid's edge block.

Obstacles are not part of the motion rules: the spec adds them as separate constraints.
"""

from __future__ import annotations

from typing import NamedTuple

from teamsynth.scenario.model import Grid, Heading, Motion

#: clockwise order; a right turn is +1, a left turn −1 (mod 4). Also the spec's heading code.
HEADINGS = (Heading.N, Heading.E, Heading.S, Heading.W)


def right_of(h: Heading) -> Heading:
    return HEADINGS[(HEADINGS.index(h) + 1) % 4]


def left_of(h: Heading) -> Heading:
    return HEADINGS[(HEADINGS.index(h) - 1) % 4]


class Pose(NamedTuple):
    """A heading-model state. `moving` is False after a stop (and, by default, at the start)."""

    cell: int
    heading: Heading
    moving: bool = False


def omni(grid: Grid, cell: int) -> frozenset[int]:
    """Successor cells of `cell`: itself and its free N/E/S/W neighbours."""
    return frozenset((cell, *grid.neighbours(cell)))


def heading(grid: Grid, pose: Pose) -> frozenset[Pose]:
    """Successor poses of `pose` under Digit's rules (see the module docstring)."""
    cell, h, moving = pose
    out = {Pose(cell, h, False)}  # stop, or keep standing
    ahead = grid.neighbour(cell, h)
    if ahead is not None:
        out.add(Pose(ahead, h, True))
    if moving:
        for side in (left_of(h), right_of(h)):
            n = grid.neighbour(cell, side)
            if n is not None:
                out.add(Pose(n, side, True))
    return frozenset(out)


def states(motion: Motion, grid: Grid) -> tuple[int, ...] | tuple[Pose, ...]:
    """Every state of the model on `grid` (free cells only), in a fixed order."""
    if motion is Motion.OMNI:
        return grid.free_cells
    return tuple(Pose(c, h, m) for c in grid.free_cells for h in HEADINGS for m in (False, True))


def moves(motion: Motion, grid: Grid, state):  # noqa: ANN001, ANN201 - int or Pose
    """Successors of `state` under `motion`: `omni(grid, cell)` or `heading(grid, pose)`."""
    if motion is Motion.OMNI:
        return omni(grid, state)
    return heading(grid, state)
