"""A benchmark family: a robot patrolling two corners of an N×N grid, as slugsin text.

The robot (outputs `x`, `y`) moves one cell N/E/S/W per step or stays, never into a wall or a
static obstacle, and must visit the corners (0, 0) and (N-1, N-1) infinitely often. From N = 8
on, three vertical walls with two-cell gaps at alternating ends make the route a serpentine, so
the game's fixpoints need more iterations as N grows; a few static obstacles are scattered by a
seeded generator that never disconnects the free cells.

With `moving=True` a moving obstacle (inputs `ox`, `oy`) is the environment: it starts at its
home (N-1, 0), moves like the robot, never into a wall or onto the robot's cell, and returns
home infinitely often (ENV_LIVENESS) so it cannot block a gap for ever. The robot must never
share a cell with it after a step (it sees the obstacle's move first: a Mealy controller).

Integers are bit-encoded as SLUGS's structured-slugs compiler does: `x@0.0.MAX`, `x@1`, …,
least significant bit first, with a range constraint when N is not a power of two.

    python bench/gridgen.py 16 --moving -o /tmp/grid16.slugsin
    python bench/gridgen.py 16 --show
"""

from __future__ import annotations

import argparse
import random
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

Cell = tuple[int, int]  # (x, y): column, row


@dataclass(frozen=True)
class Layout:
    """The map of one instance: wall segments, static obstacles, the two goals, the home."""

    n: int
    #: vertical wall segments (column, first row, last row)
    walls: tuple[tuple[int, int, int], ...]
    obstacles: tuple[Cell, ...]
    goals: tuple[Cell, Cell]
    home: Cell

    def blocked(self, cell: Cell) -> bool:
        x, y = cell
        return cell in self.obstacles or any(x == c and lo <= y <= hi for c, lo, hi in self.walls)

    def free_cells(self) -> list[Cell]:
        return [(x, y) for y in range(self.n) for x in range(self.n) if not self.blocked((x, y))]

    def picture(self) -> str:
        """Row 0 at the bottom; '#' wall or obstacle, 'A'/'B' goals, 'H' the obstacle's home."""
        marks = {self.goals[0]: "A", self.goals[1]: "B", self.home: "H"}
        rows = []
        for y in reversed(range(self.n)):
            row = "".join(
                "#" if self.blocked((x, y)) else marks.get((x, y), ".") for x in range(self.n)
            )
            rows.append(row)
        return "\n".join(rows)


def _connected(n: int, blocked: set[Cell]) -> bool:
    free = {(x, y) for x in range(n) for y in range(n)} - blocked
    if not free:
        return False
    start = next(iter(sorted(free)))
    seen = {start}
    todo = deque([start])
    while todo:
        x, y = todo.popleft()
        for c in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if c in free and c not in seen:
                seen.add(c)
                todo.append(c)
    return seen == free


def layout(n: int, seed: int = 0, obstacles: int | None = None) -> Layout:
    """The deterministic map for size n (n >= 3); `obstacles` defaults to n // 4."""
    if n < 3:
        raise ValueError(f"grid size {n} is too small; use 3 or more")
    walls: list[tuple[int, int, int]] = []
    if n >= 8:
        for k, column in enumerate((n // 4, n // 2, 3 * n // 4)):
            # gaps of two cells, at the top for walls 0 and 2, at the bottom for wall 1
            walls.append((column, 0, n - 3) if k % 2 == 0 else (column, 2, n - 1))
    goals = ((0, 0), (n - 1, n - 1))
    home = (n - 1, 0)
    base = Layout(n, tuple(walls), (), goals, home)
    keep = {goals[0], goals[1], home}
    rng = random.Random(f"gridgen-{n}-{seed}")
    placed: list[Cell] = []
    want = n // 4 if obstacles is None else obstacles
    blocked = {c for c in ((x, y) for x in range(n) for y in range(n)) if base.blocked(c)}
    for _ in range(50 * max(want, 1)):
        if len(placed) >= want:
            break
        cell = (rng.randrange(n), rng.randrange(n))
        # keep goals, home and their neighbours clear, and every free cell reachable
        near = any(abs(cell[0] - k[0]) + abs(cell[1] - k[1]) <= 1 for k in keep)
        if cell in blocked or near or not _connected(n, blocked | {cell}):
            continue
        blocked.add(cell)
        placed.append(cell)
    return Layout(n, tuple(walls), tuple(sorted(placed)), goals, home)


# --- slugsin formulas (prefix notation), with constants folded ---------------------------------


def _and(*fs: str) -> str:
    fs = tuple(f for f in fs if f != "1")
    if "0" in fs:
        return "0"
    if not fs:
        return "1"
    out = fs[-1]
    for f in reversed(fs[:-1]):
        out = f"& {f} {out}"
    return out


def _or(*fs: str) -> str:
    fs = tuple(f for f in fs if f != "0")
    if "1" in fs:
        return "1"
    if not fs:
        return "0"
    out = fs[-1]
    for f in reversed(fs[:-1]):
        out = f"| {f} {out}"
    return out


def _not(f: str) -> str:
    return {"0": "1", "1": "0"}.get(f, f"! {f}")


def bit_names(name: str, low: int, high: int) -> list[str]:
    """SLUGS's bit variables for `name: low...high`, least significant first."""
    count = (high - low).bit_length()
    return [f"{name}@{i}.{low}.{high}" if i == 0 else f"{name}@{i}" for i in range(count)]


def _primed(bits: list[str], primed: bool) -> list[str]:
    return [b + "'" for b in bits] if primed else bits


def equals_const(bits: list[str], value: int) -> str:
    return _and(*(b if value >> i & 1 else _not(b) for i, b in enumerate(bits)))


def equals(a: list[str], b: list[str]) -> str:
    return _and(*(f"! ^ {p} {q}" for p, q in zip(a, b, strict=True)))


def successor(a: list[str], b: list[str]) -> str:
    """b = a + 1 (and a is not all ones, so no wrap-around)."""
    terms = []
    for i, (p, q) in enumerate(zip(a, b, strict=True)):
        carry = _and(*a[:i])
        terms.append(f"! ^ {q} {_not(p)}" if carry == "1" else f"! ^ {q} ^ {p} {carry}")
    terms.append(_not(_and(*a)))
    return _and(*terms)


def at_most(bits: list[str], value: int) -> str:
    """code(bits) <= value, decided from the most significant bit down."""
    if value >= (1 << len(bits)) - 1:
        return "1"
    out = "1"
    for i, b in enumerate(bits):  # built from the least significant bit up
        out = _or(_not(b), out) if value >> i & 1 else _and(_not(b), out)
    return out


def at_least(bits: list[str], value: int) -> str:
    if value <= 0:
        return "1"
    out = "1"
    for i, b in enumerate(bits):
        out = _and(b, out) if value >> i & 1 else _or(b, out)
    return out


def _step(x: list[str], y: list[str], xp: list[str], yp: list[str]) -> str:
    """One N/E/S/W move or a stay."""
    same_x, same_y = equals(xp, x), equals(yp, y)
    return _or(
        _and(same_x, same_y),
        _and(same_y, _or(successor(x, xp), successor(xp, x))),
        _and(same_x, _or(successor(y, yp), successor(yp, y))),
    )


def _blocked_clauses(lay: Layout, x: list[str], y: list[str]) -> list[str]:
    """One clause per wall segment and static obstacle: the position is not on it."""
    out = []
    for column, lo, hi in lay.walls:
        out.append(_not(_and(equals_const(x, column), at_least(y, lo), at_most(y, hi))))
    for ox, oy in lay.obstacles:
        out.append(_not(_and(equals_const(x, ox), equals_const(y, oy))))
    return out


def grid_spec(n: int, moving: bool = True, seed: int = 0, obstacles: int | None = None) -> str:
    """The slugsin text of the size-n instance."""
    lay = layout(n, seed, obstacles)
    x, y = bit_names("x", 0, n - 1), bit_names("y", 0, n - 1)
    ox, oy = bit_names("ox", 0, n - 1), bit_names("oy", 0, n - 1)
    xp, yp, oxp, oyp = (_primed(v, True) for v in (x, y, ox, oy))
    limit = at_most  # the range constraint when n is not a power of two
    (ax, ay), (bx, by) = lay.goals
    hx, hy = lay.home

    sys_init = [equals_const(x, 0), equals_const(y, 0)]
    sys_trans = [limit(xp, n - 1), limit(yp, n - 1), _step(x, y, xp, yp)]
    sys_trans += _blocked_clauses(lay, xp, yp)
    env_init: list[str] = []
    env_trans: list[str] = []
    env_live: list[str] = []
    if moving:
        env_init = [equals_const(ox, hx), equals_const(oy, hy)]
        env_trans = [limit(oxp, n - 1), limit(oyp, n - 1), _step(ox, oy, oxp, oyp)]
        env_trans += _blocked_clauses(lay, oxp, oyp)
        env_trans.append(_not(_and(equals(oxp, x), equals(oyp, y))))
        sys_trans.append(_not(_and(equals(xp, oxp), equals(yp, oyp))))
        env_live = [_and(equals_const(oxp, hx), equals_const(oyp, hy))]
    sys_live = [
        _and(equals_const(xp, ax), equals_const(yp, ay)),
        _and(equals_const(xp, bx), equals_const(yp, by)),
    ]

    def section(name: str, lines: list[str]) -> list[str]:
        return [f"[{name}]", *(line for line in lines if line != "1"), ""]

    kind = "a moving obstacle" if moving else "static obstacles only"
    text = [
        f"# gridgen: {n}x{n} grid, patrol (0,0) <-> ({n - 1},{n - 1}), {kind}, seed {seed}",
        *(f"# {row}" for row in lay.picture().splitlines()),
        "",
    ]
    text += section("INPUT", ox + oy if moving else [])
    text += section("OUTPUT", x + y)
    text += section("ENV_INIT", env_init)
    text += section("SYS_INIT", sys_init)
    text += section("ENV_TRANS", env_trans)
    text += section("SYS_TRANS", sys_trans)
    text += section("ENV_LIVENESS", env_live)
    text += section("SYS_LIVENESS", sys_live)
    return "\n".join(text)


def spec_name(n: int, moving: bool) -> str:
    return f"grid_{n}x{n}_{'moving' if moving else 'static'}"


def write_family(
    directory: Path, sizes: list[int], moving: bool = True, seed: int = 0
) -> list[Path]:
    """Write one slugsin file per size into `directory`; returns their paths."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for n in sizes:
        path = directory / f"{spec_name(n, moving)}.slugsin"
        path.write_text(grid_spec(n, moving, seed))
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("size", type=int, help="grid side N (3 or more)")
    p.add_argument("--moving", action="store_true", help="add the moving obstacle")
    p.add_argument("--seed", type=int, default=0, help="seed for the static obstacles")
    p.add_argument("--show", action="store_true", help="print the map instead of the spec")
    p.add_argument("-o", "--output", type=Path, help="write here instead of stdout")
    args = p.parse_args(argv)
    if args.show:
        sys.stdout.write(layout(args.size, args.seed).picture() + "\n")
        return 0
    text = grid_spec(args.size, args.moving, args.seed)
    if args.output:
        args.output.write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
