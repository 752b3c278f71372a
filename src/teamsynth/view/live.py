"""The live grid view of `teamsynth simulate`: one frame per tick, redrawn in place.

A frame shows the grid (two characters per cell), the agents as letters, the obstacles the
team knows about and what became of them, each agent's goal and objective-stack depth, and the
events of the tick. Hidden obstacles look like free cells until someone discovers them: the
view shows what the team knows, not the hidden world.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterable, Mapping, Sequence

from rich.console import Console, Group, RenderableType
from rich.live import Live
from rich.table import Table
from rich.text import Text

from teamsynth.runtime.events import Event
from teamsynth.runtime.trace import AgentSnapshot, Tick
from teamsynth.runtime.world import Status, World
from teamsynth.view.terminal import log_line

WALL = ("##", "grey50")
FREE = (". ", "dim")
#: an obstacle's glyph by what the team knows of it (HIDDEN is drawn as a free cell)
OBSTACLE = {
    Status.KNOWN: ("!!", "bold red"),
    Status.OPEN: ("__", "green"),
    Status.WALL: ("XX", "yellow"),
}
ARROW = {"N": "^", "E": ">", "S": "v", "W": "<"}
AGENT_STYLE = "bold cyan"


def agent_letters(names: Iterable[str]) -> dict[str, str]:
    """A distinct capital letter per agent: the first of its name not yet taken, else any."""
    taken: set[str] = set()
    out = {}
    spare = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
    for name in names:
        letter = next((c for c in name.upper() + spare if c.isalnum() and c not in taken), "?")
        taken.add(letter)
        out[name] = letter
    return out


def _agent_glyph(names: list[str], agents: Mapping[str, AgentSnapshot], letters) -> str:
    if len(names) == 1:
        return letters[names[0]] + ARROW.get(agents[names[0]].heading or "", " ")
    if len(names) == 2:
        return letters[names[0]] + letters[names[1]]
    return letters[names[0]] + "+"


def grid_text(
    world: World, agents: Mapping[str, AgentSnapshot], letters: Mapping[str, str]
) -> Text:
    """The grid as rows of two-character cells, north at the top."""
    grid = world.scenario.grid
    here: dict[int, list[str]] = {}
    for name, snap in agents.items():
        here.setdefault(snap.cell, []).append(name)
    text = Text()
    for row in range(grid.rows):
        for col in range(grid.cols):
            cell = grid.cell(row, col)
            if cell in here:
                text.append(_agent_glyph(here[cell], agents, letters), style=AGENT_STYLE)
                continue
            obstacle = world.obstacles.get(cell)
            if cell in grid.walls:
                glyph, style = WALL
            elif obstacle is not None and obstacle.status in OBSTACLE:
                glyph, style = OBSTACLE[obstacle.status]
            else:
                glyph, style = FREE
            text.append(glyph, style=style)
        if row < grid.rows - 1:
            text.append("\n")
    return text


def legend(letters: Mapping[str, str]) -> Text:
    text = Text()
    for (glyph, style), meaning in (
        (WALL, "wall"),
        (FREE, "free"),
        (OBSTACLE[Status.KNOWN], "obstacle"),
        (OBSTACLE[Status.OPEN], "resolved"),
        (OBSTACLE[Status.WALL], "not traversable"),
    ):
        text.append(glyph.strip(), style=style).append(f" {meaning}  ")
    for name, letter in letters.items():
        text.append(letter, style=AGENT_STYLE).append(f" {name}  ")
    text.rstrip()
    return text


def agents_table(agents: Mapping[str, AgentSnapshot], letters: Mapping[str, str]) -> Table:
    table = Table(box=None, pad_edge=False, show_edge=False)
    for name in ("", "agent", "cell", "heading", "goal", "stack"):
        table.add_column(name, justify="right" if name in ("cell", "stack") else "left")
    for name, snap in agents.items():
        table.add_row(
            Text(letters[name], style=AGENT_STYLE),
            name,
            str(snap.cell),
            snap.heading or "",
            Text(snap.goal),
            str(snap.stack),
        )
    return table


def obstacles_text(world: World) -> Text:
    """The obstacles the team knows of, e.g. `door at 47: open`."""
    known = [o for _, o in sorted(world.obstacles.items()) if o.status is not Status.HIDDEN]
    return Text(
        "obstacles: "
        + (", ".join(f"{o.type} at {o.cell}: {o.status.value}" for o in known) or "none known")
    )


def frame(
    tick: Tick,
    world: World,
    letters: Mapping[str, str] | None = None,
    earlier: Sequence[tuple[int, Event]] = (),
) -> Group:
    """One tick as a renderable: title, grid, legend, agents, known obstacles, the tick's
    events, after `earlier` (tick, event) pairs shown dim so that news does not flash by."""
    letters = letters or agent_letters(tick.agents)
    width = max((len(n) for n in tick.agents), default=0)
    parts: list[RenderableType] = [
        Text(f"{world.scenario.name}  tick {tick.tick}", style="bold"),
        grid_text(world, tick.agents, letters),
        legend(letters),
        Text(""),
        agents_table(tick.agents, letters),
        obstacles_text(world),
    ]
    if earlier or tick.events:
        parts.append(Text(""))
    for t, e in earlier:
        line = log_line(t, e, width)
        line.stylize("dim")
        parts.append(line)
    parts.extend(log_line(tick.tick, e, width) for e in tick.events)
    return Group(*parts)


class LiveView:
    """The on_tick callback that redraws the frame in place; `delay` paces it for the eye.
    Under the grid: the tick's events after the `keep` events before them."""

    def __init__(self, console: Console, delay: float = 0.0, keep: int = 6):
        self.console = console
        self.delay = delay
        self.letters: dict[str, str] | None = None
        self.earlier: deque[tuple[int, Event]] = deque(maxlen=keep)
        self._live = Live(
            console=console, auto_refresh=False, redirect_stdout=False, redirect_stderr=False
        )

    def __enter__(self) -> LiveView:
        self._live.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._live.stop()

    def __call__(self, tick: Tick, world: World) -> None:
        if self.letters is None:
            self.letters = agent_letters(tick.agents)
        self._live.update(frame(tick, world, self.letters, tuple(self.earlier)), refresh=True)
        self.earlier.extend((tick.tick, e) for e in tick.events)
        if self.delay > 0:
            time.sleep(self.delay)
