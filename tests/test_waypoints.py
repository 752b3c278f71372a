"""Waypoints: the metric centre of each agent's cell, origin at the grid's south-west corner."""

from __future__ import annotations

import csv
import io
import os

import pytest

from teamsynth.errors import TeamsynthError
from teamsynth.runtime.trace import AgentSnapshot, Tick, Trace
from teamsynth.runtime.waypoints import (
    HEADER,
    cell_centre,
    waypoints,
    waypoints_csv,
    write_waypoints,
)
from teamsynth.scenario.model import Grid

#: 3 rows x 4 columns, 2 m cells: the map is 8 m east-west and 6 m north-south
GRID = Grid(rows=3, cols=4, walls=frozenset(), cell_size=2.0)


def snapshot(cell: int) -> AgentSnapshot:
    return AgentSnapshot(cell=cell, heading=None, goal="wait", stack=0)


def two_ticks() -> Trace:
    return Trace(
        {"type": "header", "agents": ["quad", "digit"]},
        (
            Tick(0, {"quad": snapshot(0), "digit": snapshot(11)}),
            Tick(1, {"quad": snapshot(1), "digit": snapshot(7)}),
        ),
        {"type": "end"},
    )


def test_the_north_west_cell_is_at_the_top_left_of_the_metric_frame():
    # row 0 is north, so the first cell's centre is half a cell from the west edge and half a
    # cell below the north edge, 6 m north of the origin
    assert cell_centre(GRID, 0) == (1.0, 5.0)


def test_the_south_east_cell_is_half_a_cell_from_the_south_and_east_edges():
    assert cell_centre(GRID, 11) == (7.0, 1.0)


def test_east_is_x_and_north_is_y():
    x0, y0 = cell_centre(GRID, 5)  # row 1, col 1
    assert cell_centre(GRID, 6) == (x0 + 2.0, y0)  # one column east
    assert cell_centre(GRID, 1) == (x0, y0 + 2.0)  # one row north


def test_a_cell_outside_the_grid_is_an_error_naming_the_grid():
    with pytest.raises(TeamsynthError, match=r"cell 12 is outside the 3x4 grid"):
        cell_centre(GRID, 12)


def test_one_row_per_tick_and_agent_in_trace_order():
    rows = [(w.tick, w.agent, w.cell) for w in waypoints(two_ticks(), GRID)]
    assert rows == [(0, "quad", 0), (0, "digit", 11), (1, "quad", 1), (1, "digit", 7)]


def test_the_csv_has_the_header_and_the_centres():
    rows = list(csv.reader(io.StringIO(waypoints_csv(two_ticks(), GRID))))
    assert tuple(rows[0]) == HEADER == ("tick", "agent", "cell", "x", "y")
    assert rows[1:] == [
        ["0", "quad", "0", "1.0", "5.0"],
        ["0", "digit", "11", "7.0", "1.0"],
        ["1", "quad", "1", "3.0", "5.0"],
        ["1", "digit", "7", "7.0", "3.0"],
    ]


def test_coordinates_carry_no_binary_noise():
    grid = Grid(rows=1, cols=4, walls=frozenset(), cell_size=0.1)
    trace = Trace({}, (Tick(0, {"a": snapshot(1)}),))
    # (1 + 0.5) * 0.1 is 0.15000000000000002 in floating point
    assert waypoints_csv(trace, grid).splitlines()[1] == "0,a,1,0.15,0.05"


def test_writing_replaces_the_file_whole(tmp_path):
    path = tmp_path / "out" / "waypoints.csv"
    write_waypoints(path, two_ticks(), GRID)
    assert path.read_text() == waypoints_csv(two_ticks(), GRID)
    assert os.listdir(path.parent) == ["waypoints.csv"]


def test_a_trace_that_does_not_fit_the_grid_writes_nothing(tmp_path):
    path = tmp_path / "waypoints.csv"
    small = Grid(rows=2, cols=2, walls=frozenset())
    with pytest.raises(TeamsynthError, match="outside"):
        write_waypoints(path, two_ticks(), small)
    assert list(tmp_path.iterdir()) == []
