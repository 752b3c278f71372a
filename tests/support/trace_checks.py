"""Checks every run's trace must pass, whatever the scenario: replayed against the actual
world, no agent ever stands in a cell it cannot occupy, every step obeys the agent's
motion model (no teleport, Digit never reverses), two agents that can collide never
share a cell nor swap cells through each other in one tick, and what a believing agent
records it saw is what the line-of-sight rule says of the true cells. And what a trace
tells, read from its events, for tests to derive their expectations from instead of copying
tick numbers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from teamsynth.runtime.trace import Trace
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Agent, Heading, Motion, Scenario, Sight
from teamsynth.scenario.visibility import visible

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


def can_collide(scenario: Scenario, a: Agent, b: Agent) -> bool:
    """Whether the run must keep two agents apart: they can collide (`Scenario.collide`: a
    flier flies above a walker) and at least one of them models the other (two that ignore
    each other are not coordinated at all)."""
    models = (a.model_of(b.name).sight, b.model_of(a.name).sight)
    return scenario.collide(a, b) and any(m is not Sight.IGNORE for m in models)


def check_no_collisions(scenario: Scenario, trace: Trace) -> None:
    pairs = [
        (a, b) for i, a in enumerate(scenario.agents) for b in scenario.agents[i + 1 :]
        if can_collide(scenario, a, b)
    ]  # fmt: skip
    for prev, tick in zip((None, *trace.ticks[:-1]), trace.ticks, strict=True):
        for a, b in pairs:
            here_a, here_b = tick.agents[a.name].cell, tick.agents[b.name].cell
            assert here_a != here_b, f"tick {tick.tick}: {a.name} and {b.name} both at {here_a}"
            if prev is None:
                continue
            was_a, was_b = prev.agents[a.name].cell, prev.agents[b.name].cell
            assert (was_a, was_b) != (here_b, here_a) or was_a == was_b, (
                f"tick {tick.tick}: {a.name} and {b.name} swapped {was_a} and {was_b}"
            )


def check_observed(scenario: Scenario, trace: Trace) -> set[type]:
    """Each tick, an agent that models teammates through belief records each such teammate's
    cell where it sees it from its own cell (scenario/visibility.py's rule, applied here to
    the true cells), else the name of the belief region holding it; other agents record
    nothing. Returns the forms met: int (seen), str (believed)."""
    forms: set[type] = set()
    for tick in trace.ticks:
        for agent in scenario.agents:
            snap = tick.agents[agent.name]
            believed = {
                o.name: agent.model_of(o.name)
                for o in scenario.agents
                if o is not agent and agent.model_of(o.name).sight is Sight.BELIEF
            }
            if not believed:
                assert snap.observed is None, f"tick {tick.tick}: {agent.name} observed"
                continue
            assert snap.observed is not None and set(snap.observed) == set(believed), (
                f"tick {tick.tick}: {agent.name} observed {snap.observed}"
            )
            for other, model in believed.items():
                there = tick.agents[other].cell
                expected: int | str
                if visible(scenario.grid, snap.cell, there, model.radius):
                    expected = there
                else:
                    (expected,) = [
                        r.name for r in model.partition(scenario.grid) if there in r.cells
                    ]
                assert snap.observed[other] == expected, (
                    f"tick {tick.tick}: {agent.name} at {snap.cell} observed {other} at "
                    f"{there} as {snap.observed[other]!r}, not {expected!r}"
                )
                forms.add(type(expected))
    return forms


def check_trace(scenario: Scenario, trace: Trace) -> None:
    check_no_collisions(scenario, trace)
    check_observed(scenario, trace)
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
