"""Assignable coordination, the paper's alternative to resynthesis: every agent's spec is
synthesized once with wait and goal inputs (`teamsynth.compiler.assignable`), its strategy is
stepped in memory, and task replanning sets those inputs instead of changing specs."""

from __future__ import annotations

import dataclasses
import time
from typing import Any

from teamsynth.compiler.assignable import AssignableAgent, compile_assignable
from teamsynth.errors import TeamsynthError
from teamsynth.runtime.resynthesis import Synthesis
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.runtime.violation_resolution import nearest
from teamsynth.scenario.model import Agent
from teamsynth.synth.backend import Backend


class AssignableCoordination:
    #: the specs never change, so they never learn an obstacle: safe action replanning
    #: steers around walls
    resynthesizes = False

    def __init__(self, backend: Backend):
        if backend.name != "builtin":
            raise TeamsynthError(
                "--coordination assignable needs the builtin backend: its strategies are "
                "stepped in memory, where an explicit automaton would have a successor per input"
            )
        self.specs: dict[str, AssignableAgent] = {}
        #: what was last asked of each agent: (wait, goal cell or None)
        self.requests: dict[str, tuple[bool, int | None]] = {}

    def start(self, run: Any) -> None:
        options = dataclasses.replace(run.options.synth, explicit=False)
        for agent in run.scenario.agents:
            # the synthesis time is all the run waits for: compiling, parsing, solving, and
            # the strategy's move relations (which the first step would otherwise build)
            began = time.monotonic()
            spec = compile_assignable(run.scenario, agent.name)
            result = run.backend.solve(spec.compiled.spec(), options)
            stepper = None
            if result.symbolic is not None:
                stepper = Stepper(result.symbolic)
                stepper.moves  # noqa: B018 - built now, inside the timing
            run.synthesized(
                Synthesis(agent.name, agent.objective, result, None, time.monotonic() - began)
            )
            if stepper is None:
                raise run.operator_needed(
                    agent.name, f"{agent.name}'s assignable spec is {result.verdict.value}"
                )
            compiled = spec.compiled
            self.specs[agent.name] = spec
            run.controllers[agent.name] = SymbolicController(
                agent.name,
                agent.objective,
                compiled.encoding,
                stepper,
                compiled.avoided,
                initial_bits(result.symbolic),
            )
            self.requests[agent.name] = (False, None)
        self.refresh(run)

    def refresh(self, run: Any) -> None:
        """The blocked agent waits, the helper is sent to its nearest resolution state."""
        for agent in run.scenario.agents:
            name, objective = agent.name, run.objectives[agent.name]
            goal = None
            if objective.kind == "reach":
                goal = nearest(run.world, agent, run.states[name], objective.cells)
            request = (objective.kind == "stay", goal)
            if request != self.requests[name]:
                self.requests[name] = request
                run.note("inputs_set", agent=name, wait=request[0], goal=goal)
        run.stale.clear()

    def inputs(self, run: Any, agent: Agent) -> dict[str, int | bool]:
        wait, goal = self.requests[agent.name]
        controller = run.controllers[agent.name]
        return self.specs[agent.name].next_inputs(controller.values(), wait, goal)
