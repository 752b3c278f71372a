"""Scenarios for the "scale" bench: four rooms on an N×N grid, hidden doors and uncertain
cells in the gaps between them, half the team fliers that sense, half walkers that push.

The map has an outer wall and a cross of interior walls (a middle row and a middle column)
that cuts it into four rooms. Each of the cross's four arms has several one-cell gaps, and the
rooms form a ring (NW–NE–SE–SW), so no single blocked gap cuts a room off. Gaps hold the
hidden world: doors (pushed open from the door cell) and uncertain cells (sensed from a
neighbour; some turn out not traversable). Every arm keeps at least one gap that ends up
passable, so every room stays reachable whatever the team discovers.

Agents alternate flier (`quadK`: omni, [fly, sense]) and walker (`digitK`: heading,
[push, grab], a start heading whose cell ahead is free); each patrols from a cell in its own
room to one in another room, with `others: ignore`. The "open" variant has no interior walls
and no hidden obstacles (the 200×200 case). Everything is drawn from a seeded generator, so
the same arguments give the same bytes.

    python bench/scalegen.py 25 --agents 4 --seed 0 -o /tmp/s25.yaml
    python bench/scalegen.py 200 --agents 2 --open --show
"""

from __future__ import annotations

import argparse
import random
import sys
from dataclasses import dataclass
from pathlib import Path

Cell = tuple[int, int]  # (row, col); row 0 is north
#: heading letter -> (row, col) step
STEPS = {"N": (-1, 0), "E": (0, 1), "S": (1, 0), "W": (0, -1)}
#: the smallest side with rooms at least two cells wide (a walker's U-turn needs two)
MIN_SIDE = 7
#: one gap per this many cells of an arm (at least two where they fit)
CELLS_PER_GAP = 6


@dataclass(frozen=True)
class Hidden:
    cell: Cell
    kind: str  # "door" or "uncertain"
    traversable: bool | None = None  # uncertain only


@dataclass(frozen=True)
class AgentPlan:
    name: str
    flier: bool
    start: Cell
    patrol: tuple[Cell, Cell]
    heading: str | None = None  # walkers only


@dataclass(frozen=True)
class Layout:
    rows: int
    cols: int
    walls: frozenset[Cell]
    gaps: tuple[Cell, ...]
    hidden: tuple[Hidden, ...]
    agents: tuple[AgentPlan, ...]

    def picture(self) -> str:
        """The map, with hidden doors 'D', uncertain cells 'u' (traversable) or 'x' (not), and
        each agent's start as its initial letter (upper case flier, lower case walker)."""
        marks = {h.cell: "D" if h.kind == "door" else "ux"[h.traversable is False] for h in
                 self.hidden}  # fmt: skip
        for a in self.agents:
            marks[a.start] = "Q" if a.flier else "d"
        return "\n".join(
            "".join(
                "#" if (r, c) in self.walls else marks.get((r, c), ".") for c in range(self.cols)
            )
            for r in range(self.rows)
        )


def _arms(rows: int, cols: int) -> tuple[int, int, list[list[Cell]]]:
    """The middle row and column and the cross's four arms, each a list of wall cells."""
    mr, mc = rows // 2, cols // 2
    north = [(r, mc) for r in range(1, mr)]
    south = [(r, mc) for r in range(mr + 1, rows - 1)]
    west = [(mr, c) for c in range(1, mc)]
    east = [(mr, c) for c in range(mc + 1, cols - 1)]
    return mr, mc, [north, east, south, west]


def _gap_cells(arm: list[Cell], rng: random.Random) -> list[Cell]:
    """Several cells of `arm`, no two adjacent (as many as fit on a short arm)."""
    want = max(2, len(arm) // CELLS_PER_GAP)
    chosen: list[Cell] = []
    for cell in rng.sample(arm, len(arm)):
        if len(chosen) == want:
            break
        if all(abs(cell[0] - g[0]) + abs(cell[1] - g[1]) > 1 for g in chosen):
            chosen.append(cell)
    return sorted(chosen)


def _hide(arm_gaps: list[Cell], rng: random.Random) -> list[Hidden]:
    """A door or an uncertain cell (or nothing) in each gap; the first gap drawn stays
    passable in the end, so the arm is never closed for good."""
    out = []
    for i, cell in enumerate(rng.sample(arm_gaps, len(arm_gaps))):
        kind = rng.choice(("door", "uncertain", "free"))
        if kind == "door":
            out.append(Hidden(cell, "door"))
        elif kind == "uncertain":
            out.append(Hidden(cell, "uncertain", i == 0 or rng.random() < 0.5))
    return out


def _room_cells(rows: int, cols: int, mr: int, mc: int, room: int, margin: int) -> list[Cell]:
    """Free cells of room 0 NW, 1 NE, 2 SE, 3 SW at least `margin` cells from its walls."""
    top = (1, mr - 1) if room in (0, 1) else (mr + 1, rows - 2)
    side = (1, mc - 1) if room in (0, 3) else (mc + 1, cols - 2)
    m_r = min(margin, (top[1] - top[0]) // 2)
    m_c = min(margin, (side[1] - side[0]) // 2)
    return [
        (r, c)
        for r in range(top[0] + m_r, top[1] - m_r + 1)
        for c in range(side[0] + m_c, side[1] - m_c + 1)
    ]


def layout(
    rows: int, cols: int | None = None, agents: int = 4, seed: int = 0, open_: bool = False
) -> Layout:
    """The deterministic layout for these arguments (`open_`: no interior walls, no hidden)."""
    cols = rows if cols is None else cols
    if min(rows, cols) < MIN_SIDE:
        raise ValueError(f"a {rows}x{cols} grid is too small; both sides must be {MIN_SIDE}+")
    if agents < 1:
        raise ValueError("a team needs at least one agent")
    rng = random.Random(f"scalegen-{rows}x{cols}-{agents}-{seed}-{'open' if open_ else 'rooms'}")
    walls = {(r, c) for r in range(rows) for c in range(cols) if r in (0, rows - 1)}
    walls |= {(r, c) for r in range(rows) for c in (0, cols - 1)}
    mr, mc, arms = _arms(rows, cols)
    gaps: list[Cell] = []
    hidden: list[Hidden] = []
    if not open_:
        walls.add((mr, mc))
        for arm in arms:
            arm_gaps = _gap_cells(arm, rng)
            walls |= set(arm) - set(arm_gaps)
            gaps += arm_gaps
            hidden += _hide(arm_gaps, rng)
    team = _team(rows, cols, mr, mc, agents, walls, rng)
    return Layout(rows, cols, frozenset(walls), tuple(gaps), tuple(hidden), team)


def _team(
    rows: int, cols: int, mr: int, mc: int, count: int, walls: set[Cell], rng: random.Random
) -> tuple[AgentPlan, ...]:
    """Fliers and walkers in turn, agent k starting in room k mod 4 and patrolling from its
    own room to another; no two agents share a start."""
    team: list[AgentPlan] = []
    taken: set[Cell] = set()
    margin = max(1, min(rows, cols) // 16)
    for k in range(count):
        flier = k % 2 == 0
        room = k % 4
        other = rng.choice([r for r in range(4) if r != room])
        here = [c for c in _room_cells(rows, cols, mr, mc, room, margin) if c not in taken]
        start = rng.choice(here)
        taken.add(start)
        a = rng.choice([c for c in here if c != start])
        b = rng.choice(_room_cells(rows, cols, mr, mc, other, margin))
        name = f"{'quad' if flier else 'digit'}{k // 2 + 1}"
        heading = None
        if not flier:
            free_ahead = [h for h, (dr, dc) in STEPS.items()
                          if (start[0] + dr, start[1] + dc) not in walls]  # fmt: skip
            heading = rng.choice(free_ahead)
        team.append(AgentPlan(name, flier, start, (a, b), heading))
    return tuple(team)


def _cell(c: Cell) -> str:
    return f"[{c[0]}, {c[1]}]"


def scenario_yaml(lay: Layout, name: str) -> str:
    """The scenario file (the format of scenarios/door.yaml), cells written as [row, col]."""
    kinds = "open grid" if not lay.gaps else "four rooms"
    lines = [
        f"# Generated by bench/scalegen.py: {lay.rows}x{lay.cols} {kinds}, "
        f"{len(lay.agents)} agents, {len(lay.hidden)} hidden obstacles.",
        f"name: {name}",
        "grid:",
        "  map: |",
        *(f"    {row}" for row in _plain_map(lay).splitlines()),
        "  cell_size: 1.0",
        "obstacle_types:",
        "  door:      {action: push,  resolve_at: self}        # opened from the door cell itself",
        "  uncertain: {action: sense, resolve_at: neighbours}  # sensed from a free neighbour",
    ]
    if lay.hidden:
        lines.append("hidden:")
    for h in lay.hidden:
        extra = "" if h.traversable is None else f", traversable: {str(h.traversable).lower()}"
        lines.append(f"  - {{cell: {_cell(h.cell)}, type: {h.kind}{extra}}}")
    lines.append("agents:")
    for a in lay.agents:
        lines.append(f"  {a.name}:")
        if a.flier:
            lines += ["    capabilities: [fly, sense]", "    motion: omni"]
        else:
            lines += ["    capabilities: [push, grab]", "    motion: heading"]
        lines.append(f"    start: {_cell(a.start)}")
        if a.heading is not None:
            lines.append(f"    heading: {a.heading}")
        lines.append(f"    patrol: [{_cell(a.patrol[0])}, {_cell(a.patrol[1])}]")
    return "\n".join(lines) + "\n"


def _plain_map(lay: Layout) -> str:
    return "\n".join(
        "".join("#" if (r, c) in lay.walls else "." for c in range(lay.cols))
        for r in range(lay.rows)
    )


def scenario_name(rows: int, cols: int, agents: int, seed: int, open_: bool) -> str:
    return f"scale_{rows}x{cols}_{agents}a_{'open' if open_ else 'rooms'}_s{seed}"


def scenario(
    rows: int, cols: int | None = None, agents: int = 4, seed: int = 0, open_: bool = False
) -> str:
    """The scenario YAML text for these arguments; the same arguments give the same bytes."""
    cols = rows if cols is None else cols
    lay = layout(rows, cols, agents, seed, open_)
    return scenario_yaml(lay, scenario_name(rows, cols, agents, seed, open_))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("size", type=int, help=f"grid side N ({MIN_SIDE} or more), outer wall included")
    p.add_argument("--cols", type=int, help="a different number of columns (default N)")
    p.add_argument("--agents", type=int, default=4, help="team size (default 4)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--open", action="store_true", help="no interior walls, no hidden obstacles")
    p.add_argument("--show", action="store_true", help="print the map instead of the YAML")
    p.add_argument("-o", "--output", type=Path, help="write here instead of stdout")
    args = p.parse_args(argv)
    try:
        lay = layout(args.size, args.cols, args.agents, args.seed, args.open)
    except ValueError as e:
        p.error(str(e))
    cols = args.cols or args.size
    name = scenario_name(args.size, cols, args.agents, args.seed, args.open)
    text = lay.picture() + "\n" if args.show else scenario_yaml(lay, name)
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
