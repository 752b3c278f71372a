"""A controller that steps an explicit automaton from the state the agent is in.

The automaton comes from either backend, in memory or from a JSON file (SLUGS's own files
included). The rule wherever a choice exists, so that runs are deterministic:
- the start node is the first node, in id order, whose state is the agent's state (the
  initial nodes come first, as SLUGS numbers them);
- a step follows the first successor, in the node's `trans` order, whose inputs equal what
  the agent observes (with no inputs: the first successor).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.compiler.encoding import decode
from teamsynth.runtime.controller import ControllerError
from teamsynth.runtime.symbolic_controller import landing
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State
from teamsynth.slugs.automaton import Automaton
from teamsynth.synth.builtin import SymbolicStrategy
from teamsynth.synth.graph import GraphStrategy


@dataclass(frozen=True)
class AutomatonController:
    agent: str
    objective: Objective
    encoding: AgentEncoding
    automaton: Automaton
    #: cells this controller's spec avoids (eq. 1 and eq. 3)
    avoided: tuple[int, ...]
    node: int = 0
    #: the builtin engine's solved game behind the automaton, when there is one (on BDDs, or
    #: by graph search): it knows the winning set, which a safe action must stay inside
    symbolic: SymbolicStrategy | GraphStrategy | None = None

    def values(self, node: int | None = None) -> dict[str, int | bool]:
        n = self.node if node is None else node
        return decode(self.automaton.variables, self.automaton.nodes[n].state)

    @property
    def state(self) -> State:
        return self.encoding.state(self.values())

    def started_at(self, state: State, extra: Mapping[str, int | bool] = {}) -> AutomatonController:
        """This controller on the first node whose state is `state` (and `extra` values)."""
        want = {**self.encoding.values(state), **extra}
        for i in range(len(self.automaton.nodes)):
            values = self.values(i)
            if all(values.get(k) == v for k, v in want.items()):
                return dataclasses.replace(self, node=i)
        raise ControllerError(f"{self.agent}'s automaton has no node for state {state}")

    def successor(self, observed: Mapping[str, int | bool] = {}) -> int:
        """The node the automaton moves to next given the observed inputs."""
        for nxt in self.automaton.nodes[self.node].trans:
            values = self.values(nxt)
            if all(values.get(k) == v for k, v in observed.items()):
                return nxt
        raise ControllerError(
            f"{self.agent}'s automaton node {self.node} has no successor "
            f"for inputs {dict(observed)}"
        )

    def propose(self, observed: Mapping[str, int | bool] = {}) -> tuple[State, AutomatonController]:
        node = self.successor(observed)
        return self.encoding.state(self.values(node)), self.moved_to(node)

    def accepts(self, state: State, inputs: Mapping[str, int | bool]) -> AutomatonController | None:
        """Itself, if the move to `state` stays inside the winning set: no node of the
        automaton need stand where the move leads, so the run resynthesizes it. Known only
        where the builtin engine's game is at hand; a SLUGS automaton does not record its
        winning set, so there every move the motion model allows is taken as safe."""
        if isinstance(self.symbolic, GraphStrategy):
            safe = self.symbolic.admits(self.values(), state)
        elif isinstance(self.symbolic, SymbolicStrategy):
            safe = landing(self.symbolic, self.encoding, self.bits(), inputs, state) is not None
        else:
            safe = True
        return self if safe else None

    def bits(self) -> dict[str, bool]:
        """The current node's state, bit by bit."""
        return self.automaton.valuation(self.node)

    def memory(self) -> tuple[int, int]:
        """The automaton (one per synthesis; a run compares memories only between two
        syntheses) and the node."""
        return id(self.automaton), self.node

    def moved_to(self, node: int) -> AutomatonController:
        return dataclasses.replace(self, node=node)
