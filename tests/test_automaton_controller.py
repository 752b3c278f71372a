"""The explicit automaton controller under the controller contract, in each form a run meets
it: with the builtin engine's game behind it, solved on BDDs or by graph search, and with the
automaton alone, as one read from a file is (SLUGS's automata carry no winning set)."""

from __future__ import annotations

import dataclasses

from support.controller_contract import ControllerContract
from teamsynth.runtime.automaton_controller import AutomatonController
from teamsynth.runtime.resynthesis import synthesize
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Scenario
from teamsynth.scenario.motion import start_state
from teamsynth.slugs.automaton import automaton_from_json, automaton_to_json
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.graph import GraphStrategy
from teamsynth.synth.result import SynthOptions


def synthesized(scenario: Scenario, name: str, graph: bool) -> AutomatonController:
    agent = scenario.agent(name)
    made = synthesize(
        World.initial(scenario),
        name,
        agent.objective,
        start_state(agent.motion, agent.start, agent.heading),
        False,
        BuiltinBackend(),
        SynthOptions(graph=graph),
    )
    assert made.controller is not None, made.result.verdict
    return made.controller


class TestAutomatonSolvedOnBdds(ControllerContract):
    def start(self, scenario: Scenario, agent: str) -> AutomatonController:
        controller = synthesized(scenario, agent, graph=False)
        assert isinstance(controller.symbolic, SymbolicStrategy)
        return controller


class TestAutomatonSolvedByGraphSearch(ControllerContract):
    def start(self, scenario: Scenario, agent: str) -> AutomatonController:
        controller = synthesized(scenario, agent, graph=True)
        assert isinstance(controller.symbolic, GraphStrategy)
        return controller


class TestAutomatonReadFromAFile(ControllerContract):
    knows_winning_set = False

    def start(self, scenario: Scenario, agent: str) -> AutomatonController:
        controller = synthesized(scenario, agent, graph=True)
        automaton = automaton_from_json(automaton_to_json(controller.automaton))
        return dataclasses.replace(controller, automaton=automaton, symbolic=None)
