"""One agent's controller: an explicit automaton stepped from the state the agent is in.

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
from typing import Any

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.compiler.encoding import decode
from teamsynth.errors import TeamsynthError
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State
from teamsynth.slugs.automaton import Automaton


class ControllerError(TeamsynthError):
    """An automaton that has no node or successor for the state an agent is in."""


@dataclass(frozen=True)
class Controller:
    agent: str
    objective: Objective
    encoding: AgentEncoding
    automaton: Automaton
    #: cells this controller's spec avoids (eq. 1 and eq. 3)
    avoided: tuple[int, ...]
    node: int = 0
    #: the builtin engine's strategy behind the automaton, when there is one: it knows the
    #: winning set, which a safe action must stay inside (synth.builtin.SymbolicStrategy)
    symbolic: Any = None

    def values(self, node: int | None = None) -> dict[str, int | bool]:
        n = self.node if node is None else node
        return decode(self.automaton.variables, self.automaton.nodes[n].state)

    @property
    def state(self) -> State:
        return self.encoding.state(self.values())

    def started_at(self, state: State, extra: Mapping[str, int | bool] = {}) -> Controller:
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

    def propose(self, observed: Mapping[str, int | bool] = {}) -> tuple[dict[str, int | bool], int]:
        """The values of the state the automaton moves to next, and its node."""
        node = self.successor(observed)
        return self.values(node), node

    def bits(self) -> dict[str, bool]:
        """The current node's state, bit by bit."""
        return self.automaton.valuation(self.node)

    def memory(self) -> tuple[int, int]:
        """What its next moves depend on: the automaton (one per synthesis; a run compares
        memories only between two syntheses) and the node."""
        return id(self.automaton), self.node

    def moved_to(self, node: int) -> Controller:
        return dataclasses.replace(self, node=node)
