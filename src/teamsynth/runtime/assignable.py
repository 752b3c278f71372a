"""Assignable coordination, the paper's alternative to resynthesis: every agent's spec is
synthesized once with wait and goal inputs (`teamsynth.compiler.assignable`), its strategy is
stepped in memory, and task replanning sets those inputs instead of changing specs."""

from __future__ import annotations

import dataclasses
import time

from teamsynth.compiler.assignable import AssignableAgent, compile_assignable
from teamsynth.errors import TeamsynthError
from teamsynth.runtime.assignable_graph_controller import AssignableGraphController
from teamsynth.runtime.events import Event, InputsSet
from teamsynth.runtime.resynthesis import Synthesis, Update, undecided
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.runtime.team import Team
from teamsynth.runtime.violation_resolution import nearest
from teamsynth.scenario.model import Agent, Reach, Scenario, Stay, Wait
from teamsynth.synth.assignable_graph import AssignableStrategy, solve_assignable
from teamsynth.synth.backend import Backend
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.result import SynthOptions, SynthResult


class AssignableCoordination:
    #: the specs never change, so they never learn an obstacle: safe action replanning
    #: steers around walls
    resynthesizes = False

    def __init__(self, scenario: Scenario, backend: Backend, options: SynthOptions):
        if not backend.capabilities.in_memory:
            raise TeamsynthError(
                "--coordination assignable needs a backend that keeps its strategies in memory, "
                f"as builtin does, not {backend.name}: they are stepped there, where an explicit "
                "automaton would have a successor per input"
            )
        self.scenario = scenario
        self.backend = backend
        self.options = dataclasses.replace(options, explicit=False)
        self.specs: dict[str, AssignableAgent] = {}
        #: what was last asked of each agent: (wait, goal cell or None)
        self.requests: dict[str, tuple[bool, int | None]] = {}

    def start(self, team: Team) -> Update:
        controllers: dict[str, SymbolicController | AssignableGraphController] = {}
        made: list[Synthesis] = []
        for agent in self.scenario.agents:
            # the synthesis time is all the run waits for: compiling, parsing and solving
            # (a step needs no more: it cofactors the strategy's layers)
            began = time.monotonic()
            spec = compile_assignable(self.scenario, agent.name)
            result = self._solve(spec)
            made.append(
                Synthesis(agent.name, agent.objective, result, None, time.monotonic() - began)
            )
            undecided(made[-1])
            controller = _controller(agent, spec, result)
            if controller is None:
                reason = f"{agent.name}'s assignable spec is {result.verdict.value}"
                return Update(
                    controllers,
                    tuple(made),
                    frozenset(),
                    (),
                    team.operator_needed(agent.name, reason),
                )
            self.specs[agent.name] = spec
            controllers[agent.name] = controller
            self.requests[agent.name] = (False, None)
        refreshed = self.refresh(team.replace(controllers={**team.controllers, **controllers}))
        return dataclasses.replace(refreshed, controllers=controllers, syntheses=tuple(made))

    def _solve(self, spec: AssignableAgent) -> SynthResult:
        """By explicit search where that is exact (synth/assignable_graph.py: the same
        winning set and moves as the fixpoints), else the backend on the spec's text."""
        if self.options.graph and isinstance(self.backend, BuiltinBackend):
            result = solve_assignable(spec, self.options)
            if result is not None:
                return result
        return self.backend.solve(spec.compiled.spec(), self.options)

    def refresh(self, team: Team) -> Update:
        """The blocked agent waits, the helper is sent to its nearest resolution state."""
        events: list[Event] = []
        for agent in self.scenario.agents:
            name, objective = agent.name, team.objectives[agent.name]
            goal = None
            if isinstance(objective, Reach):
                goal = nearest(team.world, agent, team.states[name], objective.targets)
            # a scenario's stay is held by the wait input too, as a blocked agent's wait is
            request = (isinstance(objective, Stay | Wait), goal)
            if request != self.requests[name]:
                self.requests[name] = request
                events.append(InputsSet(name, request[0], goal))
        return Update(fresh=frozenset(team.states), events=tuple(events))

    def inputs(self, team: Team, agent: Agent) -> dict[str, int | bool]:
        wait, goal = self.requests[agent.name]
        controller = team.controllers[agent.name]
        return self.specs[agent.name].next_inputs(controller.values(), wait, goal)


def _controller(
    agent: Agent, spec: AssignableAgent, result: SynthResult
) -> SymbolicController | AssignableGraphController | None:
    """The agent's controller on its strategy, or None without a strategy. On BDDs its move
    relations are not built: a step cofactors the strategy's layers (`Stepper.moves_from`)."""
    compiled = spec.compiled
    if isinstance(result.symbolic, AssignableStrategy):
        return AssignableGraphController.started(agent.name, agent.objective, result.symbolic)
    if not isinstance(result.symbolic, SymbolicStrategy):
        return None
    stepper = Stepper(result.symbolic)
    return SymbolicController(
        agent.name,
        agent.objective,
        compiled.encoding,
        stepper,
        compiled.avoided,
        initial_bits(stepper.strategy),
    )
