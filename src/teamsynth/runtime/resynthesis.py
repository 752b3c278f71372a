"""Synthesis at run time: compile an agent's spec from where it stands, solve it, and wrap
the automaton in a controller started on the agent's state; and the coordination mode built
on it, resynthesis (the paper's Algorithm 1)."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import Protocol

from teamsynth.compiler.compile import (
    CompiledAgent,
    SpecCompileError,
    compile_agent,
)
from teamsynth.errors import BackendFailure, SynthesisTimeout, UnsupportedSpec
from teamsynth.runtime import events
from teamsynth.runtime.automaton_controller import AutomatonController
from teamsynth.runtime.controller import Controller
from teamsynth.runtime.environment_characterization import blocking
from teamsynth.runtime.events import Event, OperatorNeeded
from teamsynth.runtime.observation import observed_inputs
from teamsynth.runtime.progress_choice import ProgressChoice
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController, initial_bits
from teamsynth.runtime.team import Team
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Agent, Objective, Patrol, Scenario, Sight
from teamsynth.scenario.motion import State, cell_of
from teamsynth.synth.agent import solve_agent
from teamsynth.synth.assignable_graph import AssignableStrategy
from teamsynth.synth.backend import Backend
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.order import current_order, merged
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

    def event(self) -> events.Synthesis:
        """The trace's record of it."""
        sizes = self.result.sizes
        return events.Synthesis(
            self.agent,
            self.objective.describe(),
            self.result.verdict.value,
            sizes.variables,
            sizes.strategy_nodes,
            round(self.seconds, 6),
        )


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
    stepped = compiled.encoding.other_cells and isinstance(backend, BuiltinBackend)
    if stepped:
        # stepped on its BDDs (`_progressing`): an explicit automaton would be built only to
        # be thrown away, and on a belief spec it costs as much as the solve. Its moves need
        # not be SLUGS's: unless asked for those, the attractor route's layers (a belief
        # Digit's door spec with collisions on: 337 CPre steps against 904)
        layers = options.strategy_layers or "attractor"
        options = dataclasses.replace(options, explicit=False, strategy_layers=layers)
    result = solve_agent(compiled, backend, options)
    controller: Controller | None = None
    if result.verdict is Verdict.REALIZABLE and stepped:
        controller = _progressing(compiled, objective, result)
    if controller is None and result.verdict is Verdict.REALIZABLE and result.strategy:
        controller = AutomatonController(
            agent,
            objective,
            compiled.encoding,
            result.strategy,
            compiled.avoided,
            # an assignable spec's explicit solution never comes this way (no automaton)
            symbolic=None if isinstance(result.symbolic, AssignableStrategy) else result.symbolic,
        ).started_at(state, _initial_inputs(compiled, state, others))
    return Synthesis(agent, objective, result, controller, time.monotonic() - began)


def _progressing(
    compiled: CompiledAgent, objective: Objective, result: SynthResult
) -> SymbolicController | None:
    """Under `others: avoid`, the strategy stepped on its BDDs with the progress-preferring
    choice among its moves (runtime/progress_choice.py: the extraction's least outputs would
    wait for teammates that wait too). None where the strategy is not in memory on BDDs (the
    slugs backend, a graph search): the automaton's own choice is kept there."""
    if not isinstance(result.symbolic, SymbolicStrategy):
        return None
    stepper = Stepper(result.symbolic)
    return SymbolicController(
        compiled.agent,
        objective,
        compiled.encoding,
        stepper,
        compiled.avoided,
        initial_bits(result.symbolic),
        prefer=ProgressChoice(compiled.grid),
    )


def undecided(s: Synthesis) -> None:
    """A synthesis the tool could not decide (a timeout, a backend's failure, a feature it
    lacks) ends the run as a tool failure, never as a coordination outcome."""
    failure = {
        Verdict.TIMEOUT: SynthesisTimeout,
        Verdict.BACKEND_ERROR: BackendFailure,
        Verdict.UNSUPPORTED: UnsupportedSpec,
    }.get(s.result.verdict)
    if failure is not None:
        said = s.result.message or s.result.verdict.value
        raise failure(f"{said}, synthesizing {s.agent}'s controller for {s.objective.describe()}")


def _initial_inputs(
    compiled: CompiledAgent, state: State, others: Mapping[str, State] | None
) -> dict[str, int]:
    """The start node must also agree with what the spec starts from: the other agents'
    cells, or through belief what the agent sees of them from where it starts."""
    if not others:
        return {}
    cells = {n: cell_of(s) for n, s in others.items()}
    return observed_inputs(compiled.encoding, cells, cell_of(state))


@dataclass(frozen=True)
class Update:
    """What a coordination mode decides: new controllers, the syntheses made for them (in
    order), the agents no longer stale, its own events, and an operator if one is needed."""

    controllers: Mapping[str, Controller] = field(default_factory=dict)
    syntheses: tuple[Synthesis, ...] = ()
    fresh: frozenset[str] = frozenset()
    events: tuple[Event, ...] = ()
    operator_needed: OperatorNeeded | None = None
    #: an agent whose objective a known obstacle makes unrealizable, and that obstacle: for
    #: violation resolution, as if the agent had met it at its next step
    blocked: tuple[str, Obstacle] | None = None
    #: why the team is deadlocked, where an objective is unrealizable only because of the
    #: teammates it keeps clear of (agents that cannot pass each other)
    deadlock: str | None = None


class Coordination(Protocol):
    """How task replanning reaches the controllers: the run calls `start` once, `refresh`
    whenever objectives or knowledge changed, and `inputs` before every step."""

    #: whether specs change at run time; if not, they never learn new walls (safe action
    #: replanning steers around them) and a controller with no move cannot be replaced
    resynthesizes: bool

    def start(self, team: Team) -> Update: ...

    def refresh(self, team: Team) -> Update: ...

    def inputs(self, team: Team, agent: Agent) -> dict[str, int | bool]: ...


def _kept_out(world: World, agent: Agent) -> str:
    """The known obstacles an agent keeps out of, for a message, e.g. " (it keeps out of the
    uncertain at 34, sensed not traversable)"."""
    said = [
        f"the {o.type} at {o.cell}"
        + (", sensed not traversable" if o.status is Status.WALL else "")
        for o in (world.obstacles[c] for c in world.avoided(agent))
    ]
    return f" (it keeps out of {'; '.join(said)})" if said else ""


def _keeps_clear(agent: Agent, team: Team) -> bool:
    """Whether the agent's spec models any teammate (observed or believed)."""
    return any(agent.model_of(n).sight is not Sight.IGNORE for n in team.states if n != agent.name)


def _alone(world: World, name: str) -> World:
    """`world` with agent `name` ignoring its teammates: whether they are what stops it."""
    s, replace = world.scenario, dataclasses.replace
    alone = {"others": "ignore", "teammates": ()}
    agents = tuple(replace(a, **alone) if a.name == name else a for a in s.agents)
    return replace(world, scenario=replace(s, agents=agents))


class ResynthesisCoordination:
    """The paper's Algorithm 1: a new spec, and a new controller, for every agent whose
    objective or known obstacles changed, or whose state left its automaton."""

    resynthesizes = True

    def __init__(self, scenario: Scenario, backend: Backend, options: SynthOptions):
        self.scenario = scenario
        self.backend = backend
        self.options = options
        #: per agent and kind of objective, the variable order its last solve on BDDs for
        #: such an objective settled on (`reuse_order`): a cache of the engine's, not run
        #: state; it changes no verdict and no move. By kind: a wait's order is a poor start
        #: for the patrol after it (bench/README.md has the figures)
        self._orders: dict[tuple[str, type[Objective]], tuple[str, ...]] = {}
        #: per agent, the order its last solve settled on, for a kind it has not pursued yet
        self._latest: dict[str, tuple[str, ...]] = {}

    def _start_order(self, name: str, objective: Objective) -> tuple[str, ...] | None:
        return self._orders.get((name, type(objective)), self._latest.get(name))

    def _synthesize(self, world: World, name: str, team: Team, keep: bool = True) -> Synthesis:
        """The agent's synthesis for its current objective from where it stands in `world`;
        `keep`: its order is the one the agent's next solve starts from (not so for a check
        in another world, whose spec may model fewer teammates)."""
        others, other_objectives = team.others(name)
        objective = team.objectives[name]
        scout = team.progress[name].scout if isinstance(objective, Patrol) else False
        options = self.options
        before = self._start_order(name, objective)
        if options.reuse_order and before is not None:
            options = dataclasses.replace(options, start_order=before)
        s = self._solve(
            world, name, objective, team.states[name], scout, options, others, other_objectives
        )
        if keep and isinstance(s.result.symbolic, SymbolicStrategy):
            learned = merged(current_order(s.result.symbolic.spec.mgr), before or ())
            self._orders[(name, type(objective))] = self._latest[name] = learned
        return s

    def _solve(
        self,
        world: World,
        name: str,
        objective: Objective,
        state: State,
        scout: bool,
        options: SynthOptions,
        others: Mapping[str, State],
        other_objectives: Mapping[str, Objective],
    ) -> Synthesis:
        """One synthesis, here and now; the live service's coordination overrides it to
        solve in a worker while the other agents keep their turns (live/pending.py)."""
        return synthesize(
            world, name, objective, state, scout, self.backend, options,
            others=others, other_objectives=other_objectives,
        )  # fmt: skip

    def start(self, team: Team) -> Update:
        return self.refresh(team)

    def inputs(self, team: Team, agent: Agent) -> dict[str, int | bool]:
        return {}

    def refresh(self, team: Team) -> Update:
        controllers: dict[str, Controller] = {}
        made: list[Synthesis] = []
        fresh: set[str] = set()

        def update(
            operator_needed: OperatorNeeded | None = None,
            blocked: tuple[str, Obstacle] | None = None,
            deadlock: str | None = None,
        ) -> Update:
            return Update(
                controllers, tuple(made), frozenset(fresh), (), operator_needed, blocked, deadlock
            )

        for agent in self.scenario.agents:
            name = agent.name
            current = team.controllers.get(name)
            objective = team.objectives[name]
            stale = name in team.stale
            if self.up_to_date(team, agent):
                continue
            try:
                s = self._synthesize(team.world, name, team)
            except SpecCompileError as e:
                # e.g. an agent that ignores others has walked onto one that avoids them
                return update(team.operator_needed(name, f"cannot respecify {name}: {e.message}"))
            undecided(s)
            made.append(s)
            if s.controller is not None:
                controllers[name] = s.controller
                fresh.add(name)
                continue
            obstacle = blocking(team.world, agent, partial(self.realizable, team, agent))
            if obstacle is not None:
                return update(blocked=(name, obstacle))
            if current is not None and current.objective == objective and not stale:
                # new knowledge made the objective impossible, but the old plan may never meet
                # it; environment characterization stops the agent if it does
                continue
            if _keeps_clear(agent, team) and self.realizable(team, agent, _alone(team.world, name)):
                kept = ", ".join(n for n in team.states if n != name)
                return update(
                    deadlock=f"{name} cannot meet its objective {objective.describe()} "
                    f"from cell {cell_of(team.states[name])} while keeping clear of {kept}, "
                    "though it could alone: its spec lets them stand in its way for ever"
                )
            why = None
            if s.result.verdict is Verdict.UNREALIZABLE:
                why = team.explained(name, "no known obstacle a teammate could resolve blocks it")
            return update(
                team.operator_needed(
                    name,
                    f"{name}'s objective {objective.describe()} is {s.result.verdict.value} "
                    f"from cell {cell_of(team.states[name])} with what is known now"
                    f"{_kept_out(team.world, agent)}",
                    explanation=why,
                )
            )
        return update()

    def up_to_date(self, team: Team, agent: Agent) -> bool:
        """Whether the agent's controller still serves its objective with what is known."""
        current = team.controllers.get(agent.name)
        return (
            current is not None
            and agent.name not in team.stale
            and current.objective == team.objectives[agent.name]
            and tuple(sorted(current.avoided)) == team.world.avoided(agent)
        )

    def realizable(self, team: Team, agent: Agent, world: World) -> bool:
        """Whether the agent's objective is realizable from where it stands in `world` (a
        check, not one of the run's syntheses)."""
        s = self._synthesize(world, agent.name, team, keep=False)
        undecided(s)
        return s.controller is not None
