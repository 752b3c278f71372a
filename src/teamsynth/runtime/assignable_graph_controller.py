"""A controller that steps an assignable spec's strategy solved by explicit search
(synth/assignable_graph.py): the same moves as stepping the fixpoints' strategy on its BDDs
(`SymbolicController`), the first layer's least output, without a BDD in sight."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.runtime.controller import ControllerError
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State, cell_of
from teamsynth.synth.assignable_graph import AssignableStrategy, Step


@dataclass(frozen=True)
class AssignableGraphController:
    agent: str
    objective: Objective
    encoding: AgentEncoding
    strategy: AssignableStrategy
    avoided: tuple[int, ...]
    step: Step

    @staticmethod
    def started(
        agent: str, objective: Objective, strategy: AssignableStrategy
    ) -> AssignableGraphController:
        """On the spec's initial state: not held, unassigned, the goal input on the start."""
        compiled = strategy.game.agent.compiled
        here = cell_of(compiled.start)
        first = Step(strategy.initial, False, here)
        if not strategy.winning[first.x]:
            raise ControllerError(f"{agent}'s strategy has no initial winning state")
        return AssignableGraphController(
            agent, objective, compiled.encoding, strategy, compiled.avoided, first
        )

    def values(self) -> dict[str, int | bool]:
        return self.strategy.values(self.step)

    @property
    def state(self) -> State:
        return self.encoding.state(self.values())

    def propose(self, inputs: Mapping[str, int | bool]) -> tuple[State, AssignableGraphController]:
        moved = self.strategy.move(self.step, inputs)
        if moved is None:
            raise ControllerError(
                f"{self.agent}'s strategy has no move for inputs {dict(inputs)} from {self.state}"
            )
        controller = dataclasses.replace(self, step=moved)
        return controller.state, controller

    def accepts(
        self, state: State, inputs: Mapping[str, int | bool]
    ) -> AssignableGraphController | None:
        """This controller moved to `state`, if the spec allows that move and it lands in
        the winning set (the guarantee pursued kept); else None."""
        landed = self.strategy.landing(self.step, inputs, state)
        return None if landed is None else dataclasses.replace(self, step=landed)

    def memory(self) -> Step:
        """The agent state, the goal inputs and the guarantee pursued."""
        return self.step
