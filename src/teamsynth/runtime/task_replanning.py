"""Task replanning: the objective stack, and the objectives it hands out.

When an agent is blocked, a frame is pushed for the conflict: it saves the objectives of the
agents it concerns (the blocked agent, the helper, and any agent that later waits for the same
obstacle); the blocked agent waits where it stands and the helper heads for the obstacle's
resolution states (the paper's eq. 8/10). When a frame's obstacle is resolved the frame is
marked, and it pops, restoring the objectives it saved, as soon as no frame above it concerns
one of its agents. So a chain of conflicts (the helper itself blocked) unwinds in order, while
conflicts that share no agent are resolved independently: each agent resumes as soon as the
obstacle blocking it is resolved.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from teamsynth.runtime.events import Event, ObjectivesPopped, ObjectivesPushed
from teamsynth.scenario.model import Objective, Reach, Wait

#: wait where the agent stands when the objective is synthesized
WAIT = Wait()


def helping(resolution_states: tuple[int, ...]) -> Objective:
    """Reach one of the obstacle's resolution states (eq. 8/10)."""
    return Reach(tuple(resolution_states))


@dataclass(frozen=True)
class Frame:
    obstacle: int
    blocked: str
    helper: str
    #: the objective each agent this frame concerns had before it took part
    saved: Mapping[str, Objective]
    resolved: bool = False

    def shares_agents(self, other: Frame) -> bool:
        return not self.saved.keys().isdisjoint(other.saved.keys())


@dataclass(frozen=True)
class ObjectiveStack:
    frames: tuple[Frame, ...] = ()

    @property
    def depth(self) -> int:
        return len(self.frames)

    def frame_for(self, obstacle: int) -> Frame | None:
        return next((f for f in self.frames if f.obstacle == obstacle and not f.resolved), None)

    def push(self, frame: Frame) -> ObjectiveStack:
        return ObjectiveStack((*self.frames, frame))

    def mark_resolved(self, obstacle: int) -> ObjectiveStack:
        return ObjectiveStack(
            tuple(
                dataclasses.replace(f, resolved=True) if f.obstacle == obstacle else f
                for f in self.frames
            )
        )

    def joined(self, obstacle: int, agent: str, objective: Objective) -> ObjectiveStack:
        """`agent`, whose objective was `objective`, waits for the frame of `obstacle` too."""
        return ObjectiveStack(
            tuple(
                dataclasses.replace(f, saved={agent: objective, **f.saved})
                if f.obstacle == obstacle and not f.resolved
                else f
                for f in self.frames
            )
        )

    def pop_resolved(self) -> tuple[ObjectiveStack, list[tuple[Frame, int]]]:
        """The stack without the resolved frames that no frame above concerns (looked at from
        the top, so a chain unwinds at once), and each popped frame with the depth left after
        it popped."""
        frames = list(self.frames)
        popped = []
        for i in reversed(range(len(frames))):
            frame = frames[i]
            if frame.resolved and not any(frame.shares_agents(f) for f in frames[i + 1 :]):
                del frames[i]
                popped.append((frame, len(frames)))
        return ObjectiveStack(tuple(frames)), popped


@dataclass(frozen=True)
class Replan:
    """Task replanning's decision: every agent's objectives, the stack, and their events."""

    objectives: Mapping[str, Objective]
    stack: ObjectiveStack
    events: tuple[Event, ...] = ()


def labels(objectives: Mapping[str, Objective]) -> dict[str, str]:
    return {name: o.describe() for name, o in objectives.items()}


def wait_for_help(
    objectives: Mapping[str, Objective],
    stack: ObjectiveStack,
    obstacle: int,
    blocked: str,
    helper: str,
    resolution_states: tuple[int, ...],
) -> Replan:
    """A new conflict: save everyone's objectives; `blocked` waits, `helper` heads for the
    obstacle's resolution states."""
    saved = {name: objectives[name] for name in (blocked, helper)}
    stack = stack.push(Frame(obstacle, blocked, helper, saved))
    now = {**objectives, blocked: WAIT, helper: helping(resolution_states)}
    pushed = ObjectivesPushed(stack.depth, labels(now))
    return Replan(now, stack, (pushed,))


def wait_with_others(
    objectives: Mapping[str, Objective], stack: ObjectiveStack, obstacle: int, blocked: str
) -> Replan:
    """A conflict someone is already resolving: `blocked` waits for it too, and resumes what
    it did when the frame pops."""
    stack = stack.joined(obstacle, blocked, objectives[blocked])
    return Replan({**objectives, blocked: WAIT}, stack)


def after_resolution(
    objectives: Mapping[str, Objective], stack: ObjectiveStack, resolved: Iterable[int]
) -> Replan:
    """Mark the frames of the resolved obstacles and pop those that can pop, each restoring
    the objectives it saved; each pop's event gives the depth and objectives it left."""
    for cell in resolved:
        stack = stack.mark_resolved(cell)
    stack, popped = stack.pop_resolved()
    now = dict(objectives)
    events: list[Event] = []
    for frame, depth in popped:
        now.update(frame.saved)
        events.append(ObjectivesPopped(depth, labels(now)))
    return Replan(now, stack, tuple(events))
