"""The team state of a run: one immutable value that the executor replaces step by step, and
the decision that ends a run early (an operator is needed: the `operator_needed` event, which
names who is stuck, where, on what, and why)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from teamsynth.runtime.controller import Controller
from teamsynth.runtime.events import OperatorNeeded
from teamsynth.runtime.explained import blocked_explanation
from teamsynth.runtime.progress import Progress
from teamsynth.runtime.task_replanning import ObjectiveStack
from teamsynth.runtime.world import Obstacle, World
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State, cell_of


@dataclass(frozen=True)
class Team:
    world: World
    states: Mapping[str, State]
    #: each agent's controller, once there is one
    controllers: Mapping[str, Controller]
    objectives: Mapping[str, Objective]
    stack: ObjectiveStack
    progress: Mapping[str, Progress]
    #: agents whose state left their controller's automaton: to be resynthesized
    stale: frozenset[str] = frozenset()

    def replace(self, **changes: Any) -> Team:
        return dataclasses.replace(self, **changes)

    def moved(self, name: str, state: State, controller: Controller) -> Team:
        return self.replace(
            states={**self.states, name: state}, controllers={**self.controllers, name: controller}
        )

    def others(self, name: str) -> tuple[dict[str, State], dict[str, Objective]]:
        """The other agents' states and objectives."""
        states = {n: s for n, s in self.states.items() if n != name}
        return states, {n: o for n, o in self.objectives.items() if n != name}

    def operator_needed(
        self,
        name: str,
        reason: str,
        obstacle: Obstacle | None = None,
        explanation: Mapping[str, object] | None = None,
    ) -> OperatorNeeded:
        """The end of the run, naming the agent, the obstacle (if any) and the objective,
        with the explanation of why the objective is blocked where there is one."""
        return OperatorNeeded(
            name,
            cell_of(self.states[name]) if obstacle is None else obstacle.cell,
            None if obstacle is None else obstacle.type,
            self.objectives[name].describe(),
            reason,
            explanation,
        )

    def explained(self, name: str, why_no_teammate: str) -> Mapping[str, object] | None:
        """Why `name`'s objective is unrealizable with what is known now (explained.py)."""
        others, objectives = self.others(name)
        return blocked_explanation(
            self.world, name, self.objectives[name], self.states[name],
            self.progress[name].scout, others, objectives, why_no_teammate,
        )  # fmt: skip
