"""Checks every run's trace must pass, whatever the scenario: replayed against the actual
world, no agent ever stands in a cell it cannot occupy, and every step obeys the agent's
motion model (no teleport, Digit never reverses). And what a trace tells, read from its
events, for tests to derive their expectations from instead of copying tick numbers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from teamsynth.runtime.trace import Trace
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Heading, Motion, Scenario

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E"}


def world_per_tick(scenario: Scenario, trace: Trace) -> list[World]:
    """The actual world after each tick, rebuilt from the trace's resolved events."""
    world = World.initial(scenario)
    out = []
    for tick in trace.ticks:
        for e in tick.events:
            if e["event"] == "resolved":
                world, outcome = world.resolve(e["cell"])
                assert outcome == e["outcome"], e
            if e["event"] == "discovered":
                world = world.discover(e["cell"])
        out.append(world)
    return out


def check_trace(scenario: Scenario, trace: Trace) -> None:
    grid = scenario.grid
    worlds = world_per_tick(scenario, trace)
    for prev, tick, world in zip((None, *trace.ticks[:-1]), trace.ticks, worlds, strict=True):
        for agent in scenario.agents:
            now = tick.agents[agent.name]
            assert grid.free(now.cell), f"tick {tick.tick}: {agent.name} in a wall at {now.cell}"
            assert world.blocks(agent, now.cell) is None, (
                f"tick {tick.tick}: {agent.name} at {now.cell}, which it cannot occupy"
            )
            if prev is None:
                continue
            before = prev.agents[agent.name]
            if before.cell == now.cell:
                continue
            step = {grid.neighbour(before.cell, h): h.value for h in Heading}
            assert now.cell in step, (
                f"tick {tick.tick}: {agent.name} jumped from {before.cell} to {now.cell}"
            )
            if agent.motion is Motion.HEADING:
                assert now.heading == step[now.cell], f"tick {tick.tick}: heading {now.heading}"
                assert before.heading != OPPOSITE[now.heading], (
                    f"tick {tick.tick}: {agent.name} reversed from {before.heading}"
                )


def events(trace: Trace, kind: str, **match) -> list[tuple[int, dict]]:
    """(tick, event) of `kind` whose fields equal `match`."""
    return [(t, e) for t, e in trace.events(kind) if all(e.get(k) == v for k, v in match.items())]


def cells_of(trace: Trace, agent: str) -> list[int]:
    return [t.agents[agent].cell for t in trace.ticks]


@dataclass(frozen=True)
class Episode:
    """One hidden obstacle's story in a trace, as its events tell it."""

    cell: int
    #: the ticks of its `discovered` and `resolved` events
    found: int
    resolved: int
    discovered: Any
    resolution: Any


def episode(trace: Trace, cell: int | None = None) -> Episode:
    """The episode of the obstacle at `cell`; without a cell, of the one obstacle the run
    discovers (an error where it discovers several)."""
    match = {} if cell is None else {"cell": cell}
    ((found, discovered),) = events(trace, "discovered", **match)
    ((resolved, resolution),) = events(trace, "resolved", cell=discovered["cell"])
    return Episode(discovered["cell"], found, resolved, discovered, resolution)


def back_at_depth_zero(trace: Trace) -> int:
    """The tick of the last `objectives_popped` that leaves the objective stack empty."""
    return [t for t, e in events(trace, "objectives_popped") if e["depth"] == 0][-1]
