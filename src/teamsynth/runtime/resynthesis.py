"""Synthesis at run time: compile an agent's spec from where it stands, solve it, and wrap
the automaton in a controller started on the agent's state; and the coordination mode built
on it, resynthesis (the paper's Algorithm 1)."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from teamsynth.compiler.compile import AgentEncoding, SpecCompileError, State, compile_agent
from teamsynth.runtime.controller import Controller
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Agent, Objective
from teamsynth.scenario.motion import cell_of
from teamsynth.synth.agent import solve_agent
from teamsynth.synth.backend import Backend
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict


@dataclass(frozen=True)
class Synthesis:
    agent: str
    objective: Objective
    result: SynthResult
    controller: Controller | None
    seconds: float

    def record(self) -> SynthesisRecord:
        return SynthesisRecord(self.agent, self.objective, self.result.verdict, self.seconds)


@dataclass(frozen=True)
class SynthesisRecord:
    """What a run keeps of a synthesis once it is noted: not the result, whose strategy (a
    BDD manager, or a graph) would make memory grow with every resynthesis."""

    agent: str
    objective: Objective
    verdict: Verdict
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
    result = solve_agent(compiled, backend, options)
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


class Coordination(Protocol):
    """How task replanning reaches the controllers: the run calls `start` once, `refresh`
    whenever objectives or knowledge changed, and `inputs` before every step."""

    #: whether specs change at run time; if not, they never learn new walls (safe action
    #: replanning steers around them) and a controller with no move cannot be replaced
    resynthesizes: bool

    def start(self, run: Any) -> None: ...

    def refresh(self, run: Any) -> None: ...

    def inputs(self, run: Any, agent: Agent) -> dict[str, int | bool]: ...


class ResynthesisCoordination:
    """The paper's Algorithm 1: a new spec, and a new controller, for every agent whose
    objective or known obstacles changed, or whose state left its automaton."""

    resynthesizes = True

    def start(self, run: Any) -> None:
        self.refresh(run)

    def inputs(self, run: Any, agent: Agent) -> dict[str, int | bool]:
        return {}

    def refresh(self, run: Any) -> None:
        for agent in run.scenario.agents:
            name = agent.name
            current = run.controllers.get(name)
            objective = run.objectives[name]
            if (
                current is not None
                and name not in run.stale
                and current.objective == objective
                and tuple(sorted(current.avoided)) == run.world.avoided(agent)
            ):
                continue
            scout = run.progress[name].scout if objective.kind == "patrol" else False
            try:
                s = synthesize(
                    run.world,
                    name,
                    objective,
                    run.states[name],
                    scout,
                    run.backend,
                    run.options.synth,
                    others={n: st for n, st in run.states.items() if n != name},
                    other_objectives={n: o for n, o in run.objectives.items() if n != name},
                )
            except SpecCompileError as e:
                # e.g. an agent that ignores others has walked onto one that avoids them
                raise run.operator_needed(name, f"cannot respecify {name}: {e.message}") from None
            run.synthesized(s)
            if s.controller is not None:
                run.controllers[name] = s.controller
                run.stale.discard(name)
            elif current is not None and current.objective == objective and name not in run.stale:
                # new knowledge made the objective impossible, but the old plan may never meet
                # it; environment characterization stops the agent if it does
                continue
            else:
                raise run.operator_needed(
                    name,
                    f"{name}'s objective {run.objective_text(objective)} is "
                    f"{s.result.verdict.value} from cell {cell_of(run.states[name])} with what "
                    f"is known now",
                )
