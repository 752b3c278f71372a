"""Violation resolution: decide who resolves the obstacle a blocked agent met.

A wall is nobody's to resolve: the agent's spec learns it (resynthesis) or safe action
replanning keeps steering around it (assignable mode). An obstacle a teammate is already on
the way to resolve needs no second helper: the blocked agent waits for it too, unless that
teammate itself waits, directly or through others, for the blocked agent (a helper meeting
the obstacle whose own helper it is helping); then waiting would close a circle, and the
agent keeps out of the obstacle instead. Otherwise the helper is chosen by a rule, and when
there is none an operator is needed.

The candidates are the agents, other than the blocked one, whose capabilities contain the
obstacle's action and that can reach one of the obstacle's resolution states, under their
motion models and what is known now. Rule `nearest` (default): the candidate with the fewest
moves to one; ties go to the name that sorts first. Rule `first`: the paper's Algorithm 1,
the first candidate in the scenario's order. With no candidate an operator is needed, told
the true reason: no agent has the capability, or the capable ones cannot reach a resolution
state.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.runtime.task_replanning import Frame, ObjectiveStack
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Agent
from teamsynth.scenario.motion import State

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


def capable(world: World, obstacle: Obstacle, blocked: str) -> tuple[Agent, ...]:
    """The agents other than `blocked` with the obstacle's action, in scenario order."""
    agents = world.scenario.agents
    return tuple(a for a in agents if a.name != blocked and world.can_resolve(a, obstacle))


def assign(
    world: World,
    obstacle: Obstacle,
    states: Mapping[str, State],
    blocked: str,
    rule: str = "nearest",
) -> Assignment | None:
    """The helper for `obstacle` under `rule`, or None when no agent can resolve it."""
    targets = world.scenario.resolution_states(obstacle.hidden)
    found = [
        Assignment(
            a.name, obstacle, targets, distance(world, a, states[a.name], frozenset(targets))
        )
        for a in capable(world, obstacle, blocked)
    ]
    reachable = [f for f in found if f.distance is not None]
    if rule == "first":
        return reachable[0] if reachable else None
    return min(reachable, key=lambda f: (f.distance, f.helper), default=None)


@dataclass(frozen=True)
class Avoid:
    """Nothing for this agent to wait for: a wall, or an obstacle whose helper waits for the
    agent itself; the agent keeps out of it."""

    obstacle: Obstacle


def waits_for(stack: ObjectiveStack, agent: str, other: str) -> bool:
    """Whether `agent` waits, directly or through a chain of helpers, for `other`."""
    seen, todo = set(), [agent]
    while todo:
        a = todo.pop()
        for f in stack.frames:
            if not f.resolved and f.blocked == a and f.helper not in seen:
                if f.helper == other:
                    return True
                seen.add(f.helper)
                todo.append(f.helper)
    return False


@dataclass(frozen=True)
class Join:
    """A teammate is already resolving the obstacle: the blocked agent waits for it too."""

    obstacle: Obstacle
    frame: Frame


@dataclass(frozen=True)
class Help:
    """A helper is asked to resolve the obstacle (`assignment` None: no agent can, and
    `capable` says why: empty, none has the action; else those that have it cannot reach a
    resolution state)."""

    obstacle: Obstacle
    action: str
    assignment: Assignment | None
    capable: tuple[str, ...] = ()

    def why_not(self, world: World) -> str:
        """Why no agent was assigned, naming the obstacle by type and cell."""
        o, action = self.obstacle, self.action
        what = f"the {o.type} at cell {o.cell}"
        if not self.capable:
            return f"no other agent has the capability to {action} {what}"
        who = " and ".join(", ".join(self.capable).rsplit(", ", 1))
        states = list(world.scenario.resolution_states(o.hidden))
        cannot = "it cannot" if len(self.capable) == 1 else "none of them can"
        return (
            f"{who} can {action} {what} but {cannot} reach any of its resolution states "
            f"{states} with what is known now"
        )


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
        if waits_for(stack, frame.helper, blocked):
            return Avoid(obstacle)
        return Join(obstacle, frame)
    able = tuple(a.name for a in capable(world, obstacle, blocked))
    chosen = assign(world, obstacle, states, blocked, rule)
    return Help(obstacle, world.action(obstacle), chosen, able)
