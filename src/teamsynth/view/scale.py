"""How big a cell is drawn, and what can be written in it: one rule for `plot`, `animate` and
the HTML replay, in pixels of the picture as it is saved (or shown, for the page).

A picture's cell has a preferred side; a map too big for it at that side is shrunk to fit the
picture's largest size, never below `MIN_CELL_PX`. A cell's number goes in its top-left
corner at 0.22 of the cell's side (narrower if its digits need it), and only where that
font is at least `MIN_NUMBER_PX` high: smaller numbers cannot be read, so the picture numbers
its rows and columns along the edges instead (`ruler_step` apart), and cell = row × columns +
column.
"""

from __future__ import annotations

import math

#: the smallest font a cell number is readable at, in pixels (its digits are 5 px high)
MIN_NUMBER_PX = 7.0
#: a cell number's font size as a share of the cell's side: the centre stays clear
NUMBER_SHARE = 0.22
#: and its digits take at most this share of the cell's width (badges sit on the right)
NUMBER_WIDTH_SHARE = 0.6
#: width of a digit of DejaVu Sans, in ems
DIGIT_EM = 0.64
#: a cell is never drawn smaller than this, however big the map
MIN_CELL_PX = 6.0
#: ruler labels at least this far apart, and their font size, in pixels
RULER_GAP_PX = 24.0
RULER_PX = 9.0


def cell_px(
    cells_wide: float, cells_high: float, preferred: float, most: tuple[float, float]
) -> float:
    """The side of a cell, in pixels, for a map shown `cells_wide` × `cells_high`: the
    `preferred` side, unless the grid would be wider or higher than `most` (pixels)."""
    fit = min(preferred, most[0] / cells_wide, most[1] / cells_high)
    return max(fit, MIN_CELL_PX)


def number_px(cell: float, largest_number: int) -> float:
    """The font size of cell numbers, in pixels, in a cell `cell` pixels wide."""
    digits = len(str(max(largest_number, 0)))
    return min(NUMBER_SHARE * cell, NUMBER_WIDTH_SHARE * cell / (DIGIT_EM * digits))


def numbers_readable(cell: float, largest_number: int) -> bool:
    return number_px(cell, largest_number) >= MIN_NUMBER_PX


def ruler_step(cell: float) -> int:
    """Label every how many rows and columns: 1, 2 or 5 times a power of ten, the smallest
    that keeps the labels `RULER_GAP_PX` apart."""
    for power in range(0, 6):
        for mantissa in (1, 2, 5):
            step = mantissa * 10**power
            if step * cell >= RULER_GAP_PX:
                return step
    return 10**6


def ruler_ticks(first: int, last: int, step: int) -> list[int]:
    """The rows (or columns) from `first` to `last` that carry a label: multiples of `step`."""
    return list(range(math.ceil(first / step) * step, last + 1, step))
