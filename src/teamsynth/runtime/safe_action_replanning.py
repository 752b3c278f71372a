"""Safe action replanning: replace a violating move with a safe one, from the agent's
current state (never a teleport).

The candidates are the moves the agent's motion model allows from its current state that
enter no cell the agent now knows it cannot occupy. A safe action must also not trap the
agent: Digit, once stopped facing the obstacle or a wall, could never move again. So each
candidate is scored by the number of cells the agent can still reach once standing where the
move leaves it, and the best wins; ties go to staying put (stay, or stop), then to the motion
model's order (omni: N, E, S, W; heading: forward, left, right). The first candidate that
stays clear of what looking at it discovers, and that the agent's controller accepts (it
stays inside the winning set), is the replacement.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from teamsynth.runtime.environment_characterization import environment_characterization
from teamsynth.runtime.world import Obstacle, World
from teamsynth.scenario.model import Agent
from teamsynth.scenario.motion import HEADINGS, Pose, State, cell_of, left_of, moves, right_of


def resting(state: State) -> State:
    """The state once the agent stands still there."""
    return state._replace(moving=False) if isinstance(state, Pose) else state


def reachable_cells(world: World, agent: Agent, start: State) -> frozenset[int]:
    """Cells reachable from `start` under the agent's motion model and what is known now."""
    return frozenset(world.cell_distances(agent, start))


def _preference(world: World, state: State, candidate: State) -> int:
    """0 for staying put, then the motion model's order of moves."""
    if cell_of(candidate) == cell_of(state):
        return 0
    if isinstance(state, Pose) and isinstance(candidate, Pose):
        order = (state.heading, left_of(state.heading), right_of(state.heading))
        return 1 + order.index(candidate.heading)
    grid = world.scenario.grid
    return 1 + [grid.neighbour(cell_of(state), h) for h in HEADINGS].index(cell_of(candidate))


def safe_actions(world: World, agent: Agent, state: State) -> list[State]:
    """Every candidate replacement move, best first (see the module docstring)."""
    grid = world.scenario.grid
    options = [
        s for s in moves(agent.motion, grid, state) if not world.known_blocks(agent, cell_of(s))
    ]
    return sorted(
        options,
        key=lambda s: (
            -len(reachable_cells(world, agent, resting(s))),
            _preference(world, state, s),
        ),
    )


C = TypeVar("C")


@dataclass(frozen=True)
class SafeAction(Generic[C]):
    """Safe action replanning's decision: the replacement move and the controller standing
    on it (both None: there is no safe move), with what looking for it discovered."""

    move: State | None
    controller: C | None
    discovered: tuple[Obstacle, ...]
    world: World


def safe_action_replanning(
    world: World,
    agent: Agent,
    state: State,
    sensing_range: int,
    admit: Callable[[State], C | None],
) -> SafeAction[C]:
    """The best safe move from `state`; `admit` gives the agent's controller moved onto a
    candidate, or None where the candidate leaves its winning set."""
    here, found = cell_of(state), list[Obstacle]()
    for candidate in safe_actions(world, agent, state):
        look = environment_characterization(world, agent, here, cell_of(candidate), sensing_range)
        found += look.discovered
        world = look.world
        if not world.known_blocks(agent, cell_of(candidate)):
            controller = admit(candidate)
            if controller is not None:
                return SafeAction(candidate, controller, tuple(found), world)
    return SafeAction(None, None, tuple(found), world)
