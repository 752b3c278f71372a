"""A run rebuilt from its trace, tick by tick: where each agent was and what the team knew of
each hidden obstacle. The one reader that `plot`, `animate`, `replay` and `trace diff` share,
so all four accept and refuse the same traces, each refusal one line naming what is wrong.

The obstacles are replayed through `World` from the trace's `discovered` and `resolved`
events, as the executor changed them: hidden, then known (a closed door, an unknown region),
then open (an opened door, a region sensed free) or a wall.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from teamsynth.errors import Location
from teamsynth.runtime.events import Discovered, Resolved
from teamsynth.runtime.trace import (
    AgentSnapshot,
    Tick,
    Trace,
    TraceError,
    read_trace,
    scenario_from_header,
)
from teamsynth.runtime.world import Status, World
from teamsynth.scenario.model import Agent, Scenario, Sight


@dataclass(frozen=True)
class Replay:
    """A checked trace, the scenario its header describes, and the team's knowledge after
    each tick: `worlds[i]` is the world after the events of tick i."""

    trace: Trace
    scenario: Scenario
    source: str
    #: the world before tick 0's events: every obstacle hidden
    initial: World
    worlds: tuple[World, ...]

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents' names in scenario order (the order they move in a tick)."""
        return tuple(a.name for a in self.scenario.agents)

    @property
    def first(self) -> int:
        return self.trace.ticks[0].tick

    @property
    def last(self) -> int:
        return self.trace.ticks[-1].tick

    def world_after(self, tick: int) -> World:
        """The obstacles as the team knew them after the events of `tick` (before tick 0:
        all hidden; after the last: as at the end)."""
        if tick < self.first:
            return self.initial
        return self.worlds[min(tick, self.last)]

    def cells(self, name: str, first: int, last: int) -> list[int]:
        """`name`'s cell at every tick from `first` to `last`."""
        return [t.agents[name].cell for t in self.trace.ticks[max(first, 0) : last + 1]]

    def snapshot(self, name: str, tick: int) -> AgentSnapshot:
        """`name` at `tick` (clamped to the run)."""
        return self.trace.ticks[max(self.first, min(tick, self.last))].agents[name]


def read_replay(path: str | Path) -> Replay:
    """Read a trace file and replay it."""
    return replay(read_trace(path), str(path))


def replay(trace: Trace, source: str = "<trace>") -> Replay:
    """`trace` replayed; a TraceError when it is not a whole run of the scenario its header
    describes (no ticks, ticks out of order, an unknown or missing agent, a cell off the
    grid, an event at a cell with no hidden obstacle, no end line, an `observed` record that
    is not what the agent's belief models allow)."""
    scenario = scenario_from_header(trace.header, source)
    if not trace.ticks:
        raise TraceError("the trace has no tick lines to replay", Location(source))
    world = initial = World.initial(scenario)
    worlds = []
    for index, tick in enumerate(trace.ticks):
        _check_tick(index, tick, scenario, source)
        for e in tick.events:
            world = _apply(world, e, tick.tick, source)
        worlds.append(world)
    if not trace.end:
        raise TraceError(
            "the trace has no end line (the run's outcome): it was cut short",
            Location(source),
        )
    return Replay(trace, scenario, source, initial, tuple(worlds))


def _check_tick(index: int, tick: Tick, scenario: Scenario, source: str) -> None:
    where = Location(source)
    if tick.tick != index:
        raise TraceError(
            f"tick lines are numbered 0, 1, 2, … in order; tick line {index + 1} says "
            f"tick {tick.tick}",
            where,
        )
    names = [a.name for a in scenario.agents]
    agents = ", ".join(names)
    for name in tick.agents:
        if name not in names:
            raise TraceError(
                f"tick {tick.tick}: unknown agent '{name}'; the world record's agents are: "
                f"{agents}",
                where,
            )
    for name in names:
        if name not in tick.agents:
            raise TraceError(f"tick {tick.tick}: agent '{name}' is missing", where)
    g = scenario.grid
    size = g.rows * g.cols
    for name, snap in tick.agents.items():
        if not 0 <= snap.cell < size:
            raise TraceError(
                f"tick {tick.tick}: {name} is at cell {snap.cell}, outside the "
                f"{g.rows}x{g.cols} grid (cells 0-{size - 1})",
                where,
            )
        if snap.observed is not None:
            _check_observed(tick.tick, scenario, scenario.agent(name), snap.observed, where)


def _check_observed(
    tick: int, scenario: Scenario, agent: Agent, observed: object, where: Location
) -> None:
    """An `observed` record names exactly the teammates `agent` models through belief, each
    with a free cell or one of that model's belief regions."""
    believed = {
        o.name: agent.model_of(o.name)
        for o in scenario.agents
        if o.name != agent.name and agent.model_of(o.name).sight is Sight.BELIEF
    }
    said = f"tick {tick}: {agent.name}'s observed"
    if not isinstance(observed, dict) or set(observed) != set(believed):
        names = ", ".join(sorted(believed)) or "none"
        raise TraceError(
            f"{said} is an object naming the teammates it models through belief ({names})", where
        )
    for other, value in observed.items():
        regions = [r.name for r in believed[other].partition(scenario.grid)]
        seen = type(value) is int and value in scenario.grid.free_cells
        if not (seen or value in regions):
            raise TraceError(
                f"{said} {other} is {json.dumps(value)}; expected a free cell or one of its "
                f"belief regions: {', '.join(regions)}",
                where,
            )


def _apply(world: World, e: object, tick: int, source: str) -> World:
    """The world after one event: a discovery makes a hidden obstacle known, a resolution
    opens it or makes it a wall; other events do not change it."""
    if not isinstance(e, Discovered | Resolved):
        return world
    if e.cell not in world.obstacles:
        raise TraceError(
            f"tick {tick}: a {e.kind} event at cell {e.cell}, where the world record "
            f"has no hidden obstacle (hidden cells: {sorted(world.obstacles)})",
            Location(source),
        )
    obstacle = world.obstacles[e.cell]
    if isinstance(e, Discovered):
        return world.discover(e.cell) if obstacle.status is Status.HIDDEN else world
    return world.resolve(e.cell)[0] if obstacle.unresolved else world
