"""Reading the pictures the views draw: the colour of a pixel against a matplotlib colour,
and a cell whose colour is known from the grid alone."""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.colors import to_rgb

from teamsynth.scenario.model import Grid


def rgb(colour: str) -> tuple[int, int, int]:
    r, g, b = (round(v * 255) for v in to_rgb(colour))
    return r, g, b


def near(got: Sequence[int], colour: str, tolerance: int = 3) -> bool:
    """Whether the pixel `got` (RGB or RGBA) is `colour`, channel by channel within `tolerance`."""
    return all(abs(g - w) <= tolerance for g, w in zip(got[:3], rgb(colour), strict=True))


def inner_wall(grid: Grid) -> int:
    """A wall cell with a free cell on each side of it in its row (so inside the picture)."""
    return next(
        c
        for c in sorted(grid.walls)
        if c % grid.cols not in (0, grid.cols - 1) and grid.free(c - 1) and grid.free(c + 1)
    )
