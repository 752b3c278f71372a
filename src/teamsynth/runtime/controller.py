"""What a run needs of an agent's controller, whatever steps it.

Two kinds implement it: `AutomatonController` (runtime/automaton_controller.py), an explicit
automaton from either backend, solved by graph search or on BDDs; and `SymbolicController`
(runtime/symbolic_controller.py), the builtin engine's strategy stepped on its BDDs, for specs
whose inputs the coordination layer sets at run time. The executor and the coordination modes
use controllers only through this protocol; tests/support/controller_contract.py holds every
kind to it.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from typing import Protocol, Self

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.errors import TeamsynthError
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State


class ControllerError(TeamsynthError):
    """A controller that has no move for the state an agent is in and what it observes."""


class Controller(Protocol):
    """An agent's controller for one objective, standing on the agent's current state.

    Immutable: a move returns the controller moved, and the run keeps whichever it takes."""

    @property
    def agent(self) -> str: ...

    @property
    def objective(self) -> Objective: ...

    @property
    def encoding(self) -> AgentEncoding:
        """The spec's variables: how the run tells the controller what the agent observes."""
        ...

    @property
    def avoided(self) -> tuple[int, ...]:
        """The cells this controller's spec avoids (eq. 1 and eq. 3)."""
        ...

    @property
    def state(self) -> State:
        """The agent's motion state the controller stands on."""
        ...

    def values(self) -> dict[str, int | bool]:
        """Every spec variable's value in the current state."""
        ...

    def propose(self, observed: Mapping[str, int | bool]) -> tuple[State, Self]:
        """The state the strategy moves to next given the inputs observed, and this controller
        moved there; ControllerError when it has no move for them."""
        ...

    def accepts(self, state: State, inputs: Mapping[str, int | bool]) -> Self | None:
        """The controller to keep once the agent has moved to `state` by a move its strategy
        did not choose (a safe action), or None if that move would leave the winning set of
        its spec. A controller that cannot follow such a move answers itself, and the run
        replaces it (resynthesis)."""
        ...

    def memory(self) -> Hashable:
        """What its next moves depend on besides what it observes: equal memories on equal
        states and observations make equal moves (the run's livelock check compares them)."""
        ...
