"""A progress-preferring choice among the moves an agent's strategy allows.

Why: under `others: avoid` the spec assumes each teammate keeps reaching its own targets, so
a winning strategy may wait wherever the teammate has not yet done so (the GR(1) solution's
`¬A_i ∧ CPre(X)` part). Extraction then takes the least outputs, which is usually standing
still, and two agents that avoid each other each wait for the other for ever although their
tasks never meet. A strategy allows a set of moves in every state (the positional strategy's
first layer for the liveness goal it is at: every move of it keeps the rank, so any of them
wins); this choice takes, among them, the one nearest the cell the agent heads for, and the
extraction's own choice where several are equally near. Only which allowed move is taken
changes, never what is allowed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.graphs import distances as graph_distances
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import Grid, Motion, Objective, Patrol, Reach, Stay, Visit
from teamsynth.scenario.motion import State, cell_of


def heading_for(
    objective: Objective, values: Mapping[str, int | bool], scout: str | None, visit: str | None
) -> frozenset[int]:
    """The cells the agent heads for now, read from its spec's values: a patrol's A until the
    scout flag is set, then B; a visit's next target; a stay's cell; a reach's cells. Empty
    for a wait (nowhere to head for)."""
    match objective:
        case Patrol(a=a, b=b):
            return frozenset({b if scout is not None and values.get(scout) else a})
        case Visit(targets=targets) if targets:
            done = int(values.get(visit, 0)) if visit is not None else 0
            return frozenset({targets[min(done, len(targets) - 1)]})
        case Stay(cell=cell):
            return frozenset({cell})
        case Reach(targets=targets):
            return frozenset(targets)
    return frozenset()


def targets_of(objective: Objective, encoding: AgentEncoding, values: Mapping) -> frozenset[int]:
    """`heading_for` on a controller's objective, encoding and current values."""
    scout, visit = (v.name if v else None for v in (encoding.scout, encoding.visit))
    return heading_for(objective, values, scout, visit)


def next_states(motion: Motion, grid: Grid, state: State) -> list[State]:
    """The states the motion model allows next, in a fixed order (runs are deterministic)."""
    out: list[State] = list(mm.moves(motion, grid, state))
    return sorted(out, key=repr)


def distances(grid: Grid, targets: Iterable[int], avoided: Iterable[int]) -> Mapping[int, int]:
    """Steps from every cell connected to `targets` (N/E/S/W through free cells not avoided):
    the breadth-first search on the map's omni motion graph, whose moves are symmetric."""
    return _distances(grid, frozenset(targets), frozenset(avoided))


# Kept (read-only): every step of a controller that prefers progress asks for the same few
# targets again, and the search was a fifth of a belief Digit's step
@lru_cache(maxsize=256)
def _distances(grid: Grid, targets: frozenset[int], avoided: frozenset[int]) -> Mapping[int, int]:
    g = mm.motion_graph(grid, Motion.OMNI)
    blocked = np.isin(g.cell, list(avoided))
    level = graph_distances(
        g.ptr, g.succ, np.isin(g.cell, list(targets)) & ~blocked, allowed=~blocked
    )
    reached = np.flatnonzero(level >= 0)
    return MappingProxyType(
        dict(zip(g.cell[reached].tolist(), level[reached].tolist(), strict=True))
    )


@dataclass(frozen=True)
class ProgressChoice:
    """Which of the allowed next states to take: the nearest to the targets."""

    grid: Grid

    def choose(
        self, allowed: list[State], default: State, targets: frozenset[int], avoided: Iterable[int]
    ) -> State:
        """Of `allowed` (non-empty), the state whose cell is nearest `targets`; `default` (the
        extraction's choice) where it is among the nearest, else the first of them."""
        if not targets:
            return default
        dist = distances(self.grid, targets, avoided)
        far = len(self.grid.free_cells) + 1

        def steps(s: State) -> int:
            return dist.get(cell_of(s), far)

        best = min(steps(s) for s in allowed)
        if steps(default) == best:
            return default
        return next(s for s in allowed if steps(s) == best)
