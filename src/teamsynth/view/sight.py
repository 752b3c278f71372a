"""What an agent that models a teammate through belief saw and believed at a tick, as every
picture draws it (plot's panels, animate's frames, the replay page), from the one replay.

Its visible region is what `scenario.visibility.visible_cells` gives from the agent's cell at
that tick within its model's radius (the rule its controller was fed by); the tick's
`observed` record (runtime/trace.py) says, per teammate, its cell when seen or the name of
the belief region the agent holds it in, whose cells the scenario's model lists. A trace
without `observed` records has no sightings, and its pictures are drawn as before.
"""

from __future__ import annotations

from dataclasses import dataclass

from teamsynth.runtime.replay import Replay
from teamsynth.scenario.model import BeliefRegion
from teamsynth.scenario.visibility import visible_cells


@dataclass(frozen=True)
class Sighting:
    """One agent's view of one teammate it models through belief, at one tick."""

    agent: str
    teammate: str
    #: the free cells the agent sees from where it stands
    visible: frozenset[int]
    #: the teammate's cell while seen, else None
    seen: int | None
    #: the belief region the agent holds the teammate in while not seen, else None
    believed: BeliefRegion | None


def sightings(run: Replay, tick: int) -> tuple[Sighting, ...]:
    """Every agent's sightings at `tick`, agents and teammates in scenario order (the
    replay has checked each record against the agent's belief models)."""
    out = []
    grid = run.scenario.grid
    for agent in run.scenario.agents:
        snap = run.snapshot(agent.name, tick)
        observed = snap.observed or {}
        for teammate in (n for n in run.agents if n in observed):
            model, value = agent.model_of(teammate), observed[teammate]
            visible = visible_cells(grid, snap.cell, model.radius)
            if isinstance(value, int):
                out.append(Sighting(agent.name, teammate, visible, value, None))
            else:
                region = next(r for r in model.partition(grid) if r.name == value)
                out.append(Sighting(agent.name, teammate, visible, None, region))
    return tuple(out)


def watchers(run: Replay) -> tuple[tuple[str, str], ...]:
    """The (agent, teammate) pairs some tick records a sighting of, in scenario order: what
    a legend lists (none for a trace without `observed` records)."""
    recorded = {
        (n, o) for t in run.trace.ticks for n, s in t.agents.items() for o in s.observed or {}
    }
    return tuple((a, o) for a in run.agents for o in run.agents if (a, o) in recorded)


def visible_by_agent(found: tuple[Sighting, ...]) -> dict[str, frozenset[int]]:
    """Each looking agent's visible region: the union over its teammates (radii may
    differ), so a cell is tinted once however many teammates it watches."""
    out: dict[str, frozenset[int]] = {}
    for s in found:
        out[s.agent] = out.get(s.agent, frozenset()) | s.visible
    return out
