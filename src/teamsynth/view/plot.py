"""Static pictures of a run: the grid, each agent's path, the coordination events where they
happened, and a legend; or the paper's three panels split at the coordination events.

The panels, from the trace's events alone:

- d, the violation: the tick of the first `discovered` event followed in the same tick by a
  `help_requested` for the same cell (a discovery that needed a teammate);
- p, the resolution: the tick of the last `objectives_popped` that brings the stack back to
  depth 0 (the original objectives back for good).

Panel 1, *before the violation*, draws the paths over ticks 0..d with the obstacles as known
before the discovery and the events of ticks < d. Panel 2, *while resolving*, draws ticks
d..p with the obstacles as known before the resolution at p and the events of ticks d..p.
Panel 3, *after resolution*, draws ticks p..end with the obstacles as at the end and the
events after p. A run whose obstacle is never resolved (operator needed, step limit) has a
panel 2 that runs to the end and a panel 3 with the final configuration only. A run without
such a discovery has no panels to split into: `PictureError`, plot it whole instead.

Each grid (a panel's, or the whole run's) shows what the agents that model a teammate through
belief saw and believed at its last tick, where their paths end (view/sight.py).
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from teamsynth.io import write_atomically
from teamsynth.runtime.events import (
    Deadlock,
    Discovered,
    HelperAssigned,
    HelpRequested,
    ObjectivesPopped,
    OperatorNeeded,
    Resolved,
)
from teamsynth.runtime.replay import Replay
from teamsynth.scenario.model import Grid
from teamsynth.view.drawing import (
    METADATA,
    STYLE,
    PictureError,
    agent_offsets,
    belief_hatches,
    centre,
    draw_grid,
    draw_sightings,
    draw_targets,
    legend_handles,
    load_run,
    numbered,
    output_format,
    view_limits,
)
from teamsynth.view.fitting import LegendLayout, legend_layout, legend_options, shorten
from teamsynth.view.palette import agent_colours
from teamsynth.view.sight import sightings

FORMATS = ("png", "svg", "pdf")
DPI = 150
PANELS_DPI = 120
#: the event list under a grid stops after this many lines
MAX_NOTES = 14
FONT = 7.5
LINE = 0.19  # inches per line of legend or event list
MARGIN = 0.25
#: room for the rulers (row and column numbers) where cells are too small for their numbers
RULER = 0.25
MARKERS = {"N": "^", "E": ">", "S": "v", "W": "<"}
NOTE_COLOURS = {
    "discovered": "#d99a00",
    "resolved": "#2e9e44",
    "operator": "#b00020",
    "deadlock": "#b00020",
}


@dataclass(frozen=True)
class Span:
    """A stretch of the run to draw: paths over ticks first..last, the obstacles as known
    after tick `known_at`, the events of ticks notes_from..notes_to."""

    first: int
    last: int
    known_at: int
    notes_from: int
    notes_to: int
    title: str


@dataclass(frozen=True)
class Note:
    """An event drawn as a numbered badge at `cell` (None: in the list only)."""

    tick: int
    cell: int | None
    kind: str
    text: str
    colour: str


@dataclass(frozen=True)
class Picture:
    """A drawn figure and its grid axes (one, or three with panels)."""

    figure: Figure
    grids: tuple[Axes, ...]
    grid: Grid
    dpi: int

    def pixel(self, cell: int, panel: int = 0) -> tuple[int, int]:
        """(x, y) of `cell`'s centre in the saved raster image, origin top-left, i.e. the
        array index [y, x] of what PIL or matplotlib.image.imread reads back."""
        x, y = self.grids[panel].transData.transform(centre(self.grid, cell))
        return int(x), int(self.figure.bbox.height - y)


# --- what to draw --------------------------------------------------------------------------


def whole_run(run: Replay) -> Span:
    return Span(run.first, run.last, run.last, run.first, run.last, "")


def panel_spans(run: Replay) -> tuple[Span, Span, Span]:
    """The three panels (see the module's docstring), or a PictureError for a run without
    a discovery that needed help."""
    requested = {(t, e.agent, e.cell) for t, e in run.trace.events(HelpRequested)}
    d = next(
        (t for t, e in run.trace.events(Discovered) if (t, e.agent, e.cell) in requested), None
    )
    if d is None:
        raise PictureError(
            "--panels splits a run at its coordination events, and this trace has none (no "
            "discovery led to a help request); plot it without --panels"
        )
    pops = [t for t, e in run.trace.events(ObjectivesPopped) if e.depth == 0 and t >= d]
    end = run.last
    before = Span(
        run.first, d, d - 1, run.first, d - 1, f"1 · before the violation (ticks {run.first}–{d})"
    )
    if not pops:
        outcome = run.trace.end.get("outcome", "run ended")
        return (
            before,
            Span(d, end, end, d, end, f"2 · while resolving (ticks {d}–{end})"),
            Span(end, end, end, end + 1, end, f"3 · never resolved: {outcome}"),
        )
    p = pops[-1]
    return (
        before,
        Span(d, p, max(p - 1, d), d, p, f"2 · while resolving (ticks {d}–{p})"),
        Span(p, end, end, p + 1, end, f"3 · after resolution (ticks {p}–{end})"),
    )


def notes(run: Replay, colours: Mapping[str, str]) -> list[Note]:
    """The coordination events of the run as badges: discovered, waiting (from a help
    request to the end of the wait), helper assigned, resolved, operator needed, deadlock."""
    out = []
    actions = {e.cell: e.action for _, e in run.trace.events(HelpRequested)}
    for t, e in run.trace.events():
        here = run.snapshot(e.actor, t).cell if e.actor is not None else None
        if isinstance(e, Discovered):
            out.append(
                Note(
                    t,
                    e.cell,
                    e.kind,
                    f"t{t} {e.agent} discovers {e.obstacle} at {e.cell} (from {e.from_cell})",
                    NOTE_COLOURS["discovered"],
                )
            )
        elif isinstance(e, HelpRequested):
            until = _wait_end(run, e.agent, t)
            when = f"t{t}–{until}" if until > t else f"t{t}"
            out.append(
                Note(
                    t,
                    here,
                    "waiting",
                    f"{when} {e.agent} waits at {here}: needs "
                    f"{e.action} on {e.obstacle} at {e.cell}",
                    colours.get(e.agent, "black"),
                )
            )
        elif isinstance(e, HelperAssigned):
            states = ", ".join(str(s) for s in e.resolution_states)
            out.append(
                Note(
                    t,
                    here,
                    "assigned",
                    f"t{t} {e.agent} assigned: "
                    f"{actions.get(e.cell)} {e.obstacle} at {e.cell} from {states}",
                    colours.get(e.agent, "black"),
                )
            )
        elif isinstance(e, Resolved):
            out.append(
                Note(
                    t,
                    e.cell,
                    e.kind,
                    f"t{t} {e.agent} resolves {e.obstacle} at {e.cell}: {e.outcome}",
                    NOTE_COLOURS["resolved"],
                )
            )
        elif isinstance(e, OperatorNeeded):
            out.append(
                Note(
                    t,
                    here,
                    "operator",
                    f"t{t} {e.agent}: operator needed ({e.reason})",
                    NOTE_COLOURS["operator"],
                )
            )
        elif isinstance(e, Deadlock):
            out.append(
                Note(
                    t,
                    None,
                    e.kind,
                    f"t{t} deadlock: nothing moved for {e.ticks} ticks",
                    NOTE_COLOURS["deadlock"],
                )
            )
    return out


def _wait_end(run: Replay, name: str, start: int) -> int:
    """The last tick of `name`'s wait that starts at `start` (its goal reads 'wait ...')."""
    end = start
    for t in run.trace.ticks:
        if t.tick < start:
            continue
        if not t.agents[name].goal.startswith("wait"):
            break
        end = t.tick
    return end


# --- drawing -------------------------------------------------------------------------------


def draw_paths(ax: Axes, run: Replay, span: Span, colours, offsets, cell_pt: float) -> None:
    """Each agent's path over the span at its own offset, an arrowhead per direction of
    travel on every step (placed past the middle, so a step back stays visible), a hollow
    start (a triangle for a heading agent, pointing its heading) and a filled end."""
    grid = run.scenario.grid
    for name in run.agents:
        cells = run.cells(name, span.first, span.last)
        if not cells:
            continue
        dx, dy = offsets[name]
        xs = [centre(grid, c)[0] + dx for c in cells]
        ys = [centre(grid, c)[1] + dy for c in cells]
        colour = colours[name]
        ax.plot(
            xs,
            ys,
            color=colour,
            linewidth=cell_pt * 0.055,
            alpha=0.85,
            solid_joinstyle="round",
            solid_capstyle="round",
            zorder=4,
        )
        seen = set()
        for i in range(len(cells) - 1):
            step = (cells[i], cells[i + 1])
            if step[0] == step[1] or step in seen:
                continue
            seen.add(step)
            x = xs[i] + 0.7 * (xs[i + 1] - xs[i])
            y = ys[i] + 0.7 * (ys[i + 1] - ys[i])
            ax.plot(
                [x],
                [y],
                marker=_direction(xs[i], ys[i], xs[i + 1], ys[i + 1]),
                markersize=cell_pt * 0.17,
                color=colour,
                markeredgecolor="white",
                markeredgewidth=0.5,
                linestyle="none",
                zorder=5,
            )
        start = MARKERS.get(run.snapshot(name, span.first).heading or "", "o")
        # a triangle's corner reaches further out than a circle of the same size
        size = cell_pt * (0.26 if start == "o" else 0.22)
        ax.plot(
            [xs[0]],
            [ys[0]],
            marker=start,
            markersize=size,
            color=colour,
            markerfacecolor="white",
            markeredgewidth=cell_pt * 0.05,
            linestyle="none",
            zorder=7,
        )
        ax.plot(
            [xs[-1]],
            [ys[-1]],
            marker="s",
            markersize=cell_pt * 0.18,
            color=colour,
            markeredgecolor="white",
            markeredgewidth=0.8,
            linestyle="none",
            zorder=7,
        )


def _direction(x0: float, y0: float, x1: float, y1: float) -> str:
    if abs(x1 - x0) >= abs(y1 - y0):
        return ">" if x1 > x0 else "<"
    return "v" if y1 > y0 else "^"  # y grows southwards


def draw_badges(ax: Axes, grid: Grid, numbered: Sequence[tuple[int, Note]], cell_pt: float) -> None:
    """Numbered badges down the right edge of each note's cell, then along its top."""
    slots = [(0.82, 0.2), (0.82, 0.47), (0.82, 0.74), (0.58, 0.2), (0.34, 0.2)]
    used: dict[int, int] = {}
    for number, note in numbered:
        if note.cell is None:
            continue
        k = used.get(note.cell, 0)
        used[note.cell] = k + 1
        row, col = grid.row_col(note.cell)
        sx, sy = slots[k % len(slots)]
        _badge(ax, col + sx, row + sy, number, note.colour, cell_pt * 0.17, zorder=8)


def _badge(
    target: Any, x: float, y: float, number: int, colour: str, size: float, **kw: Any
) -> None:
    target.text(
        x,
        y,
        str(number),
        fontsize=size,
        ha="center",
        va="center",
        color="black",
        fontweight="bold",
        bbox={
            "boxstyle": "circle,pad=0.2",
            "facecolor": "white",
            "edgecolor": colour,
            "linewidth": 1.4,
        },
        **kw,
    )


def draw_note_list(
    fig: Figure,
    x: float,
    top: float,
    numbered: Sequence[tuple[int, Note]],
    size: tuple[float, float],
    width: float,
) -> None:
    """The numbered event list at (x, top) inches from the figure's top-left corner, each
    line shortened to `width` inches."""
    w, h = size
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    room = (width - 0.24) * fig.dpi
    shown = list(numbered[:MAX_NOTES])
    if not shown:
        fig.text(
            x / w,
            1 - top / h,
            "no coordination events in these ticks",
            fontsize=FONT,
            va="top",
            color="#666666",
            style="italic",
        )
    for i, (number, note) in enumerate(shown):
        y = 1 - (top + (i + 0.5) * LINE) / h
        _badge(fig, (x + 0.09) / w, y, number, note.colour, FONT * 0.85)
        text = shorten(renderer, note.text, FONT, room)
        fig.text((x + 0.24) / w, y, text, fontsize=FONT, va="center", ha="left")
    if len(numbered) > MAX_NOTES:
        y = 1 - (top + (MAX_NOTES + 0.5) * LINE) / h
        fig.text(
            (x + 0.24) / w,
            y,
            f"… and {len(numbered) - MAX_NOTES} more events",
            fontsize=FONT,
            va="center",
            color="#666666",
        )


def _note_lines(n: int) -> int:
    return max(1, min(n, MAX_NOTES) + (1 if n > MAX_NOTES else 0))


def _extent(grid: Grid) -> tuple[float, float]:
    """Width and height of the shown part of the grid, in cells."""
    (x0, x1), (y0, y1) = view_limits(grid)
    return x1 - x0, y1 - y0


def _title(run: Replay) -> str:
    end = run.trace.end
    mode = run.trace.header.get("options", {}).get("coordination")
    parts = [f"{run.scenario.name}: {end.get('ticks', run.last)} ticks"]
    if end.get("outcome"):
        parts.append(str(end["outcome"]))
    if mode:
        parts.append(f"coordination: {mode}")
    return ", ".join(parts)


def draw_plot(run: Replay, panels: bool = False) -> Picture:
    """The run as a figure (not saved): one grid, or the three panels."""
    with rc_context(STYLE):
        return _draw_panels(run) if panels else _draw_whole(run)


def _draw_whole(run: Replay) -> Picture:
    grid = run.scenario.grid
    cols, rows = _extent(grid)
    c = min(0.7, 10 / cols, 8 / rows)
    ruler = 0.0 if numbered(grid, c * DPI) else RULER
    gw, gh = cols * c, rows * c
    colours = agent_colours(run.agents)
    handles = legend_handles(run, colours)
    numbered_notes = list(enumerate(notes(run, colours), 1))
    w = max(gw + 2 * (MARGIN + ruler), 9.0)
    fig = _figure(w, DPI)
    # the legend on the left half, the event list on the right
    legend = _legend_layout(fig, handles, w * 0.5 - MARGIN - 0.1, most=2)
    bottom = max(legend.rows, _note_lines(len(numbered_notes))) * LINE + 0.15
    h = MARGIN + 0.4 + ruler + gh + 0.2 + bottom + MARGIN
    fig.set_size_inches(w, h)
    _put_title(fig, run, h)
    top = MARGIN + 0.4 + ruler
    left = (w - gw) / 2 + ruler / 2
    ax = fig.add_axes((left / w, 1 - (top + gh) / h, gw / w, gh / h))
    _draw_span(ax, run, whole_run(run), numbered_notes, colours, c * 72)
    below = top + gh + 0.2
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(MARGIN / w, 1 - below / h),
        **legend_options(legend, FONT, LINE * 72),
    )
    draw_note_list(fig, w * 0.5, below, numbered_notes, (w, h), w * 0.5 - MARGIN)
    return Picture(fig, (ax,), grid, DPI)


def _put_title(fig: Figure, run: Replay, h: float) -> None:
    """The run's title, centred in the figure's top margin (`h`: its height in inches)."""
    fig.text(
        0.5,
        1 - (MARGIN + 0.15) / h,
        _title(run),
        ha="center",
        va="center",
        fontsize=11,
        fontweight="bold",
    )


def _draw_panels(run: Replay) -> Picture:
    grid = run.scenario.grid
    spans = panel_spans(run)
    cols, rows = _extent(grid)
    c = min(0.46, 5.4 / cols, 6 / rows)
    ruler = 0.0 if numbered(grid, c * PANELS_DPI) else RULER
    gw, gh = cols * c, rows * c
    gap = 0.35 + ruler
    colours = agent_colours(run.agents)
    handles = legend_handles(run, colours)
    all_notes = notes(run, colours)
    per_panel = [[n for n in all_notes if s.notes_from <= n.tick <= s.notes_to] for s in spans]
    numbered_notes: list[list[tuple[int, Note]]] = []
    number = 1
    for panel in per_panel:
        numbered_notes.append(list(enumerate(panel, number)))
        number += len(panel)
    note_rows = max(_note_lines(len(g)) for g in numbered_notes)
    w = 3 * gw + 2 * gap + 2 * MARGIN + ruler
    fig = _figure(w, PANELS_DPI)
    # three rows where the columns fit, more where they do not
    legend = _legend_layout(fig, handles, w - 2 * MARGIN, most=math.ceil(len(handles) / 3))
    h = MARGIN + 0.4 + 0.3 + ruler + gh + 0.15 + note_rows * LINE + 0.2
    h += legend.rows * LINE + MARGIN
    fig.set_size_inches(w, h)
    _put_title(fig, run, h)
    top = MARGIN + 0.4 + 0.3 + ruler
    axes = []
    for i, (span, group) in enumerate(zip(spans, numbered_notes, strict=True)):
        left = MARGIN + ruler + i * (gw + gap)
        ax = fig.add_axes((left / w, 1 - (top + gh) / h, gw / w, gh / h))
        ax.set_title(span.title, fontsize=9, loc="left", pad=4 + ruler * 72)
        _draw_span(ax, run, span, group, colours, c * 72)
        draw_note_list(fig, left, top + gh + 0.15, group, (w, h), gw + gap - 0.1)
        axes.append(ax)
    below = top + gh + 0.15 + note_rows * LINE + 0.2
    fig.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(MARGIN / w, 1 - below / h),
        **legend_options(legend, FONT, LINE * 72),
    )
    return Picture(fig, tuple(axes), grid, PANELS_DPI)


def _figure(width: float, dpi: int) -> Figure:
    """A figure `width` inches wide on an Agg canvas, its height set once laid out."""
    fig = Figure(figsize=(width, 1), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _legend_layout(fig: Figure, handles: Sequence[Any], width: float, most: int) -> LegendLayout:
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    labels = [h.get_label() for h in handles]
    return legend_layout(renderer, labels, FONT, width * fig.dpi, most)


def _draw_span(ax: Axes, run: Replay, span: Span, numbered, colours, cell_pt: float) -> None:
    offsets = agent_offsets(run.agents)
    dpi = ax.figure.dpi
    grid = run.scenario.grid
    draw_grid(ax, run.scenario, run.world_after(span.known_at), cell_pt, dpi)
    # what each agent saw and believed at the span's last tick, where its path ends
    found = sightings(run, span.last)
    draw_sightings(ax, grid, found, colours, belief_hatches(run.agents))
    draw_targets(ax, run.scenario, colours, cell_pt)
    draw_paths(ax, run, span, colours, offsets, cell_pt)
    draw_badges(ax, run.scenario.grid, numbered, cell_pt)


# --- files ---------------------------------------------------------------------------------


def save_picture(picture: Picture, path: Path) -> None:
    """PNG, SVG or PDF by `path`'s extension, written whole or not at all."""
    fmt = output_format(path, FORMATS)
    out = io.BytesIO()
    with rc_context(STYLE):
        picture.figure.savefig(out, format=fmt, dpi=picture.dpi, metadata=METADATA[fmt])
    write_atomically(path, out.getvalue())


def write_plot(trace: str | Path, path: Path, panels: bool = False) -> Picture:
    """Read `trace`, draw it, and write the picture to `path` (format by extension)."""
    output_format(path, FORMATS)
    picture = draw_plot(load_run(trace), panels)
    save_picture(picture, path)
    return picture
