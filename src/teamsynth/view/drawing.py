"""What `plot` and `animate` share: the grid's geometry and cell labels, the legend and the
output formats (the colours are view/palette.py's, the sizes view/scale.py's). Both read
their run through `teamsynth.runtime.replay`, as `replay` and `trace diff` do, and write their
file with teamsynth.io.write_atomically, whole or not at all.

Geometry: one data unit per cell, x = column, y = row, the y axis inverted so that row 0
(north) is at the top as in the paper; a cell's centre is (col + 0.5, row + 0.5). Inside a
cell the centre is left clear (so its colour says what the cell is): the cell number sits in
the top-left corner, event badges down the right edge, patrol targets along the bottom, and
each agent's path runs at its own offset from the centre, so overlapping paths stay apart.

A hidden obstacle is drawn as a free cell with a dashed outline until it is discovered: the
team does not know it yet, the viewer is shown where it is.

An agent that models a teammate through belief (view/sight.py) has its visible region tinted
lightly in its own colour and, while the teammate is out of sight, the belief region it holds
hatched and outlined in the teammate's colour, over the cells' fill and under their numbers.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.typing import LineStyleType, RcKeyType

from teamsynth.errors import Location, TeamsynthError
from teamsynth.runtime.replay import Replay, read_replay
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Grid, Scenario
from teamsynth.view.palette import (
    BELIEF_HATCHES,
    DOOR_CLOSED,
    DOOR_OPEN,
    FREE,
    GRID_LINE,
    HIDDEN_EDGE,
    LOOK_FILL,
    NUMBER,
    SENSED_FREE,
    SENSED_WALL,
    SIGHT_ALPHA,
    UNKNOWN,
    WALL,
    is_door_like,
    look,
)
from teamsynth.view.scale import RULER_PX, number_px, numbers_readable, ruler_step, ruler_ticks
from teamsynth.view.sight import Sighting, visible_by_agent, watchers

#: the layers of a cell, bottom to top: grid lines 1, walls and obstacles 2, then an agent's
#: visible region and a believed region, then the cell numbers 3
SIGHT_Z, BELIEF_Z = 2.4, 2.6

#: matplotlib settings every picture is drawn and saved under: the bundled font, no
#: random ids in SVG, so the same trace gives the same bytes
STYLE: dict[RcKeyType, Any] = {
    "font.family": "DejaVu Sans",
    "svg.hashsalt": "teamsynth",
    "svg.fonttype": "path",
    "path.simplify": False,
    "savefig.facecolor": "white",
}
#: per format, metadata left out so that reruns are byte-identical
METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "Creator": None, "Producer": None},
}


class PictureError(TeamsynthError):
    """A picture that cannot be made: a format teamsynth does not write, a missing tool."""


#: the one trace reader and replay (runtime/replay.py), by the name plot's callers know
load_run = read_replay


# --- output files --------------------------------------------------------------------------


def output_format(path: Path, formats: Sequence[str]) -> str:
    """The format named by `path`'s extension, one of `formats`, else a PictureError."""
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in formats:
        valid = ", ".join(f".{f}" for f in formats)
        what = f"'{path.suffix}'" if path.suffix else "no extension"
        raise PictureError(
            f"cannot tell the picture format from {what}; formats are: {valid}", Location(str(path))
        )
    return fmt


# --- colours and geometry ------------------------------------------------------------------


def agent_offsets(names: Sequence[str], radius: float = 0.2) -> dict[str, tuple[float, float]]:
    """Each agent's offset from a cell's centre: evenly round a circle, the first towards
    the top-left, so no path runs through a centre and two agents in a cell never meet."""
    n = max(len(names), 1)
    return {
        name: (
            radius * math.cos(5 * math.pi / 4 + 2 * math.pi * i / n),
            radius * math.sin(5 * math.pi / 4 + 2 * math.pi * i / n),
        )
        for i, name in enumerate(names)
    }


def centre(grid: Grid, cell: int) -> tuple[float, float]:
    row, col = grid.row_col(cell)
    return col + 0.5, row + 0.5


def view_limits(grid: Grid, border: float = 0.3) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges to show: the free cells' bounding box and a strip of the wall
    around them (the outer wall ring of a map is not worth a whole cell on each side)."""
    cells = grid.free_cells or tuple(range(grid.rows * grid.cols))
    rows = [grid.row_col(c)[0] for c in cells]
    cols = [grid.row_col(c)[1] for c in cells]
    return (
        (max(0.0, min(cols) - border), min(float(grid.cols), max(cols) + 1 + border)),
        (max(0.0, min(rows) - border), min(float(grid.rows), max(rows) + 1 + border)),
    )


def obstacle_style(obstacle: Obstacle) -> tuple[str, str, LineStyleType]:
    """(face colour, edge colour, line style) of an obstacle cell as the team knows it."""
    if obstacle.status is Status.HIDDEN:
        return FREE, HIDDEN_EDGE[is_door_like(obstacle)], "--"
    return LOOK_FILL[look(obstacle)], GRID_LINE, "-"


def status_words(obstacle: Obstacle) -> str:
    door = is_door_like(obstacle)
    return {
        Status.HIDDEN: "hidden (not yet discovered)",
        Status.KNOWN: f"{obstacle.type} ({'closed' if door else 'unknown'})",
        Status.OPEN: f"{obstacle.type} ({'open' if door else 'sensed free'})",
        Status.WALL: f"{obstacle.type} (sensed wall)",
    }[obstacle.status]


def draw_grid(
    ax: Axes, scenario: Scenario, world: World, cell_pt: float, dpi: float
) -> dict[int, Rectangle]:
    """Walls, free cells, cell numbers (or rulers, see `label_cells`) and the obstacles as
    `world` knows them; returns the obstacle patches by cell, for `paint_obstacles`."""
    grid = scenario.grid
    (x0, x1), (y0, y1) = view_limits(grid)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y1, y0)
    ax.set_facecolor(FREE)
    for spine in ax.spines.values():
        spine.set_visible(False)
    lines = [[(c, 0), (c, grid.rows)] for c in range(grid.cols + 1)]
    lines += [[(0, r), (grid.cols, r)] for r in range(grid.rows + 1)]
    ax.add_collection(LineCollection(lines, colors=GRID_LINE, linewidths=0.6, zorder=1))
    walls = [
        Rectangle((c, r), 1, 1) for cell in sorted(grid.walls) for r, c in [grid.row_col(cell)]
    ]
    ax.add_collection(
        PatchCollection(walls, facecolor=WALL, edgecolor=WALL, linewidth=0.5, zorder=2)
    )
    label_cells(ax, grid, cell_pt * dpi / 72, dpi)
    patches = {}
    for cell in sorted(world.obstacles):
        row, col = grid.row_col(cell)
        patch = Rectangle((col, row), 1, 1, linewidth=1.2, zorder=2)
        ax.add_patch(patch)
        patches[cell] = patch
    paint_obstacles(patches, world)
    return patches


def numbered(grid: Grid, cell_px: float) -> bool:
    """Whether cells `cell_px` pixels wide carry their numbers (else rulers: scale.py)."""
    return numbers_readable(cell_px, max(grid.free_cells, default=0))


def label_cells(ax: Axes, grid: Grid, cell_px: float, dpi: float) -> None:
    """Each free cell's number in its top-left corner where it can be read, else each
    `ruler_step`-th row and column numbered along the grid's left and top edges."""
    pt = 72 / dpi  # points per pixel
    if not numbered(grid, cell_px):
        (x0, x1), (y0, y1) = view_limits(grid)
        step = ruler_step(cell_px)
        cols = ruler_ticks(math.ceil(x0 - 0.5), math.floor(x1 - 0.5), step)
        rows = ruler_ticks(math.ceil(y0 - 0.5), math.floor(y1 - 0.5), step)
        ax.xaxis.tick_top()
        ax.set_xticks([c + 0.5 for c in cols], [str(c) for c in cols])
        ax.set_yticks([r + 0.5 for r in rows], [str(r) for r in rows])
        ax.tick_params(
            length=RULER_PX * 0.4 * pt,
            width=0.6,
            pad=RULER_PX * 0.25 * pt,
            color=NUMBER,
            labelcolor=NUMBER,
            labelsize=RULER_PX * pt,
        )
        return
    ax.set_xticks([])
    ax.set_yticks([])
    size = number_px(cell_px, max(grid.free_cells, default=0)) * pt
    for cell in grid.free_cells:
        row, col = grid.row_col(cell)
        ax.text(
            col + 0.05,
            row + 0.05,
            str(cell),
            fontsize=size,
            color=NUMBER,
            ha="left",
            va="top",
            zorder=3,
        )


def paint_obstacles(patches: Mapping[int, Rectangle], world: World) -> None:
    for cell, patch in patches.items():
        face, edge, style = obstacle_style(world.obstacles[cell])
        patch.set_facecolor(face)
        patch.set_edgecolor(edge)
        patch.set_linestyle(style)
        # a hidden obstacle's dashed outline drawn thicker, so the grid lines do not hide it
        patch.set_linewidth(1.6 if style == "--" else 0.6)


def draw_sightings(
    ax: Axes,
    grid: Grid,
    found: Sequence[Sighting],
    colours: Mapping[str, str],
    hatches: Mapping[str, str],
    animated: bool = False,
) -> list[Artist]:
    """Each looking agent's visible region tinted in its colour, and each believed region
    hatched and outlined in the believed teammate's colour (`hatches` by the looking
    agent); the artists, named by `gid` ("visible:digit", "believed:digit:quad")."""
    artists: list[Artist] = []
    for agent, cells in visible_by_agent(tuple(found)).items():
        tint = PatchCollection(
            _squares(grid, cells),
            facecolor=to_rgba(colours[agent], SIGHT_ALPHA),
            edgecolor="none",
            zorder=SIGHT_Z,
        )
        tint.set_gid(f"visible:{agent}")
        artists.append(tint)
    for s in found:
        if s.believed is None:
            continue
        colour = colours[s.teammate]
        hatch = PatchCollection(
            _squares(grid, s.believed.cells),
            facecolor="none",
            edgecolor=colour,
            linewidth=0,
            hatch=hatches[s.agent],
            zorder=BELIEF_Z,
        )
        hatch.set_gid(f"believed:{s.agent}:{s.teammate}")
        edge = LineCollection(
            _outline(grid, s.believed.cells), colors=colour, linewidths=1.4, zorder=BELIEF_Z
        )
        edge.set_gid(f"believed-edge:{s.agent}:{s.teammate}")
        artists += [hatch, edge]
    for artist in artists:
        artist.set_animated(animated)
        ax.add_artist(artist)
    return artists


def belief_hatches(names: Sequence[str]) -> dict[str, str]:
    """Each agent's hatch for the regions it believes teammates in (palette.BELIEF_HATCHES)."""
    return {n: BELIEF_HATCHES[i % len(BELIEF_HATCHES)] for i, n in enumerate(names)}


def _squares(grid: Grid, cells: Iterable[int]) -> list[Rectangle]:
    return [Rectangle((c, r), 1, 1) for cell in sorted(cells) for r, c in [grid.row_col(cell)]]


def _outline(grid: Grid, cells: Iterable[int]) -> list[list[tuple[int, int]]]:
    """The edges between the cells and the cells outside them: a region's outline."""
    inside = set(cells)
    edges = []
    for cell in sorted(inside):
        r, c = grid.row_col(cell)
        sides = {
            (r - 1, c): [(c, r), (c + 1, r)],
            (r + 1, c): [(c, r + 1), (c + 1, r + 1)],
            (r, c - 1): [(c, r), (c, r + 1)],
            (r, c + 1): [(c + 1, r), (c + 1, r + 1)],
        }
        for (nr, nc), edge in sides.items():
            if not (grid.inside(nr, nc) and grid.cell(nr, nc) in inside):
                edges.append(edge)
    return edges


def draw_targets(ax: Axes, scenario: Scenario, colours: Mapping[str, str], cell_pt: float) -> None:
    """Each agent's objective cells as stars in its colour in a bottom corner of the cell
    (the first agent's left, the second's right, more inwards), clear of every path."""
    places = (0.13, 0.87, 0.3, 0.7)
    for i, agent in enumerate(scenario.agents):
        for cell in agent.objective.cells:
            row, col = scenario.grid.row_col(cell)
            ax.plot(
                [col + places[i % len(places)]],
                [row + 0.86],
                marker="*",
                markersize=cell_pt * 0.26,
                color=colours.get(agent.name, "black"),
                markeredgecolor="black",
                markeredgewidth=0.4,
                linestyle="none",
                zorder=6,
            )


def legend_handles(run: Replay, colours: Mapping[str, str], paths: bool = True) -> list[Any]:
    """Swatches for what this scenario can show, one line per agent, then the marks (start
    and end only where `paths` are drawn)."""
    handles: list[Any] = [
        Patch(facecolor=WALL, edgecolor=WALL, label="wall"),
        Patch(facecolor=FREE, edgecolor=GRID_LINE, label="free"),
    ]
    obstacles = list(World.initial(run.scenario).obstacles.values())
    if obstacles:
        handles.append(
            Patch(
                facecolor=FREE,
                edgecolor="#777777",
                linestyle="--",
                linewidth=1.2,
                label="hidden, not yet discovered",
            )
        )
    kinds = {(is_door_like(o), o.type) for o in obstacles}
    for door, name in sorted(kinds, key=lambda k: (not k[0], k[1])):
        if door:
            handles += [
                Patch(facecolor=DOOR_CLOSED, label=f"{name}: closed"),
                Patch(facecolor=DOOR_OPEN, edgecolor=GRID_LINE, label=f"{name}: open"),
            ]
        else:
            handles += [
                Patch(facecolor=UNKNOWN, label=f"{name}: unknown"),
                Patch(facecolor=SENSED_FREE, label=f"{name}: sensed free"),
                Patch(facecolor=SENSED_WALL, label=f"{name}: sensed wall"),
            ]
    for agent in run.scenario.agents:
        caps = ", ".join(sorted(agent.capabilities))
        handles.append(
            Line2D(
                [],
                [],
                color=colours[agent.name],
                linewidth=2,
                marker=">",
                markersize=6,
                label=f"{agent.name} ({agent.motion.value}; {caps})",
            )
        )
    hatches = belief_hatches(run.agents)
    for watcher, teammate in watchers(run):
        radius = run.scenario.agent(watcher).model_of(teammate).radius
        handles += [
            Patch(
                facecolor=to_rgba(colours[watcher], SIGHT_ALPHA),
                edgecolor=colours[watcher],
                label=f"{watcher} sees (radius {radius:g})",
            ),
            Patch(
                facecolor="none",
                edgecolor=colours[teammate],
                hatch=hatches[watcher],
                label=f"{watcher} believes {teammate} here (not seen)",
            ),
        ]
    if paths:
        handles += [
            Line2D(
                [],
                [],
                color="black",
                marker="o",
                markersize=7,
                linestyle="none",
                markerfacecolor="white",
                label="start (triangle: heading)",
            ),
            Line2D([], [], color="black", marker="s", markersize=6, linestyle="none", label="end"),
        ]
    handles.append(
        Line2D(
            [],
            [],
            color="black",
            marker="*",
            markersize=9,
            linestyle="none",
            markerfacecolor="white",
            label="objective cell",
        )
    )
    return handles
