"""Scenarios for the "scale" bench: four rooms on an N×N grid, hidden doors and uncertain
cells in the gaps between them, half the team fliers that sense, half walkers that push.

The generator is the library's (teamsynth.scenario.generate, `teamsynth generate`): this is
its 2x2-room family with the default counts, seeded and named as the bench has always named
its files, so the same arguments give the same bytes as before the generator moved. The
"open" variant has no interior walls and no hidden obstacles (the 200×200 case).

    python bench/scalegen.py 25 --agents 4 --seed 0 -o /tmp/s25.yaml
    python bench/scalegen.py 200 --agents 2 --open --show
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

from teamsynth.scenario.generate import Family, Layout, scenario_yaml
from teamsynth.scenario.generate import layout as family_layout

#: the smallest side with rooms at least two cells wide (a walker's U-turn needs two)
MIN_SIDE = 7


def family(rows: int, cols: int, agents: int, seed: int, open_: bool) -> Family:
    """The library family of these arguments: alternate fliers and walkers, a flier first."""
    return Family(rows, cols, open=open_, fliers=(agents + 1) // 2, walkers=agents // 2, seed=seed)


def layout(
    rows: int, cols: int | None = None, agents: int = 4, seed: int = 0, open_: bool = False
) -> Layout:
    """The deterministic layout for these arguments (`open_`: no interior walls, no hidden)."""
    cols = rows if cols is None else cols
    if agents < 1:
        raise ValueError("a team needs at least one agent")
    # the bench's own seed string, kept so that its files keep their bytes
    rng = random.Random(f"scalegen-{rows}x{cols}-{agents}-{seed}-{'open' if open_ else 'rooms'}")
    return family_layout(family(rows, cols, agents, seed, open_), rng)


def scenario_name(rows: int, cols: int, agents: int, seed: int, open_: bool) -> str:
    return f"scale_{rows}x{cols}_{agents}a_{'open' if open_ else 'rooms'}_s{seed}"


def scenario(
    rows: int, cols: int | None = None, agents: int = 4, seed: int = 0, open_: bool = False
) -> str:
    """The scenario YAML text for these arguments; the same arguments give the same bytes."""
    cols = rows if cols is None else cols
    lay = layout(rows, cols, agents, seed, open_)
    name = scenario_name(rows, cols, agents, seed, open_)
    return scenario_yaml(lay, name, origin="bench/scalegen.py")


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
    cols = args.cols or args.size
    try:
        lay = layout(args.size, cols, args.agents, args.seed, args.open)
    except ValueError as e:
        p.error(str(e))
    name = scenario_name(args.size, cols, args.agents, args.seed, args.open)
    text = lay.picture() + "\n" if args.show else scenario_yaml(lay, name, "bench/scalegen.py")
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
