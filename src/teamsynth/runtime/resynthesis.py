"""Synthesis at run time: compile an agent's spec from where it stands, solve it, and wrap
the automaton in a controller started on the agent's state."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.runtime.controller import Controller
from teamsynth.runtime.world import World, cell_of
from teamsynth.scenario.model import Objective
from teamsynth.spec.compile import AgentEncoding, State, compile_agent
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
    others: Mapping[str, State] | None = None,
    other_objectives: Mapping[str, Objective] | None = None,
) -> Synthesis:
    """The agent's controller for `objective` from `state`, with what the team knows now;
    `others` are the other agents' states and `other_objectives` what they pursue now (both
    matter only under `others: avoid`)."""
    began = time.monotonic()
    compiled = compile_agent(
        world.scenario,
        agent,
        objective,
        world.known(),
        state,
        scout,
        others=others,
        other_objectives=other_objectives,
    )
    result = backend.solve(compiled.spec(), options)
    controller = None
    if result.verdict is Verdict.REALIZABLE and result.strategy is not None:
        controller = Controller(
            agent,
            objective,
            compiled.encoding,
            result.strategy,
            compiled.avoided,
            symbolic=result.symbolic,
        ).started_at(state, _initial_inputs(compiled.encoding, others))
    return Synthesis(agent, objective, result, controller, time.monotonic() - began)


def _initial_inputs(encoding: AgentEncoding, others: Mapping[str, State] | None) -> dict[str, int]:
    """The start node must also agree with the other agents' cells the spec starts from."""
    if not others:
        return {}
    return encoding.input_values({n: cell_of(s) for n, s in others.items()})
