"""Line of sight on the synthesis-time map: which cells an agent sees from where it stands.

The rule (one function, `visible`): an agent at cell a sees cell b when

- the Euclidean distance between the two cells' centres, in cells, is at most `radius`, and
- the straight segment between the centres passes through the inside of no wall cell, and
  through no corner point where two walls meet diagonally (no squeezing through a gap of
  zero width). Touching one wall's corner or running along a wall's edge does not block:
  a wall blocks what passes through it, not what grazes it.

So a diagonal neighbour is seen past one wall beside the diagonal, but not between two.
Walls are the map's; hidden obstacles do not block sight (they are unknown at synthesis time).
An agent always sees its own cell.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

from teamsynth.scenario.model import Grid


def visible(grid: Grid, a: int, b: int, radius: float) -> bool:
    """Whether an agent at free cell `a` sees free cell `b` (the module's rule)."""
    (ra, ca), (rb, cb) = grid.row_col(a), grid.row_col(b)
    if (ra - rb) ** 2 + (ca - cb) ** 2 > radius * radius:
        return False
    # Doubled coordinates: cell (r, c) spans [2r, 2r+2] x [2c, 2c+2], its centre (2r+1, 2c+1),
    # so every centre and corner is an integer point and the tests below are exact.
    y0, x0, dy, dx = 2 * ra + 1, 2 * ca + 1, 2 * (rb - ra), 2 * (cb - ca)
    for r in range(min(ra, rb), max(ra, rb) + 1):
        for c in range(min(ca, cb), max(ca, cb) + 1):
            if grid.cell(r, c) in grid.walls and _crosses(y0, x0, dy, dx, r, c):
                return False
    return not _squeezes(grid, y0, x0, dy, dx)


@lru_cache(maxsize=4096)
def visible_cells(grid: Grid, a: int, radius: float) -> frozenset[int]:
    """The free cells an agent at `a` sees."""
    return frozenset(b for b in grid.free_cells if visible(grid, a, b, radius))


def _open_span(start: int, delta: int, low: int, high: int) -> tuple[Fraction, Fraction] | None:
    """The parameters t (as an open interval) where start + t*delta lies strictly between
    `low` and `high`; None when it never does. Unbounded ends are clipped to [0, 1] later."""
    if delta == 0:
        return (Fraction(-1), Fraction(2)) if low < start < high else None
    t1, t2 = Fraction(low - start, delta), Fraction(high - start, delta)
    return (min(t1, t2), max(t1, t2))


def _crosses(y0: int, x0: int, dy: int, dx: int, r: int, c: int) -> bool:
    """Whether the segment (t in [0, 1]) meets the inside of cell (r, c)."""
    ys = _open_span(y0, dy, 2 * r, 2 * r + 2)
    xs = _open_span(x0, dx, 2 * c, 2 * c + 2)
    if ys is None or xs is None:
        return False
    return max(ys[0], xs[0], Fraction(0)) < min(ys[1], xs[1], Fraction(1))


def _squeezes(grid: Grid, y0: int, x0: int, dy: int, dx: int) -> bool:
    """Whether the segment passes through a corner point between two diagonal walls."""
    if dy == 0 or dx == 0:
        return False  # a row or column segment runs through centres, never a corner
    for y in range(min(y0, y0 + dy), max(y0, y0 + dy) + 1):
        if y % 2 or (y - y0) * dx % dy:
            continue
        x = x0 + (y - y0) * dx // dy
        if x % 2:
            continue
        r, c = y // 2, x // 2  # the corner's south-east cell
        if (
            _wall(grid, r - 1, c - 1)
            and _wall(grid, r, c)
            or _wall(grid, r - 1, c)
            and _wall(grid, r, c - 1)
        ):
            return True
    return False


def _wall(grid: Grid, r: int, c: int) -> bool:
    return grid.inside(r, c) and grid.cell(r, c) in grid.walls
