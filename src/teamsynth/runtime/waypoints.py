"""Waypoints: where, in metres, each agent is at each tick of a run.

A grid cell is a region; a low-level planner or a real robot tracks a point. The point is the
cell's centre in a frame with its origin at the grid's south-west corner, x east and y north
(row 0 of the map is north, so y grows as the row index falls):

    x = (col + 0.5) * cell_size
    y = (rows - 1 - row + 0.5) * cell_size

The CSV has the header `tick,agent,cell,x,y` and one row per tick and agent, ticks in order and
agents in the trace's order within a tick.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

from teamsynth.errors import TeamsynthError
from teamsynth.io import write_atomically
from teamsynth.runtime.trace import Trace
from teamsynth.scenario.model import Grid

HEADER = ("tick", "agent", "cell", "x", "y")


@dataclass(frozen=True)
class Waypoint:
    tick: int
    agent: str
    cell: int
    #: metres east of the grid's west edge
    x: float
    #: metres north of the grid's south edge
    y: float


def cell_centre(grid: Grid, cell: int) -> tuple[float, float]:
    """The metric centre (x east, y north) of `cell`; origin at the south-west corner."""
    if not 0 <= cell < grid.rows * grid.cols:
        raise TeamsynthError(
            f"cell {cell} is outside the {grid.rows}x{grid.cols} grid "
            f"(cells are 0..{grid.rows * grid.cols - 1})"
        )
    row, col = grid.row_col(cell)
    return (col + 0.5) * grid.cell_size, (grid.rows - 1 - row + 0.5) * grid.cell_size


def waypoints(trace: Trace, grid: Grid) -> list[Waypoint]:
    return [
        Waypoint(tick.tick, name, snap.cell, *cell_centre(grid, snap.cell))
        for tick in trace.ticks
        for name, snap in tick.agents.items()
    ]


def _number(value: float) -> str:
    # round away binary noise (0.1 * 3 = 0.30000000000000004) so the file diffs cleanly
    return repr(round(value, 9))


def waypoints_csv(trace: Trace, grid: Grid) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(HEADER)
    for w in waypoints(trace, grid):
        writer.writerow((w.tick, w.agent, w.cell, _number(w.x), _number(w.y)))
    return buffer.getvalue()


def write_waypoints(path: Path, trace: Trace, grid: Grid) -> None:
    """All of the CSV or nothing: written beside `path`, then renamed over it."""
    write_atomically(Path(path), waypoints_csv(trace, grid))
