"""The HTML replay of a run: one self-contained page to step through a trace in a browser.

The page is `replay.html` (beside this module) with the run filled in: the trace itself as JSON
in a `<script type="application/json">`, and, built here, the SVG grid, the agents table and the
event list. Building the markup in Python keeps the page's script small (it only moves and
restyles what exists, so it needs no namespace URL and no network), lets the tests read the page
without a browser, and opens the page at tick 0 even with scripts off.

What the page shows of an obstacle is what the team knew at that tick, as the one replay of a
trace (runtime/replay.py) has it: hidden (drawn faintly), then a closed door or an unknown
region, then an open door, a free region, or a wall. An agent that models a teammate through
belief has, per tick, its visible region tinted in its colour and the belief region it holds
the teammate in hatched in the teammate's (view/sight.py, as the pictures draw them), each
agent's shown or hidden by its legend entry; a trace without belief gets none of it.
"""

from __future__ import annotations

import html
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from teamsynth.errors import check
from teamsynth.io import write_atomically
from teamsynth.runtime.replay import Replay, replay
from teamsynth.runtime.trace import Trace, read_trace
from teamsynth.scenario.model import Grid, Scenario
from teamsynth.view.live import agent_letters
from teamsynth.view.palette import SIGHT_ALPHA, agent_colours, css_variables, look
from teamsynth.view.scale import cell_px, number_px, numbers_readable, ruler_step, ruler_ticks
from teamsynth.view.sight import sightings, watchers
from teamsynth.view.terminal import event_words

TEMPLATE = "replay.html"
#: SVG user units per grid cell
CELL = 40
#: a cell's side on the page, in CSS pixels, unless the grid would then be wider or higher
#: than PAGE_MOST_PX: the grid is shown at least this big (its box scrolls where it is
#: wider than the page), so the cells' numbers follow the pictures' rule (view/scale.py)
PAGE_CELL_PX = 32.0
PAGE_MOST_PX = (2560.0, 2560.0)
#: the rulers' strip along the grid's top and left edges, in user units
RULER = 28
_DATA_ID = "trace-data"
_SLOT = re.compile(r"\{\{(\w+)\}\}")


@dataclass(frozen=True)
class ObstacleTrack:
    """One hidden obstacle and how the page draws it at each tick (index = tick)."""

    cell: int
    type: str
    traversable: bool | None
    looks: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "cell": self.cell,
            "type": self.type,
            "traversable": self.traversable,
            "looks": list(self.looks),
        }


def obstacle_tracks(run: Replay) -> tuple[ObstacleTrack, ...]:
    """Each hidden obstacle's look after each tick's events, as the replay has them."""
    return tuple(
        ObstacleTrack(
            h.cell,
            h.type,
            h.traversable,
            tuple(look(world.obstacles[h.cell]) for world in run.worlds),
        )
        for h in run.scenario.hidden
    )


@dataclass(frozen=True)
class SightTrack:
    """One agent that models teammates through belief, and what the page draws of it at
    each tick (index = tick): the cells it sees, and per teammate the name of the belief
    region it holds it in (None while seen); `regions` the cells of each region named."""

    agent: str
    visible: tuple[tuple[int, ...], ...]
    believed: tuple[Mapping[str, str | None], ...]
    regions: Mapping[str, Mapping[str, tuple[int, ...]]]

    def to_json(self) -> dict[str, Any]:
        return {
            "agent": self.agent,
            "visible": [list(cells) for cells in self.visible],
            "believed": [dict(b) for b in self.believed],
            "regions": {o: {n: list(c) for n, c in r.items()} for o, r in self.regions.items()},
        }


def sight_tracks(run: Replay) -> tuple[SightTrack, ...]:
    """Each watching agent's sight and beliefs at each tick (view/sight.py), in scenario
    order; none for a trace without `observed` records."""
    per_tick = [sightings(run, t.tick) for t in run.trace.ticks]
    out = []
    for agent, teammates in _watched(run).items():
        model = run.scenario.agent(agent).model_of
        mine = [[s for s in found if s.agent == agent] for found in per_tick]
        held = [{s.teammate: s.believed.name if s.believed else None for s in m} for m in mine]
        out.append(
            SightTrack(
                agent,
                tuple(tuple(sorted(frozenset().union(*(s.visible for s in m)))) for m in mine),
                tuple(held),
                {
                    o: {r.name: r.cells for r in model(o).partition(run.scenario.grid)}
                    for o in teammates
                },
            )
        )
    return tuple(out)


def _watched(run: Replay) -> dict[str, list[str]]:
    """The teammates each watching agent has sightings of, in scenario order."""
    out: dict[str, list[str]] = {}
    for agent, teammate in watchers(run):
        out.setdefault(agent, []).append(teammate)
    return out


def replay_data(run: Replay) -> dict[str, Any]:
    """What the page embeds: the trace's lines as they are, plus the obstacles' looks and,
    for a run with belief, each watching agent's sight per tick."""
    data = {
        "format": "teamsynth-replay",
        "version": 1,
        "cell": CELL,
        "cols": run.scenario.grid.cols,
        "obstacles": [t.to_json() for t in obstacle_tracks(run)],
        "trace": run.trace.lines(),
    }
    tracks = sight_tracks(run)
    if tracks:
        data["sight"] = [t.to_json() for t in tracks]
    return data


def _json_in_script(value: Any) -> str:
    """JSON that cannot end its <script> element early; JSON.parse reads it unchanged."""
    text = json.dumps(value, ensure_ascii=False, separators=(",", ":"))
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")


def embedded_data(page: str) -> dict[str, Any]:
    """The data a replay page carries, read back from its text."""
    m = re.search(rf'<script type="application/json" id="{_DATA_ID}">(.*?)</script>', page, re.S)
    if m is None:
        raise ValueError("not a teamsynth replay page: no embedded trace data")
    return json.loads(m.group(1))


def _attrs(**values: object) -> str:
    """` name="value"` pairs, escaped; a trailing underscore is dropped, `_` becomes `-`."""
    return "".join(
        f' {k.rstrip("_").replace("_", "-")}="{html.escape(str(v), quote=True)}"'
        for k, v in values.items()
    )


def _centre(scenario: Scenario, cell: int) -> tuple[float, float]:
    row, col = scenario.grid.row_col(cell)
    return (col + 0.5) * CELL, (row + 0.5) * CELL


def _svg(
    scenario: Scenario,
    trace: Trace,
    tracks: tuple[ObstacleTrack, ...],
    sight: tuple[SightTrack, ...],
    colours: Mapping[str, str],
    letters: Mapping[str, str],
) -> str:
    g = scenario.grid
    shown = page_cell_px(g)
    box = f"{-RULER} {-RULER} {g.cols * CELL + RULER + 2} {g.rows * CELL + RULER + 2}"
    width = (g.cols * CELL + RULER + 2) * shown / CELL
    out = [
        f'<svg id="grid"{_attrs(viewBox=box, style=f"min-width: {width:.0f}px")}'
        f' role="img" aria-label="the grid of {html.escape(scenario.name)}">',
        _rulers(g, shown),
        '<g id="cells">',
    ]
    for cell in range(g.rows * g.cols):
        row, col = g.row_col(cell)
        kind = "wall" if cell in g.walls else "free"
        out.append(
            f"<rect{_attrs(id=f'cell-{cell}', class_=f'cell {kind}', data_cell=cell)}"
            f"{_attrs(x=col * CELL, y=row * CELL, width=CELL, height=CELL)}>"
            f"<title>cell {cell} [{row}, {col}]{' wall' if kind == 'wall' else ''}"
            f"</title></rect>"
        )
    out.append("</g>")
    out.append(_numbers(g, shown))
    out.append('<g id="targets">')
    for a in scenario.agents:
        for i, cell in enumerate(a.objective.cells):
            x, y = _centre(scenario, cell)
            out.append(
                f"<rect{_attrs(class_='target', data_target=a.name, data_cell=cell)}"
                f"{_attrs(x=x - CELL * 0.4, y=y - CELL * 0.4, width=CELL * 0.8)}"
                f"{_attrs(height=CELL * 0.8, stroke=colours[a.name])}>"
                f"<title>{html.escape(a.name)} objective cell {i + 1}: {cell}</title>"
                "</rect>"
            )
        x, y = _centre(scenario, a.start)
        out.append(
            f"<circle{_attrs(class_='start', data_start=a.name, cx=x, cy=y)}"
            f"{_attrs(r=CELL * 0.3, stroke=colours[a.name])}>"
            f"<title>{html.escape(a.name)} starts at {a.start}</title></circle>"
        )
    out.append('</g><g id="obstacles">')
    for t in tracks:
        row, col = g.row_col(t.cell)
        x0, y0, m = col * CELL, row * CELL, CELL * 0.12
        out.append(
            f"<g{_attrs(id=f'obstacle-{t.cell}', class_='obstacle', data_obstacle=t.cell)}"
            f"{_attrs(data_type=t.type, data_door=str(t.traversable is None).lower())}"
            f"{_attrs(data_state=t.looks[0])}>"
            f'<rect class="body"{_attrs(x=x0 + 1, y=y0 + 1, width=CELL - 2, height=CELL - 2)}/>'
            f'<path class="bar"{_attrs(d=f"M{x0 + m} {y0 + CELL / 2}h{CELL - 2 * m}")}/>'
            f'<path class="cross"{_attrs(d=_cross(x0, y0, m))}/>'
            f'<text class="glyph"{_attrs(x=x0 + CELL / 2, y=y0 + CELL / 2)}>?</text>'
            f"<title>{html.escape(t.type)} at {t.cell}: {t.looks[0]}</title></g>"
        )
    out.append("</g>")
    if sight:
        out.append(_sight_layer(scenario.grid, sight, colours))
    out.append('<g id="trails">')
    for a in scenario.agents:
        out.append(
            f"<polyline{_attrs(id=f'trail-{a.name}', class_='trail', data_trail=a.name)}"
            f"{_attrs(stroke=colours[a.name], points='')}/>"
        )
    out.append('</g><g id="agent-markers">')
    first = trace.ticks[0].agents
    for a in scenario.agents:
        snap = first[a.name]
        x, y = _centre(scenario, snap.cell)
        turn = _ROTATE.get(snap.heading or "", 0)
        hidden = ' visibility="hidden"' if snap.heading is None else ""
        out.append(
            f"<g{_attrs(id=f'agent-{a.name}', class_='agent', data_agent=a.name)}"
            f"{_attrs(data_cell=snap.cell, data_heading=snap.heading or '')}"
            f"{_attrs(transform=f'translate({x} {y})')}>"
            f'<path class="heading"{_attrs(fill=colours[a.name], d=_arrow())}'
            f"{_attrs(transform=f'rotate({turn})')}{hidden}/>"
            f"<circle{_attrs(r=CELL * 0.3, fill=colours[a.name])}/>"
            f"<text>{html.escape(letters[a.name])}</text>"
            f"<title>{html.escape(a.name)}</title></g>"
        )
    out.append("</g></svg>")
    return "\n".join(out)


_ROTATE = {"N": 0, "E": 90, "S": 180, "W": 270}


def _sight_layer(grid: Grid, sight: tuple[SightTrack, ...], colours: Mapping[str, str]) -> str:
    """Per watching agent a group (`sight-NAME`, which its legend entry shows or hides): its
    visible region, and a hatched region per teammate, drawn as at tick 0 (the page's
    script redraws them per tick, in the same path form as `cells_path`)."""
    out = ["<defs>"]
    for t in sight:
        for other in t.regions:
            out.append(
                f"<pattern{_attrs(id=f'hatch-{t.agent}-{other}', patternUnits='userSpaceOnUse')}"
                f"{_attrs(width=CELL / 4, height=CELL / 4, patternTransform='rotate(45)')}>"
                f"<path{_attrs(d=f'M0 0V{CELL / 4}', stroke=colours[other], stroke_width=2)}/>"
                "</pattern>"
            )
    out.append('</defs><g id="sight">')
    for t in sight:
        out.append(f"<g{_attrs(id=f'sight-{t.agent}', class_='sight', data_sight=t.agent)}>")
        out.append(
            f"<path{_attrs(id=f'visible-{t.agent}', class_='visible', fill=colours[t.agent])}"
            f"{_attrs(fill_opacity=SIGHT_ALPHA, d=cells_path(grid, t.visible[0]))}/>"
        )
        for other, regions in t.regions.items():
            held = t.believed[0].get(other)
            cells = regions[held] if held else ()
            out.append(
                f"<path{_attrs(id=f'believed-{t.agent}-{other}', class_='believed')}"
                f"{_attrs(data_teammate=other, fill=f'url(#hatch-{t.agent}-{other})')}"
                f"{_attrs(d=cells_path(grid, cells))}/>"
            )
        out.append("</g>")
    out.append("</g>")
    return "".join(out)


def cells_path(grid: Grid, cells: tuple[int, ...] | list[int]) -> str:
    """An SVG path of the cells' squares (the page's script writes the same form)."""
    out = []
    for cell in cells:
        row, col = grid.row_col(cell)
        out.append(f"M{col * CELL} {row * CELL}h{CELL}v{CELL}h{-CELL}z")
    return "".join(out)


def _sight_legend(run: Replay, colours: Mapping[str, str]) -> str:
    """A legend entry per watching agent, whose checkbox shows or hides its sight."""
    out = []
    for agent, teammates in _watched(run).items():
        radius = max(run.scenario.agent(agent).model_of(o).radius for o in teammates)
        swatch = (
            f'<svg viewBox="0 0 14 14"><rect width="14" height="14"'
            f"{_attrs(fill=colours[agent], fill_opacity=SIGHT_ALPHA, stroke=colours[agent])}/>"
            "</svg>"
        ) + "".join(
            f'<svg viewBox="0 0 14 14"><rect width="14" height="14"'
            f"{_attrs(fill=f'url(#hatch-{agent}-{o})', stroke=colours[o])}/></svg>"
            for o in teammates
        )
        out.append(
            f"<li>{swatch}<label><input{_attrs(type='checkbox', class_='show-sight')}"
            f"{_attrs(data_agent=agent)} checked> {html.escape(agent)} sees (radius "
            f"{radius:g}); hatched: where it believes {html.escape(', '.join(teammates))} "
            "(not seen)</label></li>"
        )
    return "\n".join(out)


def page_cell_px(grid: Grid) -> float:
    """A cell's side on the page, in CSS pixels (see PAGE_CELL_PX)."""
    return cell_px(grid.cols, grid.rows, PAGE_CELL_PX, PAGE_MOST_PX)


def _numbers(grid: Grid, shown: float) -> str:
    """Each free cell's number in its top-left corner, where the page shows it readably
    (else the rulers and the hover readout say which cell is which)."""
    largest = max(grid.free_cells, default=0)
    if not numbers_readable(shown, largest):
        return '<g id="numbers"></g>'
    size = number_px(CELL, largest)
    out = [f'<g id="numbers"{_attrs(font_size=f"{size:.2f}")}>']
    for cell in grid.free_cells:
        row, col = grid.row_col(cell)
        out.append(f"<text{_attrs(x=col * CELL + 2, y=row * CELL + 2)}>{cell}</text>")
    out.append("</g>")
    return "".join(out)


def _rulers(grid: Grid, shown: float) -> str:
    """Column numbers along the top, row numbers down the left, `ruler_step` apart."""
    step = ruler_step(shown)
    out = ['<g id="rulers">']
    for col in ruler_ticks(0, grid.cols - 1, step):
        x = (col + 0.5) * CELL
        out.append(f"<text{_attrs(class_='col', x=x, y=-RULER / 2)}>{col}</text>")
    for row in ruler_ticks(0, grid.rows - 1, step):
        y = (row + 0.5) * CELL
        out.append(f"<text{_attrs(class_='row', x=-RULER / 2, y=y)}>{row}</text>")
    out.append("</g>")
    return "".join(out)


def _arrow() -> str:
    tip, base, half = CELL * 0.48, CELL * 0.26, CELL * 0.16
    return f"M0 {-tip}L{half} {-base}L{-half} {-base}Z"


def _cross(x0: float, y0: float, m: float) -> str:
    a, b = m, CELL - m
    return f"M{x0 + a} {y0 + a}L{x0 + b} {y0 + b}M{x0 + b} {y0 + a}L{x0 + a} {y0 + b}"


def _agents_table(scenario: Scenario, trace: Trace, colours: Mapping[str, str]) -> str:
    rows = []
    first = trace.ticks[0].agents
    for a in scenario.agents:
        snap = first[a.name]
        row, col = scenario.grid.row_col(snap.cell)
        cells = [
            (
                "name",
                f'<span class="swatch"{_attrs(style=f"background:{colours[a.name]}")}>'
                f"</span>{html.escape(a.name)}",
            ),
            ("cell", f"{snap.cell} [{row}, {col}]"),
            ("heading", html.escape(snap.heading or "–")),
            ("goal", html.escape(snap.goal)),
            ("stack", str(snap.stack)),
            ("objective", html.escape(a.objective.describe())),
            ("capabilities", html.escape(", ".join(sorted(a.capabilities)))),
        ]
        tds = "".join(f'<td data-field="{f}">{v}</td>' for f, v in cells)
        rows.append(f"<tr{_attrs(data_agent=a.name)}>{tds}</tr>")
    return "\n".join(rows)


def _event_items(trace: Trace) -> str:
    items = []
    for tick, e in trace.events():
        who, what = event_words(e)
        items.append(
            f"<li{_attrs(data_tick=tick, data_kind=e.kind, tabindex=0)}>"
            f'<span class="t">{tick}</span><span class="who">{html.escape(who)}</span>'
            f'<span class="what">{html.escape(what)}</span></li>'
        )
    return "\n".join(items)


def replay_html(trace: Trace, source: str = "<trace>") -> str:
    """The whole replay page for `trace` (the header must carry its world record, the
    trace be a whole run: see runtime/replay.py)."""
    run = replay(trace, source)
    data = replay_data(run)
    scenario = run.scenario
    tracks = obstacle_tracks(run)
    sight = sight_tracks(run)
    names = list(run.agents)
    colours = agent_colours(names)
    outcome = str(trace.end.get("outcome", "?"))
    message = f"{outcome}: {trace.end.get('message', '')}".rstrip(": ")
    options = trace.header.get("options") or {}
    facts = [
        f"backend {trace.header.get('backend', '?')}",
        *(f"{k} {v}" for k, v in options.items() if v is not None),
        f"teamsynth {trace.header.get('teamsynth', '?')}",
    ]
    slots = {
        "title": html.escape(f"{scenario.name}: teamsynth replay"),
        "palette": css_variables(),
        "scenario": html.escape(scenario.name),
        "outcome": html.escape(outcome, quote=True),
        "message": html.escape(message),
        "facts": html.escape(", ".join(facts)),
        "last": str(len(trace.ticks) - 1),
        "svg": _svg(scenario, trace, tracks, sight, colours, agent_letters(names)),
        "sight_legend": _sight_legend(run, colours),
        "agents": _agents_table(scenario, trace, colours),
        "events": _event_items(trace),
        "data_id": _DATA_ID,
        "data": _json_in_script(data),
    }
    template = resources.files(__package__).joinpath(TEMPLATE).read_text(encoding="utf-8")

    def fill(m: re.Match[str]) -> str:
        check(m.group(1) in slots, f"{TEMPLATE}'s slot {m.group(0)} has a value to fill it")
        return slots[m.group(1)]

    return _SLOT.sub(fill, template)


def write_replay(path: Path, trace: Trace, source: str = "<trace>") -> None:
    """The page, written beside `path` and renamed over it: all of it or nothing."""
    write_atomically(path, replay_html(trace, source))


def replay_file(trace_path: str | Path, html_path: Path) -> Trace:
    """Read a trace file and write its replay page; the trace, for the caller's summary.
    (The caller checks `html_path` first, as the CLI's teamsynth.io.check_outputs does: not
    the trace itself, not a folder, writable.)"""
    trace = read_trace(trace_path)
    write_replay(html_path, trace, str(trace_path))
    return trace
