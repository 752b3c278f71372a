"""Another agent seen through belief: its cell while in sight, else the region it is in.

The input `cell_<o>` ranges over the cells and then one value per belief region: region k of
the partition is the value `first + k`, just above the highest free cell, and means "out of
sight, somewhere in region k". Sight is `scenario.visibility`'s rule within the radius.

The environment moves first, so o's next value is what the agent sees of o's next cell from
where the agent stands now. A belief value therefore says "not visible from where the agent
stood one step ago", and the rule for leaving it needs that position: the output
`prev_<agent>` holds it (SYS_TRANS `prev' = cell`; SYS_INIT the start, where the first look
is taken). The authors' Belief_Evasion specs carry it the same way (their `sOld`).

The transitions, with step(x) o's stay or N/E/S/W moves within the cells it may occupy:

- a visible cell p moves to every q in step(p) the agent sees from its cell c, or to the
  belief value of every region holding a q in step(p) it does not see;
- a belief value k (the agent was at d one step ago) moves to what o may reach from a cell of
  region k that d does not see: the reachable cells c sees, and the belief values of the
  regions holding reachable cells c does not see. No such cell (a state no play reaches):
  no move.

Lines (a)-(d) below say exactly that and nothing more: (a) the motion from a visible cell,
(b) what is in sight is seen as itself, (c) which visible cells can be left for which belief
value, (d) the moves from each belief value.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from teamsynth.compiler.gr1 import Line, Var, comment
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import BeliefRegion, Grid
from teamsynth.scenario.visibility import visible_cells


@dataclass(frozen=True)
class BeliefInput:
    """What a belief input's values mean: cells up to `first - 1`, then one value per region."""

    other: str
    var: Var
    grid: Grid
    radius: float
    regions: tuple[BeliefRegion, ...]
    #: the value of the first region
    first: int

    def region_value(self, cell: int) -> int:
        """The belief value of the region holding `cell`."""
        for k, region in enumerate(self.regions):
            if cell in region.cells:
                return self.first + k
        raise ValueError(f"cell {cell} is in no belief region")

    def observe(self, cell: int, seen_from: int) -> int:
        """The input value for the other agent at `cell` seen by an agent at `seen_from`."""
        if cell in visible_cells(self.grid, seen_from, self.radius):
            return cell
        return self.region_value(cell)


def _is(var: Var, value: int) -> str:
    return f"{var.name} = {value}"


def _any(var: Var, values: Sequence[int], primed: bool = False) -> str:
    """`var` is one of `values`; a run of three or more consecutive values is written as a
    range, which keeps the slugsin text short (sight cuts the map into row segments)."""
    name = var.name + ("'" if primed else "")
    runs: list[list[int]] = []
    for v in sorted(set(values)):
        if runs and runs[-1][1] == v - 1:
            runs[-1][1] = v
        else:
            runs.append([v, v])
    terms = []
    for lo, hi in runs:
        if hi - lo >= 2:
            terms.append(f"({lo} <= {name} & {name} <= {hi})")
        else:
            terms += [f"{name} = {v}" for v in range(lo, hi + 1)]
    return " | ".join(terms)


def belief_lines(
    grid: Grid, me: Var, prev: Var, b: BeliefInput, positions: frozenset[int]
) -> list[Line]:
    """ENV_TRANS lines (a)-(d) of the module docstring; `positions` are the cells the other
    agent may occupy (free, and no known obstacle it avoids)."""
    return list(_belief_lines(grid, me, prev, b, positions))


# Kept: every resynthesis of an agent writes its teammate's belief lines again, the same
# until the known obstacles change, and they took half of compiling a belief Digit's spec
@lru_cache(maxsize=64)
def _belief_lines(
    grid: Grid, me: Var, prev: Var, b: BeliefInput, positions: frozenset[int]
) -> tuple[Line, ...]:
    var, n = b.var, len(b.regions)

    def step(x: int) -> set[int]:
        return set(mm.omni(grid, x) & positions)

    def sees(c: int) -> frozenset[int]:
        return visible_cells(grid, c, b.radius)

    def leaving(reached: set[int], c: int) -> list[int]:
        """Belief values of the regions holding reached cells c does not see."""
        unseen = reached - sees(c)
        return [b.first + k for k, r in enumerate(b.regions) if unseen & set(r.cells)]

    name = b.other
    lines = [comment(f"(a) {name} in sight moves: stays or N/E/S/W, or out of sight")]
    for p in sorted(positions):
        reached = step(p)
        beliefs = [b.first + k for k, r in enumerate(b.regions) if reached & set(r.cells)]
        lines.append(Line(f"{_is(var, p)} -> ({_any(var, sorted(reached) + beliefs, True)})"))
    lines.append(comment(f"(b) {name} where {me.name} sees it is seen there"))
    for c in grid.free_cells:
        unseen = sorted(positions - sees(c))
        if unseen:
            lines.append(Line(f"{_is(me, c)} -> !({_any(var, unseen, True)})"))
    lines.append(comment(f"(c) {name} goes out of sight only from a cell next to unseen cells"))
    for c in grid.free_cells:
        for k in range(n):
            sources = [p for p in sorted(positions) if b.first + k in leaving(step(p), c)]
            held = f"{b.first} <= {var.name}"
            was = f"{_any(var, sources)} | {held}" if sources else held
            lines.append(Line(f"{_is(me, c)} & {var.name}' = {b.first + k} -> ({was})"))
    lines.append(comment(f"(d) {name} out of sight: where it may be next ({prev.name}: where"))
    lines.append(comment(f"{me.name} stood when it last looked)"))
    for c in grid.free_cells:
        for d in sorted({c, *grid.neighbours(c)}):
            for k, region in enumerate(b.regions):
                hidden = set(region.cells) & positions - sees(d)
                reached = set().union(*map(step, hidden)) if hidden else set()
                nexts = sorted(reached & sees(c)) + leaving(reached, c)
                here = f"{_is(me, c)} & {_is(prev, d)} & {_is(var, b.first + k)}"
                then = f"({_any(var, nexts, True)})" if nexts else "FALSE"
                lines.append(Line(f"{here} -> {then}"))
    return tuple(lines)
