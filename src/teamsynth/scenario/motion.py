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

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from teamsynth.errors import check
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


#: a motion state: a cell (omni) or a Pose (heading)
State = int | Pose


def cell_of(state: State) -> int:
    """The cell of a motion state: the state itself (omni), or its Pose's cell."""
    return state.cell if isinstance(state, Pose) else int(state)


def start_state(motion: Motion, cell: int, heading: Heading | None) -> State:
    """The state an agent starts in, as its compiled spec has it: its cell, or standing at
    its heading (so that its first move is forward or nothing)."""
    if motion is Motion.OMNI or heading is None:
        return cell
    return Pose(cell, heading, False)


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


def moves(motion: Motion, grid: Grid, state: State) -> frozenset[int] | frozenset[Pose]:
    """Successors of `state` under `motion`: `omni(grid, cell)` or `heading(grid, pose)`."""
    if isinstance(state, Pose):
        check(motion is Motion.HEADING, "a Pose moves under the heading model")
        return heading(grid, state)
    check(motion is Motion.OMNI, "a cell moves under the omni model")
    return omni(grid, state)


@dataclass(frozen=True, eq=False)
class MotionGraph:
    """A motion model on a map, once per map: every motion state in `motion.states`'s order
    (omni: free cell k is state k; heading: Pose(free cell k, heading h, moving m) is state
    8k + 2h + m), its successors (CSR, by index), and the values of the spec's motion
    variables in each."""

    motion: Motion
    #: each cell's position among the free cells, −1 for a wall
    free_index: np.ndarray
    ptr: np.ndarray
    succ: np.ndarray
    cell: np.ndarray
    heading: np.ndarray
    moving: np.ndarray

    @property
    def size(self) -> int:
        return len(self.cell)

    def index(self, m: State) -> int:
        if isinstance(m, Pose):
            return int(self.free_index[m.cell]) * 8 + HEADINGS.index(m.heading) * 2 + m.moving
        return int(self.free_index[m])

    def state(self, i: int) -> State:
        if self.motion is Motion.OMNI:
            return int(self.cell[i])
        return Pose(int(self.cell[i]), HEADINGS[int(self.heading[i])], bool(self.moving[i]))


#: row and column steps of N, E, S, W (HEADINGS' order)
_STEPS = ((-1, 0), (0, 1), (1, 0), (0, -1))


@lru_cache(maxsize=8)
def motion_graph(grid: Grid, motion: Motion) -> MotionGraph:
    """`motion.moves` for every state of `grid` at once, in numpy (a 200×200 map has 320,000
    heading states); cached, since the map never changes in a run."""
    cells = np.array(grid.free_cells, dtype=np.int64)
    free_index = np.full(grid.rows * grid.cols, -1, dtype=np.int64)
    free_index[cells] = np.arange(len(cells))
    row, col = np.divmod(cells, grid.cols)
    # neighbour[h][k]: the free cell one step from free cell k towards heading h, or −1
    neighbour = []
    for dr, dc in _STEPS:
        r, c = row + dr, col + dc
        inside = (r >= 0) & (r < grid.rows) & (c >= 0) & (c < grid.cols)
        n = np.where(inside, r * grid.cols + c, 0)
        neighbour.append(np.where(inside & (free_index[n] >= 0), n, -1))
    k = np.arange(len(cells))
    if motion is Motion.OMNI:
        options = [k] + [np.where(n >= 0, free_index[n], -1) for n in neighbour]
        cell, heading, moving = cells, np.zeros_like(cells), np.zeros_like(cells)
    else:
        k = np.repeat(k, 8)
        heading = np.tile(np.repeat(np.arange(4), 2), len(cells))
        moving = np.tile(np.arange(2), 4 * len(cells))
        cell = cells[k]
        ahead = np.stack(neighbour)

        def walk(h: np.ndarray, allowed: np.ndarray) -> np.ndarray:
            """The state entered walking to heading h (moving), or −1."""
            n = ahead[h, k]
            return np.where(allowed & (n >= 0), free_index[n] * 8 + h * 2 + 1, -1)

        options = [
            k * 8 + heading * 2,  # stop, or keep standing
            walk(heading, np.ones_like(moving, dtype=bool)),  # forward, or restart ahead
            walk((heading + 3) % 4, moving == 1),  # turn left while walking
            walk((heading + 1) % 4, moving == 1),  # turn right while walking
        ]
    table = np.sort(np.stack(options, axis=1), axis=1)
    present = table >= 0
    return MotionGraph(
        motion=motion,
        free_index=free_index,
        ptr=np.concatenate(([0], np.cumsum(present.sum(axis=1)))),
        succ=table[present],
        cell=cell,
        heading=heading,
        moving=moving,
    )
