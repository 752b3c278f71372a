"""Task replanning: the objective stack, and the objectives it hands out.

When an agent is blocked, every agent's objectives are pushed (one frame per conflict); the
blocked agent waits where it stands and the helper heads for the obstacle's resolution states
(the paper's eq. 8/10). When a frame's obstacle is resolved the frame is marked; resolved
frames are popped from the top, each restoring the objectives it saved, so a chain of
conflicts (the helper itself blocked) unwinds in order.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from teamsynth.runtime.trace import event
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
    #: every agent's objective before this frame was pushed
    saved: Mapping[str, Objective]
    resolved: bool = False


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

    def pop_resolved(self) -> tuple[ObjectiveStack, list[Frame]]:
        """The stack without its resolved top frames, and those frames, top first."""
        frames = list(self.frames)
        popped = []
        while frames and frames[-1].resolved:
            popped.append(frames.pop())
        return ObjectiveStack(tuple(frames)), popped


@dataclass(frozen=True)
class Replan:
    """Task replanning's decision: every agent's objectives, the stack, and their events."""

    objectives: Mapping[str, Objective]
    stack: ObjectiveStack
    events: tuple[dict[str, Any], ...] = ()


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
    stack = stack.push(Frame(obstacle, blocked, helper, dict(objectives)))
    now = {**objectives, blocked: WAIT, helper: helping(resolution_states)}
    pushed = event("objectives_pushed", depth=stack.depth, objectives=labels(now))
    return Replan(now, stack, (pushed,))


def wait_with_others(
    objectives: Mapping[str, Objective], stack: ObjectiveStack, blocked: str
) -> Replan:
    """A conflict someone is already resolving: `blocked` waits for it too."""
    return Replan({**objectives, blocked: WAIT}, stack)


def after_resolution(
    objectives: Mapping[str, Objective], stack: ObjectiveStack, resolved: Iterable[int]
) -> Replan:
    """Mark the frames of the resolved obstacles and pop the resolved top frames, each
    restoring the objectives it saved."""
    for cell in resolved:
        stack = stack.mark_resolved(cell)
    stack, popped = stack.pop_resolved()
    now = dict(objectives)
    events = []
    for frame in popped:
        now.update(frame.saved)
        events.append(event("objectives_popped", depth=stack.depth, objectives=labels(now)))
    return Replan(now, stack, tuple(events))
