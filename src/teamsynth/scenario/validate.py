"""Reachability under the motion models, and the warnings of `teamsynth check`.

Reachability is on the synthesis-time map: walls block, hidden obstacles do not (they are
unknown until run time). It searches the motion states the compiled spec has, with the moves
of `teamsynth.scenario.motion` (the one definition of them; here its motion graph), from the state
the spec starts an agent in: omni, its cell; heading, standing at its start heading, so that
its first move is forward or nothing, and an agent that starts facing a wall never moves.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from teamsynth.errors import Location
from teamsynth.graphs import distances
from teamsynth.scenario.model import FLY, Grid, Motion, Scenario
from teamsynth.scenario.motion import MotionGraph, State, motion_graph, start_state


def _reached(g: MotionGraph, starts: np.ndarray) -> np.ndarray:
    """The motion states (a mask over g's) some path reaches from `starts`."""
    return distances(g.ptr, g.succ, starts) >= 0


def reachable_cells(grid: Grid, motion: Motion, starts: Iterable[State]) -> frozenset[int]:
    """Every cell some path of moves reaches from one of `starts` (theirs included)."""
    g = motion_graph(grid, motion)
    mask = np.zeros(g.size, dtype=bool)
    mask[[g.index(s) for s in starts]] = True
    return frozenset(g.cell[_reached(g, mask)].tolist())


def first_unreachable(
    grid: Grid, motion: Motion, start: State, targets: Sequence[int]
) -> int | None:
    """The index of the first target no path reaches from the states where the previous
    target (or, for the first, `start`) was reached; None when the whole sequence is
    reachable."""
    g = motion_graph(grid, motion)
    states = np.zeros(g.size, dtype=bool)
    states[g.index(start)] = True
    for i, target in enumerate(targets):
        states = _reached(g, states) & (g.cell == target)
        if not states.any():
            return i
    return None


@dataclass(frozen=True)
class ScenarioWarning:
    """Something `teamsynth check` reports that does not stop a run."""

    location: Location
    message: str

    def __str__(self) -> str:
        return f"{self.location}: {self.message}"


def check_scenario(scenario: Scenario) -> list[ScenarioWarning]:
    """Warnings for a valid scenario, in this order (each kind in scenario order):

    - an obstacle type whose action no agent has;
    - a hidden obstacle no agent can resolve (no agent with its action can reach one of its
      resolution states from its start): the run will need an operator;
    - an agent's capability that is no obstacle type's action.
    """
    here = Location(scenario.source)
    capabilities = sorted({c for a in scenario.agents for c in a.capabilities})
    actions = sorted({t.action for t in scenario.obstacle_types})
    out: list[ScenarioWarning] = []
    for kind in scenario.obstacle_types:
        if kind.action not in capabilities:
            out.append(
                ScenarioWarning(
                    kind.location or here,
                    f"obstacle type '{kind.name}' is resolved by '{kind.action}', which no agent "
                    f"has; capabilities are: {_names(capabilities)}",
                )
            )
    for obstacle in scenario.hidden:
        kind = scenario.obstacle_type(obstacle.type)
        states = set(scenario.resolution_states(obstacle))
        able = [a for a in scenario.agents if kind.action in a.capabilities]
        if any(
            reachable_cells(scenario.grid, a.motion, [start_state(a.motion, a.start, a.heading)])
            & states
            for a in able
        ):
            continue
        why = (
            f"no agent has '{kind.action}'"
            if not able
            else f"no agent with '{kind.action}' can reach a cell it is resolved from"
        )
        out.append(
            ScenarioWarning(
                obstacle.location or here,
                f"hidden {obstacle.type} at cell {obstacle.cell} cannot be resolved by any agent "
                f"({why}): the run will need an operator",
            )
        )
    for agent in scenario.agents:
        for capability in sorted(agent.capabilities):
            # flying is no action on an obstacle: it says which agents can collide
            if capability not in actions and capability != FLY:
                out.append(
                    ScenarioWarning(
                        agent.location or here,
                        f"capability '{capability}' of agent '{agent.name}' resolves no obstacle "
                        f"type; obstacle types' actions are: {_names(actions)}",
                    )
                )
    return out


def _names(names: Sequence[str]) -> str:
    return ", ".join(names) if names else "(none)"
