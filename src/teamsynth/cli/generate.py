"""The generate command: a scenario file of a seeded family (teamsynth.scenario.generate)."""

from __future__ import annotations

import re
from pathlib import Path

import click

from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import path_option
from teamsynth.errors import TeamsynthError
from teamsynth.io import check_outputs, write_atomically

_ROOMS = re.compile(r"(\d+)x(\d+)\Z")


def parse_rooms(text: str) -> tuple[int, int]:
    """'2x3' -> (2, 3): bands of rooms down, then across."""
    match = _ROOMS.match(text.strip())
    if not match:
        raise TeamsynthError(f"--rooms must be DOWNxACROSS, e.g. 2x2, not {text!r}")
    return int(match[1]), int(match[2])


@click.command()
@click.argument("size", type=int)
@click.option("--cols", type=int, help="A different number of columns (default SIZE).")
@click.option(
    "--rooms", default="2x2", show_default=True, help="Rooms DOWNxACROSS, cut by interior walls."
)
@click.option("--open", "open_", is_flag=True, help="No interior walls, no hidden obstacles.")
@click.option(
    "--gaps", type=int, help="Gaps in each wall between rooms (default: one per 6 cells, 2+)."
)
@click.option("--doors", type=int, help="Hidden doors in the gaps (default: drawn per gap).")
@click.option("--uncertain", type=int, help="Uncertain cells in the gaps (default: per gap).")
@click.option(
    "--blocked", type=int, help="How many of the uncertain cells turn out not traversable."
)
@click.option(
    "--interior-walls", type=int, default=0, show_default=True, help="Wall cells inside rooms."
)
@click.option("--fliers", type=int, default=2, show_default=True, help="Omni agents that sense.")
@click.option("--walkers", type=int, default=2, show_default=True, help="Heading agents that push.")
@click.option(
    "--objective",
    type=click.Choice(["patrol", "visit"]),
    default="patrol",
    show_default=True,
    help="Each agent's objective, between a cell of its room and one of another.",
)
@click.option(
    "--others",
    type=click.Choice(["ignore", "observe"]),
    default="ignore",
    show_default=True,
    help="Every agent's teammate model.",
)
@click.option(
    "--seed", type=int, default=0, show_default=True, help="The same seed, the same file."
)
@click.option("--name", help="The scenario's name (default from the parameters).")
@click.option("--show", is_flag=True, help="Print the map (hidden obstacles marked), not YAML.")
@path_option("-o", "--output", help="Write the scenario here (default stdout).")
@reports_errors
def generate(
    size: int,
    cols: int | None,
    rooms: str,
    open_: bool,
    gaps: int | None,
    doors: int | None,
    uncertain: int | None,
    blocked: int | None,
    interior_walls: int,
    fliers: int,
    walkers: int,
    objective: str,
    others: str,
    seed: int,
    name: str | None,
    show: bool,
    output: str | None,
) -> None:
    """Write a scenario of SIZE x SIZE cells: rooms, hidden doors and uncertain cells in the
    gaps between them, a team of fliers and walkers, every choice drawn from --seed. Every
    file passes `teamsynth check`.

    Example: teamsynth generate 15 --rooms 2x2 --fliers 2 --walkers 2 --seed 3 -o s.yaml
    """
    from teamsynth.scenario.generate import Family, generate, layout

    family = Family(
        size, cols or size, parse_rooms(rooms), open_, gaps, doors, uncertain, blocked,
        interior_walls, fliers, walkers, objective, others, seed,
    )  # fmt: skip
    check_outputs({"--output": output})
    try:
        text = layout(family).picture() + "\n" if show else generate(family, name)
    except ValueError as e:
        raise TeamsynthError(str(e)) from e
    if output:
        write_atomically(Path(output), text)
    else:
        click.echo(text, nl=False)
