"""Violation resolution: decide who resolves the obstacle a blocked agent met.

A wall is nobody's to resolve: the agent's spec learns it (resynthesis) or safe action
replanning keeps steering around it (assignable mode). An obstacle a teammate is already on
the way to resolve needs no second helper. Otherwise the helper is chosen by a rule, and when
there is none an operator is needed.

The candidates are the agents, other than the blocked one, whose capabilities contain the
obstacle's action. Rule `nearest` (default): the candidate with the fewest moves, under its
motion model and what is known now, to one of the obstacle's resolution states; ties go to
the name that sorts first; candidates that cannot reach one are skipped. Rule `first`: the
paper's Algorithm 1 literally, the first candidate in the scenario's order.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.compiler.compile import State
from teamsynth.runtime.task_replanning import Frame, ObjectiveStack
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Agent

RULES = ("nearest", "first")


@dataclass(frozen=True)
class Assignment:
    helper: str
    obstacle: Obstacle
    resolution_states: tuple[int, ...]
    #: moves from the helper's state to the nearest resolution state (None: none reachable)
    distance: int | None


def distance(world: World, agent: Agent, start: State, targets: frozenset[int]) -> int | None:
    """Fewest moves from `start` into one of `targets`, avoiding known blocked cells."""
    best = world.cell_distances(agent, start)
    return min((best[t] for t in targets if t in best), default=None)


def nearest(world: World, agent: Agent, start: State, targets: tuple[int, ...]) -> int | None:
    """The target cell the agent reaches in the fewest moves (ties: the lowest cell)."""
    best = world.cell_distances(agent, start)
    return min((t for t in targets if t in best), key=lambda t: (best[t], t), default=None)


def assign(
    world: World,
    obstacle: Obstacle,
    states: Mapping[str, State],
    blocked: str,
    rule: str = "nearest",
) -> Assignment | None:
    """The helper for `obstacle` under `rule`, or None when no agent can resolve it."""
    scenario = world.scenario
    targets = scenario.resolution_states(obstacle.hidden)
    able = [a for a in scenario.agents if a.name != blocked and world.can_resolve(a, obstacle)]
    found = [
        Assignment(
            a.name, obstacle, targets, distance(world, a, states[a.name], frozenset(targets))
        )
        for a in able
    ]
    if rule == "first":
        return found[0] if found else None
    reachable = [f for f in found if f.distance is not None]
    return min(reachable, key=lambda f: (f.distance, f.helper), default=None)


@dataclass(frozen=True)
class Avoid:
    """A wall: nothing to resolve, the agent keeps out of it."""

    obstacle: Obstacle


@dataclass(frozen=True)
class Join:
    """A teammate is already resolving the obstacle: the blocked agent waits for it too."""

    obstacle: Obstacle
    frame: Frame


@dataclass(frozen=True)
class Help:
    """A helper is asked to resolve the obstacle (`assignment` None: no agent can)."""

    obstacle: Obstacle
    action: str
    assignment: Assignment | None


Decision = Avoid | Join | Help


def violation_resolution(
    world: World,
    stack: ObjectiveStack,
    obstacle: Obstacle,
    states: Mapping[str, State],
    blocked: str,
    rule: str,
) -> Decision:
    """What is done about the known `obstacle` that blocks agent `blocked`."""
    if obstacle.status is Status.WALL:
        return Avoid(obstacle)
    frame = stack.frame_for(obstacle.cell)
    if frame is not None:
        return Join(obstacle, frame)
    return Help(obstacle, world.action(obstacle), assign(world, obstacle, states, blocked, rule))
