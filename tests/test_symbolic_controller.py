"""The controller that steps the builtin engine's strategy on its BDDs (assignable
coordination) under the controller contract, its wait and goal inputs set as the run sets
them for an agent pursuing its own objective."""

from __future__ import annotations

import functools

from support.controller_contract import ControllerContract, ring
from teamsynth.compiler.assignable import AssignableAgent, compile_assignable
from teamsynth.runtime.controller import Controller
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.scenario.model import Scenario
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.result import SynthOptions


@functools.cache
def assignable(agent: str) -> AssignableAgent:
    return compile_assignable(ring(), agent)


class TestSymbolicController(ControllerContract):
    follows_safe_actions = True

    def start(self, scenario: Scenario, agent: str) -> SymbolicController:
        spec = assignable(agent)
        result = BuiltinBackend().solve(spec.compiled.spec(), SynthOptions(explicit=False))
        assert isinstance(result.symbolic, SymbolicStrategy), result.verdict
        compiled = spec.compiled
        return SymbolicController(
            agent,
            compiled.objective,
            compiled.encoding,
            Stepper(result.symbolic),
            compiled.avoided,
            initial_bits(result.symbolic),
        )

    def inputs(self, controller: Controller) -> dict[str, int | bool]:
        # go (no wait), no assigned goal: the agent's own objective
        return assignable(controller.agent).next_inputs(controller.values(), False, None)
