"""Scenario families: seeded scenario YAML from a few parameters (`teamsynth generate`).

The map is an outer wall and a grid of rooms (`rooms`: bands down x bands across) cut by
interior walls one cell thick. Each wall between two rooms has several one-cell gaps, and
the gaps hold the hidden world: doors (pushed open from the door cell) and uncertain cells
(sensed from a neighbour; some turn out not traversable, `blocked`). Every wall keeps one gap
that ends up passable, and adjacent rooms share a wall, so every room stays reachable
whatever the team discovers. `interior_walls` more wall cells stand inside the rooms, each
with its eight neighbours free, so they never cut a room in two.

The team is `fliers` (`quadK`: omni, [fly, sense]) and `walkers` (`digitK`: heading,
[push, grab], a start heading whose cell ahead is free), in turn while both last; agent k
starts in room k mod the number of rooms (rooms in a snake order: the top band left to
right, the next right to left, ...) and patrols (or visits) a cell of its own room and one of
another. `open` draws no interior walls and no hidden obstacles (the rooms still place the
team). Everything is drawn from one seeded generator: the same parameters give the same
bytes, on every run and machine.

The bench's four-room family (bench/scalegen.py) is the 2x2 case with the default counts.
"""

from __future__ import annotations

import math
import random
from dataclasses import astuple, dataclass, fields
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from teamsynth.scenario.model import Scenario

Cell = tuple[int, int]  # (row, col); row 0 is north
#: heading letter -> (row, col) step
STEPS = {"N": (-1, 0), "E": (0, 1), "S": (1, 0), "W": (0, -1)}
#: a room is at least this many cells across each way (a walker's U-turn needs two)
MIN_ROOM = 2
#: one gap per this many cells of a wall (at least two where they fit), unless `gaps` says
CELLS_PER_GAP = 6
OBJECTIVES = ("patrol", "visit")
OTHERS = ("ignore", "observe")
_NUMBERS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


@dataclass(frozen=True)
class Family:
    """The parameters of one generated scenario. `gaps` None: one per CELLS_PER_GAP cells of
    a wall, at least two; `doors`, `uncertain` and `blocked` all None: each gap draws a door,
    an uncertain cell (half of them blocked) or nothing; else exactly that many of each."""

    rows: int
    cols: int
    rooms: tuple[int, int] = (2, 2)
    open: bool = False
    gaps: int | None = None
    doors: int | None = None
    uncertain: int | None = None
    blocked: int | None = None
    interior_walls: int = 0
    fliers: int = 2
    walkers: int = 2
    objective: str = "patrol"
    others: str = "ignore"
    seed: int = 0

    def key(self) -> str:
        """Every parameter, in one line: the generator's seed and the default name's source."""
        return "-".join(f"{f.name}={v}" for f, v in zip(fields(self), astuple(self), strict=True))

    def default_name(self) -> str:
        kind = "open" if self.open else f"{self.rooms[0]}x{self.rooms[1]}rooms"
        return f"gen_{self.rows}x{self.cols}_{kind}_{self.fliers}f{self.walkers}w_s{self.seed}"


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
    rooms: int = 4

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


@dataclass(frozen=True)
class Room:
    top: tuple[int, int]  # first and last row
    side: tuple[int, int]  # first and last column

    def cells(self, margin: int) -> list[Cell]:
        """Cells at least `margin` from the room's walls (less where the room is narrow)."""
        m_r = min(margin, (self.top[1] - self.top[0]) // 2)
        m_c = min(margin, (self.side[1] - self.side[0]) // 2)
        return [
            (r, c)
            for r in range(self.top[0] + m_r, self.top[1] - m_r + 1)
            for c in range(self.side[0] + m_c, self.side[1] - m_c + 1)
        ]

    def __contains__(self, cell: Cell) -> bool:
        return self.top[0] <= cell[0] <= self.top[1] and self.side[0] <= cell[1] <= self.side[1]


def wall_lines(size: int, bands: int) -> list[int]:
    """The rows (or columns) of the interior walls that cut `size` cells into `bands`."""
    return [i * size // bands for i in range(1, bands)]


def _bands(size: int, bands: int) -> list[tuple[int, int]]:
    cuts = [0, *wall_lines(size, bands), size - 1]
    return [(a + 1, b - 1) for a, b in zip(cuts, cuts[1:], strict=False)]


def rooms_of(rows: int, cols: int, rooms: tuple[int, int]) -> list[Room]:
    """The rooms in snake order (top band left to right, the next right to left, ...)."""
    out = []
    for i, top in enumerate(_bands(rows, rooms[0])):
        sides = _bands(cols, rooms[1])
        out += [Room(top, side) for side in (sides if i % 2 == 0 else reversed(sides))]
    return out


def room_walls(rows: int, cols: int, rooms: tuple[int, int]) -> list[list[Cell]]:
    """Each wall between two adjacent rooms, as its cells, clockwise around the centre from
    north (so the 2x2 grid's are its north, east, south and west arms)."""
    segments = []
    for top in _bands(rows, rooms[0]):
        for c in wall_lines(cols, rooms[1]):
            segments.append([(r, c) for r in range(top[0], top[1] + 1)])
    for side in _bands(cols, rooms[1]):
        for r in wall_lines(rows, rooms[0]):
            segments.append([(r, c) for c in range(side[0], side[1] + 1)])
    centre = ((rows - 1) / 2, (cols - 1) / 2)

    def clockwise(segment: list[Cell]) -> tuple[float, float]:
        dr = (segment[0][0] + segment[-1][0]) / 2 - centre[0]
        dc = (segment[0][1] + segment[-1][1]) / 2 - centre[1]
        return (math.atan2(dc, -dr) % (2 * math.pi), math.hypot(dr, dc))

    return sorted(segments, key=clockwise)


def layout(family: Family, rng: random.Random | None = None) -> Layout:
    """The deterministic layout of `family` (drawn from `rng`, by default seeded from every
    parameter); a ValueError says which parameter cannot be met."""
    _check(family)
    rng = rng or random.Random(f"teamsynth-generate-{family.key()}")
    rows, cols = family.rows, family.cols
    walls = {(r, c) for r in range(rows) for c in range(cols) if r in (0, rows - 1)}
    walls |= {(r, c) for r in range(rows) for c in (0, cols - 1)}
    segments = room_walls(rows, cols, family.rooms)
    gaps: list[Cell] = []
    hidden: list[Hidden] = []
    if not family.open:
        walls |= {(r, c) for r in wall_lines(rows, family.rooms[0])
                  for c in wall_lines(cols, family.rooms[1])}  # fmt: skip
        kept: list[Cell] = []
        counted = family.doors is not None or family.uncertain is not None
        for segment in segments:
            segment_gaps = _gap_cells(segment, family.gaps, rng)
            walls |= set(segment) - set(segment_gaps)
            gaps += segment_gaps
            if counted:
                kept.append(rng.choice(segment_gaps))
            else:
                hidden += _hide(segment_gaps, rng)
        if counted:
            hidden = _hide_counted(gaps, kept, family, rng)
    rooms = rooms_of(rows, cols, family.rooms)
    walls |= _interior_walls(family.interior_walls, rooms, walls, rng)
    team = _team(family, rooms, walls, rng)
    return Layout(rows, cols, frozenset(walls), tuple(gaps), tuple(hidden), team, len(rooms))


def _check(f: Family) -> None:
    if min(f.rooms) < 1:
        raise ValueError(f"rooms must be at least 1x1, got {f.rooms[0]}x{f.rooms[1]}")
    for size, bands, what in ((f.rows, f.rooms[0], "rows"), (f.cols, f.rooms[1], "columns")):
        if min(b - a + 1 for a, b in _bands(size, bands)) < MIN_ROOM:
            need = bands * (MIN_ROOM + 1) + 1
            raise ValueError(
                f"a {f.rows}x{f.cols} grid is too small for {f.rooms[0]}x{f.rooms[1]} rooms; "
                f"{bands} rooms across {size} {what} need {need}+ {what}"
            )
    if f.fliers < 0 or f.walkers < 0 or f.fliers + f.walkers < 1:
        raise ValueError("a team needs at least one agent (fliers + walkers)")
    for name in ("gaps", "doors", "uncertain", "blocked", "interior_walls"):
        value = getattr(f, name)
        if value is not None and value < (1 if name == "gaps" else 0):
            raise ValueError(f"{name} must be at least {1 if name == 'gaps' else 0}, got {value}")
    if f.open and (f.doors or f.uncertain or f.blocked):
        raise ValueError("an open grid has no gaps to hide doors or uncertain cells in")
    if f.blocked and f.blocked > (f.uncertain or 0):
        raise ValueError(f"blocked ({f.blocked}) counts uncertain cells: at most {f.uncertain}")
    if f.objective not in OBJECTIVES:
        raise ValueError(f"unknown objective '{f.objective}'; objectives are: patrol, visit")
    if f.others not in OTHERS:
        raise ValueError(f"unknown others '{f.others}'; settings are: {', '.join(OTHERS)}")


def _gap_cells(segment: list[Cell], gaps: int | None, rng: random.Random) -> list[Cell]:
    """Several cells of `segment`, no two adjacent (as many as fit on a short wall)."""
    want = max(2, len(segment) // CELLS_PER_GAP) if gaps is None else gaps
    chosen: list[Cell] = []
    for cell in rng.sample(segment, len(segment)):
        if len(chosen) == want:
            break
        if all(abs(cell[0] - g[0]) + abs(cell[1] - g[1]) > 1 for g in chosen):
            chosen.append(cell)
    return sorted(chosen)


def _hide(segment_gaps: list[Cell], rng: random.Random) -> list[Hidden]:
    """A door or an uncertain cell (or nothing) in each gap; the first gap drawn stays
    passable in the end, so the wall is never closed for good."""
    out = []
    for i, cell in enumerate(rng.sample(segment_gaps, len(segment_gaps))):
        kind = rng.choice(("door", "uncertain", "free"))
        if kind == "door":
            out.append(Hidden(cell, "door"))
        elif kind == "uncertain":
            out.append(Hidden(cell, "uncertain", i == 0 or rng.random() < 0.5))
    return out


def _hide_counted(
    gaps: list[Cell], kept: list[Cell], f: Family, rng: random.Random
) -> list[Hidden]:
    """Exactly `doors` doors and `uncertain` uncertain cells in the gaps, `blocked` of the
    uncertain ones not traversable, never a wall's kept gap."""
    doors, uncertain, blocked = f.doors or 0, f.uncertain or 0, f.blocked or 0
    if doors + uncertain > len(gaps):
        raise ValueError(
            f"{doors} doors and {uncertain} uncertain cells need {doors + uncertain} gaps; "
            f"the walls have {len(gaps)} (raise gaps)"
        )
    order = rng.sample(gaps, len(gaps))
    # uncertain cells first from the gaps that may close, so that `blocked` of them can
    closable = [g for g in order if g not in kept] + [g for g in order if g in kept]
    chosen_uncertain = closable[:uncertain]
    can_block = [g for g in chosen_uncertain if g not in kept]
    if blocked > len(can_block):
        raise ValueError(
            f"only {len(can_block)} uncertain cells can be blocked with every room still "
            f"reachable (each wall keeps one passable gap); asked for {blocked}"
        )
    closed = set(rng.sample(can_block, blocked))
    chosen_doors = [g for g in order if g not in chosen_uncertain][:doors]
    out = [Hidden(g, "door") for g in chosen_doors]
    out += [Hidden(g, "uncertain", g not in closed) for g in chosen_uncertain]
    return sorted(out, key=lambda h: h.cell)


def _interior_walls(
    count: int, rooms: list[Room], walls: set[Cell], rng: random.Random
) -> set[Cell]:
    """`count` wall cells inside rooms, each with its eight neighbours free: a room's free
    cells stay connected around it."""
    placed: set[Cell] = set()
    if count == 0:
        return placed
    inside = [c for room in rooms for c in room.cells(0)]
    for cell in rng.sample(inside, len(inside)):
        if len(placed) == count:
            break
        ring = [(cell[0] + dr, cell[1] + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1)]
        if not any(n in walls or n in placed for n in ring):
            placed.add(cell)
    if len(placed) < count:
        raise ValueError(
            f"only {len(placed)} interior walls fit with their neighbours free; asked for {count}"
        )
    return placed


def _team(
    f: Family, rooms: list[Room], walls: set[Cell], rng: random.Random
) -> tuple[AgentPlan, ...]:
    """Fliers and walkers in turn, agent k starting in room k mod the rooms and patrolling
    from its own room to another; no two agents share a start."""
    team: list[AgentPlan] = []
    taken: set[Cell] = set()
    margin = max(1, min(f.rows, f.cols) // 16)
    counts = {True: 0, False: 0}
    for k, flier in enumerate(_kinds(f.fliers, f.walkers)):
        room = k % len(rooms)
        others = [r for r in range(len(rooms)) if r != room] or [room]
        other = rng.choice(others)
        here = _free(rooms[room].cells(margin), walls, taken)
        if len(here) < 2:  # a small room's inner cells are taken: any of its cells will do
            here = _free(rooms[room].cells(0), walls, taken)
        if len(here) < 2:
            raise ValueError(f"room {room} has no two free cells left for agent {k + 1}")
        start = rng.choice(here)
        taken.add(start)
        a = rng.choice([c for c in here if c != start])
        there = _free(rooms[other].cells(margin), walls, {a})
        b = rng.choice(there or _free(rooms[other].cells(0), walls, {a}))
        counts[flier] += 1
        name = f"{'quad' if flier else 'digit'}{counts[flier]}"
        heading = None
        if not flier:
            free_ahead = [h for h, (dr, dc) in STEPS.items()
                          if (start[0] + dr, start[1] + dc) not in walls]  # fmt: skip
            heading = rng.choice(free_ahead)
        team.append(AgentPlan(name, flier, start, (a, b), heading))
    return tuple(team)


def _kinds(fliers: int, walkers: int) -> list[bool]:
    """True for a flier: flier, walker, flier, ... while both last, then the rest."""
    out = []
    for k in range(max(fliers, walkers)):
        out += [True] * (k < fliers) + [False] * (k < walkers)
    return out


def _free(cells: list[Cell], walls: set[Cell], taken: set[Cell]) -> list[Cell]:
    return [c for c in cells if c not in walls and c not in taken]


def _cell(c: Cell) -> str:
    return f"[{c[0]}, {c[1]}]"


def scenario_yaml(
    lay: Layout,
    name: str,
    origin: str = "teamsynth generate",
    objective: str = "patrol",
    others: str = "ignore",
) -> str:
    """The scenario file (the format of scenarios/door.yaml), cells written as [row, col]."""
    rooms = _NUMBERS[lay.rooms] if lay.rooms < len(_NUMBERS) else str(lay.rooms)
    kinds = "open grid" if not lay.gaps else f"{rooms} rooms"
    lines = [
        f"# Generated by {origin}: {lay.rows}x{lay.cols} {kinds}, "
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
        lines.append(f"    {objective}: [{_cell(a.patrol[0])}, {_cell(a.patrol[1])}]")
        if others != "ignore":
            lines.append(f"    others: {others}")
    return "\n".join(lines) + "\n"


def _plain_map(lay: Layout) -> str:
    return "\n".join(
        "".join("#" if (r, c) in lay.walls else "." for c in range(lay.cols))
        for r in range(lay.rows)
    )


def generate(family: Family, name: str | None = None) -> str:
    """The scenario YAML of `family`, checked as `teamsynth check` checks a file (a
    ValueError saying what is wrong otherwise); the same family gives the same bytes."""
    return generated(family, name)[0]


def generated(family: Family, name: str | None = None) -> tuple[str, Scenario]:
    """`generate`'s text and the scenario it reads as (the check's own reading)."""
    from teamsynth.errors import ScenarioError
    from teamsynth.scenario.load import parse_scenario

    name = name or family.default_name()
    lay = layout(family)
    text = scenario_yaml(lay, name, objective=family.objective, others=family.others)
    try:
        return text, parse_scenario(text, f"{name}.yaml")
    except ScenarioError as e:
        raise ValueError(f"the generated scenario does not pass check: {e}") from e
