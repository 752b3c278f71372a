"""The executor: ticks of a run, with the coordination layer between an agent's plan and
its move (the paper's Fig. 2 and Algorithm 1).

In a tick the agents move one after another in the scenario's order, each seeing the others'
current cells. An agent's turn: its controller proposes the next state; environment
characterization discovers hidden obstacles and checks the move; an agent standing where it
can resolve a known obstacle does so; a violating move is replaced by safe action replanning,
then violation resolution and task replanning decide who does what; agents whose
specification changed are resynthesized from the states they are in.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field

from teamsynth import __version__
from teamsynth.compiler.compile import State
from teamsynth.runtime import environment_characterization as ec
from teamsynth.runtime.assignable import AssignableCoordination
from teamsynth.runtime.controller import Controller, ControllerError
from teamsynth.runtime.resynthesis import (
    Coordination,
    ResynthesisCoordination,
    Synthesis,
    SynthesisRecord,
)
from teamsynth.runtime.safe_action_replanning import safe_actions
from teamsynth.runtime.symbolic_controller import Stepper, SymbolicController
from teamsynth.runtime.task_replanning import WAIT, Frame, ObjectiveStack, helping
from teamsynth.runtime.trace import AgentSnapshot, Tick, Trace, event, world_record
from teamsynth.runtime.violation_resolution import RULES, assign
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import Agent, Motion, Objective, Scenario
from teamsynth.scenario.motion import Pose, cell_of
from teamsynth.synth.backend import get_backend
from teamsynth.synth.graph import GraphStrategy
from teamsynth.synth.result import SynthOptions

COORDINATION = ("resynthesis", "assignable")

#: a run without --steps still ends: after this many ticks, as a step limit
MAX_TICKS = 10_000


class Outcome(enum.Enum):
    COMPLETED = "completed"
    STEP_LIMIT = "step limit"
    OPERATOR_NEEDED = "operator needed"
    DEADLOCK = "deadlock"

    @property
    def exit_code(self) -> int:
        return 0 if self in (Outcome.COMPLETED, Outcome.STEP_LIMIT) else 1


@dataclass(frozen=True)
class RunOptions:
    #: patrol cycles (A then B) every patrolling agent completes before the run ends
    cycles: int = 2
    steps: int | None = None
    sensing_range: int = 0
    assign: str = "nearest"
    #: "resynthesis" (the paper's Algorithm 1) or "assignable" (inputs set at run time)
    coordination: str = "resynthesis"
    #: ticks without any agent moving or any obstacle resolved before a deadlock is declared
    deadlock_ticks: int = 20
    backend: str = "builtin"
    synth: SynthOptions = field(default_factory=SynthOptions)

    def header(self) -> dict:
        return {
            "cycles": self.cycles,
            "steps": self.steps,
            "sensing_range": self.sensing_range,
            "assign": self.assign,
            "coordination": self.coordination,
            "deadlock_ticks": self.deadlock_ticks,
            "semantics": self.synth.semantics.value,
        }


@dataclass(frozen=True)
class RunResult:
    outcome: Outcome
    message: str
    trace: Trace
    syntheses: tuple[SynthesisRecord, ...]


@dataclass
class Progress:
    """An agent's progress on its own objective (kept across pushes and pops)."""

    scout: bool = False
    cycles: int = 0
    visited: int = 0


class _OperatorNeeded(Exception):
    def __init__(self, message: str, **fields: object):
        super().__init__(message)
        self.message = message
        self.fields = fields


def simulate(
    scenario: Scenario,
    options: RunOptions = RunOptions(),
    on_tick: Callable[[Tick, World], None] | None = None,
) -> RunResult:
    """Run `scenario` until it completes, needs an operator, deadlocks or hits the step limit."""
    if options.assign not in RULES:
        raise ValueError(f"unknown assignment rule '{options.assign}'")
    if options.coordination not in COORDINATION:
        raise ValueError(f"unknown coordination '{options.coordination}'")
    return _Run(scenario, options, on_tick).run()


def _start_state(agent: Agent) -> State:
    if agent.motion is Motion.HEADING and agent.heading is not None:
        return Pose(agent.start, agent.heading, False)
    return agent.start


class _Run:
    def __init__(self, scenario: Scenario, options: RunOptions, on_tick):
        self.scenario = scenario
        self.options = options
        self.on_tick = on_tick
        self.backend = get_backend(options.backend)
        self.world = World.initial(scenario)
        self.states: dict[str, State] = {a.name: _start_state(a) for a in scenario.agents}
        self.objectives: dict[str, Objective] = {a.name: a.objective for a in scenario.agents}
        self.controllers: dict[str, Controller] = {}
        self.progress = {a.name: Progress() for a in scenario.agents}
        self.stack = ObjectiveStack()
        self.stale: set[str] = set()
        self.events: list[dict] = []
        self.ticks: list[Tick] = []
        self.syntheses: list[SynthesisRecord] = []
        self.coordination: Coordination = (
            AssignableCoordination(self.backend)
            if options.coordination == "assignable"
            else ResynthesisCoordination()
        )

    # ---- the run ---------------------------------------------------------------------
    def run(self) -> RunResult:
        limit = self.options.steps if self.options.steps is not None else MAX_TICKS
        outcome, message, quiet = Outcome.STEP_LIMIT, f"stopped after {limit} ticks", 0
        try:
            self.coordination.start(self)
            self.record(0)
            for t in range(1, limit + 1):
                before = dict(self.states), dict(self.world.obstacles)
                for agent in self.scenario.agents:
                    self.turn(agent)
                quiet = (
                    0 if (dict(self.states), dict(self.world.obstacles)) != before else quiet + 1
                )
                if self.completed():
                    self.record(t)
                    outcome, message = Outcome.COMPLETED, self.completion_message()
                    break
                if quiet >= self.options.deadlock_ticks:
                    self.note("deadlock", ticks=quiet)
                    self.record(t)
                    outcome = Outcome.DEADLOCK
                    message = f"deadlock: no agent moved and nothing was resolved for {quiet} ticks"
                    break
                self.record(t)
        except _OperatorNeeded as e:
            self.note("operator_needed", **e.fields, reason=e.message)
            self.record(len(self.ticks))
            outcome, message = Outcome.OPERATOR_NEEDED, f"operator needed: {e.message}"
        header = {
            "type": "header",
            "scenario": self.scenario.name,
            "teamsynth": __version__,
            "backend": self.backend.name,
            "agents": [a.name for a in self.scenario.agents],
            "options": self.options.header(),
            "world": world_record(self.scenario),
        }
        end = {
            "type": "end",
            "outcome": outcome.value,
            "message": message,
            "ticks": self.ticks[-1].tick,
            "syntheses": len(self.syntheses),
            "synthesis_s": round(sum(s.seconds for s in self.syntheses), 6),
        }
        trace = Trace(header, tuple(self.ticks), end)
        return RunResult(outcome, message, trace, tuple(self.syntheses))

    def record(self, t: int) -> None:
        agents = {}
        for a in self.scenario.agents:
            state = self.states[a.name]
            heading = state.heading.value if isinstance(state, Pose) else None
            goal = self.goal_label(a.name)
            agents[a.name] = AgentSnapshot(cell_of(state), heading, goal, self.stack.depth)
        tick = Tick(t, agents, tuple(self.events))
        self.events = []
        self.ticks.append(tick)
        if self.on_tick is not None:
            self.on_tick(tick, self.world)

    def completed(self) -> bool:
        return self.stack.depth == 0 and all(self.done(a) for a in self.scenario.agents)

    def done(self, agent: Agent) -> bool:
        p, objective = self.progress[agent.name], agent.objective
        if objective.kind == "patrol":
            return p.cycles >= self.options.cycles
        if objective.kind == "visit":
            return p.visited >= len(objective.cells)
        return True

    def completion_message(self) -> str:
        n = self.options.cycles
        return f"every agent completed its objective ({n} patrol cycle{'s' if n != 1 else ''})"

    def goal_label(self, name: str) -> str:
        objective = self.objectives[name]
        cells = list(objective.cells)
        if objective.kind == "patrol":
            target = cells[1] if self.progress[name].scout else cells[0]
            return f"patrol {cells} -> {target}"
        if objective.kind == "stay":
            if cells:
                return f"stay at {cells[0]}"
            return f"wait at {cell_of(self.states[name])}"
        if objective.kind == "reach":
            return f"resolve from {cells}"
        done = self.progress[name].visited
        if objective.kind == "visit" and objective == self.scenario.agent(name).objective:
            return (
                f"visit {cells} -> {cells[done]}" if done < len(cells) else f"visit {cells}: done"
            )
        return f"{objective.kind} {cells}"

    # ---- one agent's turn ------------------------------------------------------------
    def turn(self, agent: Agent) -> None:
        name = agent.name
        planned, node = self.plan(agent)
        here = cell_of(self.states[name])
        # discoveries and resolutions can change this agent's controller: plan again then
        for _ in range(len(self.world.obstacles) + 1):
            self.discover(agent, here, cell_of(planned))
            if not self.resolve_from(agent, here):
                break
            planned, node = self.plan(agent)
        obstacle = ec.violation(self.world, agent, cell_of(planned))
        if obstacle is None:
            self.states[name] = planned
            self.controllers[name] = self.controllers[name].moved_to(node)
        else:
            self.violated(agent, obstacle, planned)
        self.resolve_from(agent, cell_of(self.states[name]))
        self.account(agent)

    def plan(self, agent: Agent) -> tuple[State, object]:
        """The state the agent's controller moves to next, and the token that moves it."""
        for attempt in range(2):
            controller = self.controllers[agent.name]
            try:
                values, token = controller.propose(self.inputs(agent))
            except ControllerError as e:
                if attempt or not self.coordination.resynthesizes:
                    raise self.operator_needed(agent.name, e.message) from None
                self.stale.add(agent.name)  # the observation left the automaton: start afresh
                self.refresh()
                continue
            return controller.encoding.state(values), token
        raise AssertionError("unreachable")

    def inputs(self, agent: Agent) -> dict[str, int | bool]:
        """What the agent's controller is told: the other agents' cells it observes, and in
        assignable mode the wait and goal inputs the coordination layer sets."""
        controller = self.controllers[agent.name]
        cells = {n: cell_of(s) for n, s in self.states.items()}
        observed: dict[str, int | bool] = dict(controller.encoding.input_values(cells))
        observed.update(self.coordination.inputs(self, agent))
        return observed

    def accepts(self, agent: Agent, candidate: State) -> bool:
        """A safe action must leave the agent inside the winning set of the spec it runs
        now. Known only where the builtin engine's strategy is at hand; a SLUGS automaton
        does not record its winning set, so there every allowed move is taken as safe."""
        controller = self.controllers[agent.name]
        inputs = self.inputs(agent)
        if isinstance(controller, SymbolicController):
            jumped = controller.jumped_to(candidate, inputs)
            if jumped is not None:
                self.controllers[agent.name] = jumped
            return jumped is not None
        if controller.symbolic is None:
            return True
        if isinstance(controller.symbolic, GraphStrategy):
            return controller.symbolic.admits(controller.values(), candidate)
        stepper = Stepper(controller.symbolic)
        symbolic = SymbolicController(
            agent.name,
            controller.objective,
            controller.encoding,
            stepper,
            controller.avoided,
            controller.bits(),
        )
        return symbolic.jumped_to(candidate, inputs) is not None

    def discover(self, agent: Agent, here: int, planned: int) -> None:
        for o in ec.discoveries(self.world, here, planned, self.options.sensing_range):
            self.world = self.world.discover(o.cell)
            self.note(
                "discovered", agent=agent.name, cell=o.cell, obstacle=o.type, **{"from": here}
            )

    def resolve_from(self, agent: Agent, here: int) -> bool:
        """Resolve every known obstacle `agent` can resolve from `here`; True if any."""
        resolved = self.world.resolvable_from(agent, here)
        for o in resolved:
            self.world, outcome = self.world.resolve(o.cell)
            self.note(
                "resolved",
                agent=agent.name,
                cell=o.cell,
                obstacle=o.type,
                outcome=outcome,
                **{"from": here},
            )
            self.stack = self.stack.mark_resolved(o.cell)
        if resolved:
            self.stack, popped = self.stack.pop_resolved()
            for frame in popped:
                self.objectives.update(frame.saved)
                self.note("objectives_popped", depth=self.stack.depth, objectives=self.labels())
            self.refresh()
        return bool(resolved)

    def violated(self, agent: Agent, obstacle: Obstacle, planned: State) -> None:
        name = agent.name
        state = self.states[name]
        for candidate in safe_actions(self.world, agent, state):
            self.discover(agent, cell_of(state), cell_of(candidate))
            if not self.world.known_blocks(agent, cell_of(candidate)) and self.accepts(
                agent, candidate
            ):
                break
        else:
            raise self.operator_needed(
                name, f"{name} has no safe move at cell {cell_of(state)}", obstacle
            )
        self.note(
            "move_replaced",
            agent=name,
            planned=cell_of(planned),
            safe=cell_of(candidate),
            obstacle=obstacle.type,
            cell=obstacle.cell,
        )
        self.states[name] = candidate
        self.stale.add(name)
        if obstacle.status is Status.WALL and not self.coordination.resynthesizes:
            # the spec never learns the wall: each time its strategy heads into it, safe
            # action replanning turns the agent away again, inside the winning set
            return
        if obstacle.status is Status.WALL or self.stack.frame_for(obstacle.cell) is not None:
            if obstacle.status is not Status.WALL:
                self.objectives[name] = WAIT  # someone is already resolving it: wait too
            self.refresh()
            return
        action = self.world.action(obstacle)
        self.note(
            "help_requested",
            agent=name,
            cell=obstacle.cell,
            obstacle=obstacle.type,
            action=action,
        )
        chosen = assign(self.world, obstacle, self.states, name, self.options.assign)
        if chosen is None:
            raise self.operator_needed(
                name,
                f"no agent can {action} the {obstacle.type} at cell {obstacle.cell}, which blocks "
                f"{name}'s objective {self.objective_text(self.objectives[name])}",
                obstacle,
            )
        self.note(
            "helper_assigned",
            agent=chosen.helper,
            cell=obstacle.cell,
            obstacle=obstacle.type,
            resolution_states=list(chosen.resolution_states),
            distance=chosen.distance,
        )
        self.stack = self.stack.push(
            Frame(obstacle.cell, name, chosen.helper, dict(self.objectives))
        )
        self.objectives[name] = WAIT
        self.objectives[chosen.helper] = helping(chosen.resolution_states)
        self.note("objectives_pushed", depth=self.stack.depth, objectives=self.labels())
        self.refresh()

    def account(self, agent: Agent) -> None:
        """Progress on the agent's own objective: eq. 6's scout flag, cycles, visits."""
        name, objective = agent.name, agent.objective
        cell, p = cell_of(self.states[name]), self.progress[name]
        if objective.kind == "patrol":
            a, b = objective.cells
            if cell == a and not p.scout:
                p.scout = True
                self.note("goal_reached", agent=name, cell=cell, cycles=p.cycles)
            elif cell == b and p.scout:
                p.scout, p.cycles = False, p.cycles + 1
                self.note("goal_reached", agent=name, cell=cell, cycles=p.cycles)
        elif objective.kind == "visit" and p.visited < len(objective.cells):
            if cell == objective.cells[p.visited]:
                p.visited += 1
                self.note(
                    "goal_reached",
                    agent=name,
                    cell=cell,
                    targets=p.visited,
                    of=len(objective.cells),
                )

    # ---- what the coordination modes call back ---------------------------------------
    def note(self, kind: str, **fields: object) -> None:
        """An event of this tick."""
        self.events.append(event(kind, **fields))

    def synthesized(self, s: Synthesis) -> None:
        """Count a synthesis and note it."""
        self.syntheses.append(s.record())
        self.note(
            "synthesis",
            agent=s.agent,
            objective=self.objective_text(s.objective),
            verdict=s.result.verdict.value,
            variables=s.result.sizes.variables,
            nodes=s.result.sizes.strategy_nodes,
            time_s=round(s.seconds, 6),
        )

    def refresh(self) -> None:
        """Task replanning's last step, by the coordination mode: resynthesize what changed,
        or set the inputs of specs synthesized once."""
        self.coordination.refresh(self)

    def operator_needed(
        self, name: str, message: str, obstacle: Obstacle | None = None
    ) -> _OperatorNeeded:
        """The end of the run, naming the agent, the obstacle (if any) and the objective."""
        return _OperatorNeeded(
            message,
            agent=name,
            cell=cell_of(self.states[name]) if obstacle is None else obstacle.cell,
            obstacle=None if obstacle is None else obstacle.type,
            objective=self.objective_text(self.objectives[name]),
        )

    def labels(self) -> dict[str, str]:
        return {a.name: self.objective_text(self.objectives[a.name]) for a in self.scenario.agents}

    @staticmethod
    def objective_text(objective: Objective) -> str:
        if objective.kind == "stay":
            return f"stay at {objective.cells[0]}" if objective.cells else "wait"
        if objective.kind == "reach":
            return f"reach one of {list(objective.cells)}"
        return f"{objective.kind} {list(objective.cells)}"
