"""Random small grid-motion specs in structured slugs, with integer variables.

A robot at (x, y) on a grid of `cols` × `rows` cells moves one cell N/E/S/W per step or stays,
avoids walls, and visits one or two goal cells infinitely often. The environment is one of: a
door that blocks one cell while it is closed (perhaps promised to open infinitely often), an
obstacle moving along one row (perhaps promised to return to its first column infinitely
often), or nothing at all (a spec without inputs). Column and row counts are drawn from 1-6,
so most ranges are not a power of two (`x: 0...4` takes 3 bits, of which 5..7 are outside
the range): the limit constraints SLUGS's compiler adds are part of every game, and the
oracle solves the compiled slugsin at bit level, out-of-range states included.

At most MAX_BITS bits per spec keep the explicit oracle's truth tables (2^(2·bits)
transitions) small.
"""

from __future__ import annotations

import random

from teamsynth.slugs.integers import bit_count

MAX_BITS = 9
ENVIRONMENTS = ("door", "obstacle", "none")
NEXT = "'"


def _cell(col: int, row: int, two_d: bool, prime: str = "") -> str:
    """The robot is at (col, row); `prime="'"` says it of the next state."""
    at_x = f"x{prime} = {col}"
    return f"({at_x} & y{prime} = {row})" if two_d else at_x


def _moves(x: str, y: str | None) -> str:
    """Stay, or one step along one axis (never both at once)."""
    step_x = f"({x}' = {x} + 1 | {x}' + 1 = {x})"
    if y is None:
        return f"{x}' = {x} | {step_x}"
    step_y = f"({y}' = {y} + 1 | {y}' + 1 = {y})"
    return f"({x}' = {x} & {y}' = {y}) | ({step_x} & {y}' = {y}) | ({x}' = {x} & {step_y})"


def random_motion_spec(rng: random.Random) -> str:
    """Structured slugs text of one grid-motion game (module docstring)."""
    while True:
        cols, rows = rng.randint(2, 6), rng.randint(1, 3)
        env = rng.choice(ENVIRONMENTS)
        bits = bit_count(0, cols - 1) + (bit_count(0, rows - 1) if rows > 1 else 0)
        bits += {"door": 1, "obstacle": bit_count(0, cols - 1), "none": 0}[env]
        if bits <= MAX_BITS:
            break
    two_d = rows > 1
    cells = [(c, r) for c in range(cols) for r in range(rows)]
    rng.shuffle(cells)
    start, *others = cells
    walls = others[: rng.randint(0, min(2, len(others) - 1))]
    free = [c for c in others if c not in walls] or [start]
    goals = rng.sample(free, min(len(free), rng.randint(1, 2)))
    sections: dict[str, list[str]] = {k: [] for k in (
        "INPUT", "OUTPUT", "ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS",
        "ENV_LIVENESS", "SYS_LIVENESS")}  # fmt: skip
    sections["OUTPUT"].append(f"x: 0...{cols - 1}")
    if two_d:
        sections["OUTPUT"].append(f"y: 0...{rows - 1}")
    if rng.random() < 0.8:
        sections["SYS_INIT"].append(_cell(*start, two_d))
    sections["SYS_TRANS"].append(_moves("x", "y" if two_d else None))
    sections["SYS_TRANS"] += [f"!{_cell(*w, two_d, NEXT)}" for w in walls]
    if env == "door":
        door = rng.choice(free)
        sections["INPUT"].append("open")
        sections["SYS_TRANS"].append(f"!open' -> !{_cell(*door, two_d, NEXT)}")
        if rng.random() < 0.5:  # the door may not shut on the robot standing in it
            sections["ENV_TRANS"].append(f"{_cell(*door, two_d)} -> open'")
        if rng.random() < 0.6:
            sections["ENV_LIVENESS"].append("open")
    elif env == "obstacle":
        row = rng.randrange(rows)
        sections["INPUT"].append(f"ox: 0...{cols - 1}")
        sections["ENV_INIT"].append(f"ox = {rng.randrange(cols)}")
        sections["ENV_TRANS"].append("ox' = ox | ox' = ox + 1 | ox' + 1 = ox")
        on_row = f" & y = {row}" if two_d else ""
        next_on_row = f" & y' = {row}" if two_d else ""
        sections["SYS_TRANS"].append(f"!(x' = ox'{next_on_row})")
        if rng.random() < 0.5:  # the obstacle does not run into the robot
            sections["ENV_TRANS"].append(f"!(ox' = x{on_row})")
        if rng.random() < 0.6:
            sections["ENV_LIVENESS"].append(f"ox = {rng.randrange(cols)}")
    sections["SYS_LIVENESS"] += [_cell(*g, two_d) for g in goals]
    lines = []
    for name, body in sections.items():
        lines += [f"[{name}]", *body, ""]
    return "\n".join(lines)
