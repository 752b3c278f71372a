"""The line-of-sight rule of scenario/visibility.py on maps drawn by hand: what each viewer
sees is drawn too, as 'o' (seen), '.' (free, unseen) and '#' (wall), with '@' the viewer."""

from __future__ import annotations

import pytest

from support.builders import grid_of
from teamsynth.scenario.model import Grid
from teamsynth.scenario.visibility import visible, visible_cells


def sight_map(grid: Grid, viewer: int, radius: float) -> list[str]:
    seen = visible_cells(grid, viewer, radius)
    rows = []
    for r in range(grid.rows):
        row = ""
        for c in range(grid.cols):
            cell = grid.cell(r, c)
            if cell == viewer:
                row += "@"
            elif cell in grid.walls:
                row += "#"
            else:
                row += "o" if cell in seen else "."
        rows.append(row)
    return rows


def test_the_radius_is_euclidean_between_centres_on_an_open_map():
    grid = grid_of(*["......."] * 7)
    assert sight_map(grid, grid.cell(3, 3), 2) == [
        ".......",
        "...o...",  # (2, 0) away: 2 <= 2
        "..ooo..",  # (1, 1) away: sqrt 2 <= 2; (1, 2) away: sqrt 5 > 2
        ".oo@oo.",
        "..ooo..",
        "...o...",
        ".......",
    ]


def test_a_wall_casts_a_shadow_behind_it():
    grid = grid_of(
        ".......",
        ".......",
        "...#...",
        ".......",
    )
    assert sight_map(grid, grid.cell(3, 3), 10) == [
        # (0, 0) is seen: its line grazes the wall's corner; (0, 1) is not: its line cuts
        # the wall's lower left part
        "o.....o",
        "oo...oo",
        "ooo#ooo",
        "ooo@ooo",
    ]


def test_a_diagonal_passes_one_wall_corner_but_not_two_walls_touching_at_a_corner():
    one = grid_of(
        "..",
        "#.",
    )
    # from (1, 1) to (0, 0): the segment grazes the corner of the wall at (1, 0)
    assert visible(one, one.cell(1, 1), one.cell(0, 0), 2)
    two = grid_of(
        ".#",
        "#.",
    )
    assert not visible(two, two.cell(1, 1), two.cell(0, 0), 2)


def test_a_line_along_a_wall_edge_is_not_blocked():
    grid = grid_of(
        "...",
        "##.",
        "...",
    )
    # from (0, 0) to (0, 2) runs along the row above the walls; (2, 0) is hidden by them
    assert visible(grid, grid.cell(0, 0), grid.cell(0, 2), 3)
    assert not visible(grid, grid.cell(0, 0), grid.cell(2, 0), 3)
    # the diagonal from (0, 0) to (2, 2) runs through the middle of (1, 1)'s wall
    assert not visible(grid, grid.cell(0, 0), grid.cell(2, 2), 3)


def test_two_rooms_see_each_other_only_through_the_gap_below_the_wall():
    grid = grid_of(
        ".......",
        "...#...",
        "...#...",
        ".......",  # row 3: the gap between the rooms
    )
    # from (1, 1): over the wall's top to (0, 4), which (0, 5) is not; (3, 3) past the
    # wall's lower corner
    assert sight_map(grid, grid.cell(1, 1), 10) == [
        "ooooo..",
        "o@o#...",
        "ooo#...",
        "oooo...",
    ]
    # from (3, 1), in the gap's row: along it, and just under the wall to (2, 6)
    assert sight_map(grid, grid.cell(3, 1), 10) == [
        "ooo....",
        "ooo#...",
        "ooo#..o",
        "o@ooooo",
    ]


@pytest.mark.parametrize("radius", [0.5, 1, 2.5, 4])
def test_sight_is_symmetric_and_an_agent_sees_its_own_cell(radius):
    grid = grid_of(
        "#.....#",
        "..#..#.",
        ".#...#.",
        "...#...",
    )
    free = grid.free_cells
    for a in free:
        assert visible(grid, a, a, radius)
        for b in free:
            assert visible(grid, a, b, radius) == visible(grid, b, a, radius), (a, b)
