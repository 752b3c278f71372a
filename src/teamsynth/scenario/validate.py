"""Reachability under the motion models, and the warnings of `teamsynth check`.

Reachability is on the synthesis-time map: walls block, hidden obstacles do not (they are
unknown until run time). It searches the motion states the compiled spec has, with the moves
of `teamsynth.spec.motion` (the one definition of them), from the state the spec starts an
agent in: omni, its cell; heading, standing at its start heading, so that its first move is
forward or nothing, and an agent that starts facing a wall never moves.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from teamsynth.errors import Location
from teamsynth.scenario.model import Grid, Heading, Motion, Scenario
from teamsynth.spec.motion import Pose
from teamsynth.spec.motion import moves as motion_moves

#: a motion state: a cell (omni) or a Pose (heading)
State = int | Pose


def start_state(motion: Motion, cell: int, heading: Heading | None) -> State:
    """The state a compiled spec starts an agent in: its cell, or standing at its heading."""
    if motion is Motion.OMNI or heading is None:
        return cell
    return Pose(cell, heading, False)


def cell_of(state: State) -> int:
    return state.cell if isinstance(state, Pose) else state


def reachable(grid: Grid, motion: Motion, starts: Iterable[State]) -> frozenset[State]:
    """Every state some path of moves reaches from one of `starts` (the starts included)."""
    seen = set(starts)
    todo = deque(seen)
    while todo:
        for nxt in motion_moves(motion, grid, todo.popleft()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return frozenset(seen)


def first_unreachable(
    grid: Grid, motion: Motion, start: State, targets: Sequence[int]
) -> int | None:
    """The index of the first target no path reaches from the states where the previous
    target (or, for the first, `start`) was reached; None when the whole sequence is
    reachable."""
    states: frozenset[State] = frozenset({start})
    for i, target in enumerate(targets):
        at = frozenset(s for s in reachable(grid, motion, states) if cell_of(s) == target)
        if not at:
            return i
        states = at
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
            cell_of(s) in states
            for a in able
            for s in reachable(scenario.grid, a.motion, [start_state(a.motion, a.start, a.heading)])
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
            if capability not in actions:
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
