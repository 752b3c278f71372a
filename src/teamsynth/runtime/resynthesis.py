"""Synthesis at run time: compile an agent's spec from where it stands, solve it, and wrap
the automaton in a controller started on the agent's state."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.runtime.controller import Controller
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Objective
from teamsynth.spec.compile import State, compile_agent
from teamsynth.synth.backend import Backend
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict


@dataclass(frozen=True)
class Synthesis:
    agent: str
    objective: Objective
    result: SynthResult
    controller: Controller | None
    seconds: float


def synthesize(
    world: World,
    agent: str,
    objective: Objective,
    state: State,
    scout: bool,
    backend: Backend,
    options: SynthOptions,
) -> Synthesis:
    """The agent's controller for `objective` from `state`, with what the team knows now."""
    began = time.monotonic()
    compiled = compile_agent(world.scenario, agent, objective, world.known(), state, scout)
    result = backend.solve(compiled.spec(), options)
    controller = None
    if result.verdict is Verdict.REALIZABLE and result.strategy is not None:
        controller = Controller(
            agent, objective, compiled.encoding, result.strategy, compiled.avoided
        ).started_at(state)
    return Synthesis(agent, objective, result, controller, time.monotonic() - began)


def observed_inputs(controller: Controller, cells: Mapping[str, int]) -> dict[str, int]:
    """The controller's inputs as the agent observes them: other agents' cells."""
    inputs = getattr(controller.encoding, "inputs", ())
    names = inputs.values() if isinstance(inputs, Mapping) else inputs
    return {v.name: cells[v.name.removeprefix("cell_")] for v in names}
