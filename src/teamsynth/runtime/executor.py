"""The executor: ticks of a run, with the coordination layer between an agent's plan and
its move (the paper's Fig. 2 and Algorithm 1).

The run holds one immutable team state (`team.Team`) and replaces it as the blocks decide.
In a tick the agents move one after another in the scenario's order, each seeing the others'
current cells. An agent's turn (`Execution.turn`), block by block:

- its controller proposes the next state;
- environment characterization (`environment_characterization`) discovers hidden obstacles
  and says which known obstacle the move violates; an agent standing where it can resolve a
  known obstacle does so, and task replanning (`task_replanning.after_resolution`) pops what
  that resolved;
- a violating move is replaced by safe action replanning (`safe_action_replanning`);
- violation resolution (`violation_resolution`) decides who resolves the obstacle, or that an
  operator is needed; task replanning (`task_replanning.wait_for_help`) pushes the conflict;
- the coordination mode (`resynthesis`, `assignable`) brings the controllers up to date with
  the objectives and what is known: resynthesis, or the inputs of specs synthesized once. A
  resynthesis that a known obstacle makes unrealizable goes back to violation resolution.

The run ends completed, at the --steps asked for, with an operator needed, in a deadlock or a
livelock, or at the tick limit.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field

from teamsynth import __version__
from teamsynth.compiler.compile import AgentEncoding
from teamsynth.runtime.assignable import AssignableCoordination
from teamsynth.runtime.controller import Controller, ControllerError
from teamsynth.runtime.deadlock_hold import (
    HOLD_AFTER,
    RELEASE_TRIES,
    Engaged,
    Hold,
    engage,
    passed,
    release,
    released,
    swap,
)
from teamsynth.runtime.deadlock_resolution import (
    Crossing,
    Yield,
    deadlock_resolution,
    hold,
    press_on,
    towards,
)
from teamsynth.runtime.environment_characterization import environment_characterization
from teamsynth.runtime.events import (
    Deadlock,
    Discovered,
    Event,
    HelperAssigned,
    HelpRequested,
    Livelock,
    MoveReplaced,
    OperatorNeeded,
    Resolved,
    TickLimit,
)
from teamsynth.runtime.observation import observed_inputs, observed_record
from teamsynth.runtime.progress import Progress, advance, done, goal
from teamsynth.runtime.progress_choice import targets_of
from teamsynth.runtime.resynthesis import (
    Coordination,
    ResynthesisCoordination,
    Synthesis,
    SynthesisRecord,
    Update,
)
from teamsynth.runtime.safe_action_replanning import safe_action_replanning
from teamsynth.runtime.task_replanning import (
    ObjectiveStack,
    Replan,
    after_resolution,
    wait_for_help,
    wait_with_others,
)
from teamsynth.runtime.team import Team
from teamsynth.runtime.trace import AgentSnapshot, Tick, Trace, world_record
from teamsynth.runtime.violation_resolution import (
    RULES,
    Assignment,
    Avoid,
    Help,
    Join,
    violation_resolution,
)
from teamsynth.runtime.world import Obstacle, World
from teamsynth.scenario.model import Agent, Scenario
from teamsynth.scenario.motion import Pose, State, cell_of, start_state
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions

COORDINATION = ("resynthesis", "assignable")

#: a run still ends when nothing else ends it: after this many ticks (--max-ticks)
MAX_TICKS = 10_000


class Outcome(enum.Enum):
    COMPLETED = "completed"
    #: the ticks asked for with --steps were run: a success
    STEP_LIMIT = "step limit"
    OPERATOR_NEEDED = "operator needed"
    DEADLOCK = "deadlock"
    #: agents kept moving without getting nearer their objectives
    LIVELOCK = "livelock"
    #: --max-ticks reached: the run did not end by itself, which is not a success
    TICK_LIMIT = "tick limit"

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
    #: the run ends, as not a success, after this many ticks
    max_ticks: int = MAX_TICKS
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
            "max_ticks": self.max_ticks,
            "semantics": self.synth.semantics.value,
        }


@dataclass(frozen=True)
class RunResult:
    outcome: Outcome
    message: str
    trace: Trace
    syntheses: tuple[SynthesisRecord, ...]


class RunEnded(Exception):
    """A block's decision that ends the run, from within a tick (`Execution.stopped` records it)."""


class _Deadlocked(RunEnded):
    """Ends the run where the coordination mode found agents that cannot pass each other."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class _Stop(RunEnded):
    """Ends the run from wherever a block decided that an operator is needed."""

    def __init__(self, decision: OperatorNeeded):
        super().__init__(decision.reason)
        self.decision = decision


def simulate(
    scenario: Scenario,
    options: RunOptions = RunOptions(),
    on_tick: Callable[[Tick, World], None] | None = None,
) -> RunResult:
    """Run `scenario` until it completes, needs an operator, deadlocks or hits the step limit."""
    return Execution(scenario, options, on_tick).run()


class Execution:
    """A run: the team state of the moment, the events of the tick, and what is recorded.
    The paper's blocks decide; the methods here apply their decisions to the team. `run`
    goes to the end at once (simulate); the live service steps it instead (`begin`, `tick`,
    `stopped`, `result`), one tick per round of robot reports."""

    def __init__(self, scenario: Scenario, options: RunOptions, on_tick):
        if options.assign not in RULES:
            raise ValueError(f"unknown assignment rule '{options.assign}'")
        if options.coordination not in COORDINATION:
            raise ValueError(f"unknown coordination '{options.coordination}'")
        self.scenario = scenario
        self.options = options
        self.on_tick = on_tick
        self.backend = get_backend(options.backend)
        agents = scenario.agents
        self.team = Team(
            world=World.initial(scenario),
            states={a.name: start_state(a.motion, a.start, a.heading) for a in agents},
            controllers={},
            objectives={a.name: a.objective for a in agents},
            stack=ObjectiveStack(),
            progress={a.name: Progress() for a in agents},
        )
        self.events: list[Event] = []
        #: the agents that stood still in the last tick (deadlock resolution looks at them)
        self.still: frozenset[str] = frozenset()
        #: deadlock resolution: the agents giving way, to which teammate and into which pocket
        self.holding: dict[str, tuple[str, int]] = {}
        #: agents that left the pocket they gave way into, and the teammate whose way they
        #: keep off until it has passed
        self.keeping_off: dict[str, str] = {}
        #: per agent, the last encoding it saw teammates through belief by: what it senses,
        #: which the trace records also while its spec models no one (a held agent's wait)
        self.sensing: dict[str, AgentEncoding] = {}
        #: deadlock resolution: the agents going first, on their way to their targets
        self.going_first: set[str] = set()
        #: deadlock resolution's last resort: the agent held still while a teammate passes
        self.hold: Hold | None = None
        #: the (passer, held) pairs tried since an agent last reached a goal
        self.tried: frozenset[tuple[str, str]] = frozenset()
        self.ticks: list[Tick] = []
        self.syntheses: list[SynthesisRecord] = []
        #: ticks in a row in which no agent moved and nothing was resolved
        self.quiet = 0
        #: the configurations met since the last progress, and the tick each was met
        self.seen: dict[Hashable, int] = {}
        mode = AssignableCoordination if options.coordination == "assignable" else None
        self.coordination: Coordination = (mode or ResynthesisCoordination)(
            scenario, self.backend, options.synth
        )

    # ---- the run ---------------------------------------------------------------------
    def run(self) -> RunResult:
        steps, max_ticks = self.options.steps, self.options.max_ticks
        limit = max_ticks if steps is None else min(steps, max_ticks)
        if steps is not None and steps <= max_ticks:
            outcome, message = Outcome.STEP_LIMIT, f"stopped after {limit} ticks"
        else:
            outcome = Outcome.TICK_LIMIT
            message = f"tick limit: the run did not end within {limit} ticks (--max-ticks)"
        try:
            self.begin()
            for t in range(1, limit + 1):
                at_limit = t == limit and outcome is Outcome.TICK_LIMIT
                ended = self.tick(
                    t, self.scenario.agents, last=TickLimit(limit) if at_limit else None
                )
                if ended is not None:
                    outcome, message = ended
                    break
        except (_Deadlocked, _Stop) as stop:
            outcome, message = self.stopped(stop)
        return self.result(outcome, message)

    # ---- the step API: `run` above, and the live service (teamsynth.live) -----------
    def begin(self) -> None:
        """Tick 0: the first controllers, and the configuration the run starts from."""
        self.apply(self.coordination.start(self.team))
        self.record(0)
        self.seen[self.configuration(), frozenset()] = 0

    def tick(
        self,
        t: int,
        agents: Sequence[Agent],
        moving: frozenset[str] = frozenset(),
        last: Event | None = None,
        stop_after: Callable[[Agent], bool] | None = None,
    ) -> tuple[Outcome, str] | None:
        """Tick `t`: the turns of `agents`, in that order, then the tick recorded; the run's
        outcome and message if the tick ends it. `moving` are agents that take no turn but
        are under way (a live robot on its way to a waypoint): they count as moving, not as
        standing still. `last` is noted when the tick ends nothing (the tick limit). When
        `stop_after(agent)` says so after a turn, the agents after it wait for the next tick
        (a live robot's action whose outcome they would see): they count as under way."""
        self.resolve_hold()
        before, syntheses = self.team, len(self.syntheses)
        for i, agent in enumerate(agents):
            self.turn(agent)
            if stop_after is not None and stop_after(agent):
                moving = moving | {a.name for a in agents[i + 1 :]}
                break
        self.still = frozenset(
            n for n, s in self.team.states.items() if s == before.states[n] and n not in moving
        )
        moved = bool(moving) or (self.team.states, self.team.world.obstacles) != (
            before.states,
            before.world.obstacles,
        )
        self.quiet = 0 if moved else self.quiet + 1
        progressed = self.progressed(before)
        if progressed:
            self.tried = frozenset()  # every pair may be held again
        if progressed or len(self.syntheses) != syntheses:
            self.seen.clear()
        # agents under way are part of where the team is: their waypoints are not reached yet
        again = self.seen.setdefault((self.configuration(), moving), t)
        ended: tuple[Outcome, str] | None = None
        if self.completed():
            ended = Outcome.COMPLETED, self.completion_message()
        elif self.quiet >= self.options.deadlock_ticks:
            self.note(Deadlock(self.quiet))
            message = f"deadlock: no agent moved and nothing was resolved for {self.quiet} ticks"
            ended = Outcome.DEADLOCK, message
        elif again != t and self.quiet < t - again:
            self.note(Livelock(again))
            ended = (
                Outcome.LIVELOCK,
                (
                    f"livelock: the team is where it was at tick {again}, with no goal "
                    "reached, nothing discovered or resolved and no objective changed since, "
                    "so it would go round forever"
                ),
            )
        elif last is not None:
            self.note(last)
        self.record(t)
        return ended

    def stopped(self, stop: Exception) -> tuple[Outcome, str]:
        """The end a block raised (`_Deadlocked`, `_Stop`), noted and recorded."""
        if isinstance(stop, _Deadlocked):
            self.note(Deadlock(self.quiet, stop.reason))
            self.record(len(self.ticks))
            return Outcome.DEADLOCK, f"deadlock: {stop.reason}"
        if isinstance(stop, _Stop):
            self.note(stop.decision)
            self.record(len(self.ticks))
            return Outcome.OPERATOR_NEEDED, f"operator needed: {stop.decision.reason}"
        raise stop

    def result(self, outcome: Outcome, message: str) -> RunResult:
        return RunResult(outcome, message, self.trace(outcome, message), tuple(self.syntheses))

    def configuration(self) -> Hashable:
        """What the next ticks depend on besides the world, objectives, stack and progress
        (which `progressed` watches): where each agent is, what its controller holds, and
        what deadlock resolution holds (who stood still, gives way or goes first)."""
        team = self.team
        return (
            tuple(team.states.items()),
            tuple((name, c.memory()) for name, c in team.controllers.items()),
            team.stale,
            self.still,
            tuple(sorted(self.holding.items())),
            tuple(sorted(self.going_first)),
            None if self.hold is None else (self.hold.passer, self.hold.held),
            tuple(sorted(self.tried)),
        )

    def progressed(self, before: Team) -> bool:
        """Whether the tick changed anything but positions: progress on an objective not yet
        done, an obstacle discovered or resolved, an objective or the stack."""
        now, cycles = self.team, self.options.cycles
        return (
            now.world.obstacles != before.world.obstacles
            or now.objectives != before.objectives
            or now.stack != before.stack
            or any(
                now.progress[a.name] != before.progress[a.name]
                and not done(a.objective, before.progress[a.name], cycles)
                for a in self.scenario.agents
            )
        )

    def trace(self, outcome: Outcome, message: str) -> Trace:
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
        needed = [e for t in self.ticks for e in t.events if isinstance(e, OperatorNeeded)]
        why: dict[str, object] = {}
        if needed and needed[-1].explanation is not None:
            why["explanation"] = dict(needed[-1].explanation)  # why, as data (issue 12)
        return Trace(header, tuple(self.ticks), {**end, **why})

    def record(self, t: int) -> None:
        team, agents = self.team, {}
        for a in self.scenario.agents:
            state, objective = team.states[a.name], team.objectives[a.name]
            heading = state.heading.value if isinstance(state, Pose) else None
            label = goal(objective, objective == a.objective, team.progress[a.name], cell_of(state))
            agents[a.name] = AgentSnapshot(
                cell_of(state), heading, label, team.stack.depth, self.observed(a.name)
            )
        tick = Tick(t, agents, tuple(self.events))
        self.events = []
        self.ticks.append(tick)
        if self.on_tick is not None:
            self.on_tick(tick, team.world)

    def observed(self, name: str) -> dict[str, int | str] | None:
        """What `name` sees or believes of the teammates it models through belief, from
        where it stands at the end of the tick (None without belief, or without a controller
        yet). A held agent waits on a spec that models no teammate; it still looks, and the
        record comes from the last encoding it believed by."""
        controller = self.team.controllers.get(name)
        if controller is None:
            return None
        if controller.encoding.beliefs:
            self.sensing[name] = controller.encoding
        if name not in self.sensing:
            return None
        cells = {n: cell_of(s) for n, s in self.team.states.items()}
        return observed_record(self.sensing[name], cells, cells[name])

    def completed(self) -> bool:
        team, cycles = self.team, self.options.cycles
        return team.stack.depth == 0 and all(
            done(a.objective, team.progress[a.name], cycles) for a in self.scenario.agents
        )

    def completion_message(self) -> str:
        n = self.options.cycles
        return f"every agent completed its objective ({n} patrol cycle{'s' if n != 1 else ''})"

    # ---- one agent's turn: Fig. 2 ----------------------------------------------------
    def turn(self, agent: Agent) -> None:
        """One agent's turn through Fig. 2's blocks (see the module docstring)."""
        name = agent.name
        planned, moved = self.plan(agent)
        here = cell_of(self.team.states[name])
        planned, moved = self.give_way(agent, planned, moved)
        # discoveries and resolutions can change this agent's controller: plan again then
        for _ in range(len(self.team.world.obstacles) + 1):
            found = environment_characterization(
                self.team.world, agent, here, cell_of(planned), self.options.sensing_range
            )
            self.discovered(agent, here, found.discovered, found.world)
            if not self.resolve_from(agent, here):
                break
            planned, moved = self.plan(agent)
        if found.violation is None:
            self.team = self.team.moved(name, planned, moved)
            if found.discovered:
                self.refresh()  # what the team now knows may block an objective from afar
        else:
            self.replace_move(agent, found.violation, planned)
            self.resolve_violation(agent, found.violation)
        self.resolve_from(agent, cell_of(self.team.states[name]))
        self.account(agent)

    def plan(self, agent: Agent) -> tuple[State, Controller]:
        """The state the agent's controller moves to next, and the controller moved there."""
        for attempt in range(2):
            controller = self.team.controllers[agent.name]
            try:
                return controller.propose(self.inputs(agent))
            except ControllerError as e:
                if attempt or not self.coordination.resynthesizes:
                    raise _Stop(self.team.operator_needed(agent.name, e.message)) from None
                # the observation left the automaton: start afresh
                self.team = self.team.replace(stale=self.team.stale | {agent.name})
                self.refresh()
        raise AssertionError("unreachable")

    def give_way(self, agent: Agent, planned: State, moved: Controller) -> tuple[State, Controller]:
        """Deadlock resolution (runtime/deadlock_resolution.py): an agent giving way goes on
        to its pocket, then stays there while its plan would step back onto the way of the
        teammate it gives way to, and once it has left it (`keeping_off`) stops rather than
        step onto that way until the teammate has passed; one that stood still and would
        again gives way, or goes
        first; any other follows its plan, unless that plan faces a teammate nose to nose.
        One going first keeps on towards its target while it can."""
        team, name = self.team, agent.name
        state, controller, inputs = team.states[name], team.controllers[name], self.inputs(agent)
        crossing = self.crossing()
        if name in self.holding:
            step = towards(crossing, name, self.holding[name][1], controller, inputs)
            if step is not None:
                return step
            if crossing.keeps_waiting(name, cell_of(planned)):
                held = hold(state, planned, controller, inputs)
                return (planned, moved) if held is None else held
            self.keeping_off[name] = self.holding.pop(name)[0]
        if name in self.keeping_off:
            other = self.keeping_off[name]
            if crossing.arrived(other):
                del self.keeping_off[name]
            else:
                way = crossing.kept_clear(other)
                if cell_of(planned) in way and cell_of(state) not in way:
                    held = hold(state, planned, controller, inputs)
                    if held is not None:
                        return held
        if name in self.going_first:
            step = press_on(crossing, name, state, controller, inputs)
            if step is not None:
                return step
            self.going_first.discard(name)
        plan = (planned, moved)
        if crossing.head_on(name, planned):  # a Digit stops short of facing one
            plan = hold(state, planned, controller, inputs) or plan
        if plan[0] != state or name not in self.still:
            return plan
        given = deadlock_resolution(crossing, name, state, controller, inputs)
        if given is None:
            return plan
        if isinstance(given, Yield):
            self.holding[name] = (given.event.to, given.event.pocket)
        else:
            self.going_first.add(name)
        self.note(given.event)
        return given.state, given.controller

    def resolve_hold(self) -> None:
        """Deadlock resolution's last resort (runtime/deadlock_hold.py), before a tick's
        turns: after `HOLD_AFTER` ticks in which no agent moved, one agent is held still and
        a teammate resynthesized to pass it; each goal the passer reaches, both are
        resynthesized back to their own specs, and the hold ends where both are realizable.
        With an objective stack (a conflict being resolved) or specs synthesized once, the
        deadlock bound decides as before."""
        coordination, team = self.coordination, self.team
        if not isinstance(coordination, ResynthesisCoordination):
            return
        backend, options = coordination.backend, coordination.options
        hold = self.hold
        engaged: Engaged | None = None
        if hold is not None:
            if not passed(hold, team.progress):
                if hold.tries and hold.reach:  # at its target, not released: swap roles
                    engaged, spent = swap(team, hold, backend, options)
                    self.apply(Update(syntheses=spent))
                if engaged is None:
                    return
                self.note(released(team, hold))
                swapped = dataclasses.replace(engaged.hold, tries=hold.tries)
                engaged = dataclasses.replace(engaged, hold=swapped)
            else:
                ended, spent = release(team, hold, backend, options)
                self.apply(Update(syntheses=spent))
                if ended is None:
                    tries = hold.tries + 1
                    if tries >= RELEASE_TRIES:
                        raise _Deadlocked(
                            f"{hold.held}, held at {hold.cell} for {hold.passer} to pass, "
                            f"could not be released: {tries} times one of them could not "
                            "meet its objective while keeping clear of the other"
                        )
                    progress = team.progress[hold.passer]
                    self.hold = dataclasses.replace(hold, progress=progress, tries=tries)
                    return
                self.hold = None
                self.adopt(ended.syntheses)
                self.note(ended.event)
                return
        elif self.quiet >= HOLD_AFTER and not team.stack.depth:
            engaged, self.tried, spent = engage(team, self.crossing(), self.tried, backend, options)
            self.apply(Update(syntheses=spent))
        if engaged is None:
            return
        self.hold = engaged.hold
        for name in (engaged.hold.passer, engaged.hold.held):
            self.holding.pop(name, None)
            self.going_first.discard(name)
        self.adopt(engaged.syntheses)
        self.note(engaged.event)

    def adopt(self, syntheses: Sequence[Synthesis]) -> None:
        """Controllers synthesized outside the coordination mode's refresh, in place."""
        controllers = {s.agent: s.controller for s in syntheses if s.controller is not None}
        self.apply(Update(controllers, tuple(syntheses), frozenset(controllers)))

    def end_hold(self) -> None:
        """A hold ends at any resynthesis: the two are resynthesized for their own
        objectives, modelling each other again."""
        hold, team = self.hold, self.team
        if hold is None:
            return
        self.hold = None
        self.note(released(team, hold))
        self.team = team.replace(stale=team.stale | {hold.held, hold.passer})

    def crossing(self) -> Crossing:
        """What deadlock resolution looks at, now."""
        team, controllers = self.team, self.team.controllers.items()
        return Crossing(
            self.scenario.grid,
            [a.name for a in self.scenario.agents],
            dict(team.states),
            {a.name: a.motion for a in self.scenario.agents},
            {n: targets_of(c.objective, c.encoding, c.values()) for n, c in controllers},
            {n: c.avoided for n, c in controllers},
            {n: self.keeps_clear_of(n, c) for n, c in controllers},
            self.still,
            {n: other for n, (other, _) in self.holding.items()},
        )

    def keeps_clear_of(self, name: str, controller: Controller) -> frozenset[str]:
        """The teammates the agent's controller keeps clear of: those its spec models that
        can collide with it (a flier modelling a walker only watches it)."""
        agent, scenario = self.scenario.agent(name), self.scenario
        return frozenset(
            o
            for o, _ in controller.encoding.other_cells
            if scenario.collide(agent, scenario.agent(o))
        )

    def replace_move(self, agent: Agent, obstacle: Obstacle, planned: State) -> None:
        """Safe action replanning: the violating move replaced by a safe one."""
        name, state = agent.name, self.team.states[agent.name]
        safe = safe_action_replanning(
            self.team.world,
            agent,
            state,
            self.options.sensing_range,
            lambda candidate: self.admitted(agent, candidate),
        )
        self.discovered(agent, cell_of(state), safe.discovered, safe.world)
        if safe.move is None or safe.controller is None:
            reason = f"{name} has no safe move at cell {cell_of(state)}"
            raise _Stop(self.team.operator_needed(name, reason, obstacle))
        self.note(
            MoveReplaced(name, cell_of(planned), cell_of(safe.move), obstacle.type, obstacle.cell)
        )
        self.team = self.team.moved(name, safe.move, safe.controller)
        self.team = self.team.replace(stale=self.team.stale | {name})

    def resolve_violation(self, agent: Agent, obstacle: Obstacle) -> None:
        """Violation resolution, then task replanning on its decision."""
        team, name = self.team, agent.name
        decision = violation_resolution(
            team.world, team.stack, obstacle, team.states, name, self.options.assign
        )
        match decision:
            case Avoid():
                pass
            case Join():
                self.replanned(wait_with_others(team.objectives, team.stack, obstacle.cell, name))
            case Help(action=action, assignment=None):
                self.help_requested(name, obstacle, action)
                why_not = decision.why_not(team.world)
                objective = team.objectives[name].describe()
                reason = f"{why_not}; it blocks {name}'s objective {objective}"
                why = team.explained(name, why_not)
                raise _Stop(team.operator_needed(name, reason, obstacle, why))
            case Help(action=action, assignment=Assignment() as chosen):
                self.help_requested(name, obstacle, action)
                self.note(
                    HelperAssigned(
                        chosen.helper,
                        obstacle.cell,
                        obstacle.type,
                        tuple(chosen.resolution_states),
                        chosen.distance,
                    )
                )
                self.replanned(
                    wait_for_help(
                        team.objectives,
                        team.stack,
                        obstacle.cell,
                        name,
                        chosen.helper,
                        chosen.resolution_states,
                    )
                )
        self.refresh()

    def help_requested(self, name: str, obstacle: Obstacle, action: str) -> None:
        self.note(HelpRequested(name, obstacle.cell, obstacle.type, action))

    def resolve_from(self, agent: Agent, here: int) -> bool:
        """Resolve every known obstacle `agent` can resolve from `here`; True if any."""
        resolved = self.team.world.resolvable_from(agent, here)
        for o in resolved:
            world, outcome = self.team.world.resolve(o.cell)
            self.team = self.team.replace(world=world)
            self.note(Resolved(agent.name, o.cell, o.type, outcome, here))
        if resolved:
            team = self.team
            self.replanned(
                after_resolution(team.objectives, team.stack, [o.cell for o in resolved])
            )
            self.refresh()
        return bool(resolved)

    def account(self, agent: Agent) -> None:
        """Progress on the agent's own objective."""
        name, cell = agent.name, cell_of(self.team.states[agent.name])
        step = advance(name, agent.objective, self.team.progress[name], cell)
        self.team = self.team.replace(progress={**self.team.progress, name: step.progress})
        if step.reached is not None:
            self.note(step.reached)

    # ---- applying decisions ----------------------------------------------------------
    def inputs(self, agent: Agent) -> dict[str, int | bool]:
        """What the agent's controller is told: the other agents' cells it observes (or,
        through belief, their belief regions out of sight: runtime/observation.py), and in
        assignable mode the wait and goal inputs the coordination layer sets."""
        controller, here = self.team.controllers[agent.name], self.team.states[agent.name]
        cells = {n: cell_of(s) for n, s in self.team.states.items()}
        observed: dict[str, int | bool] = dict(
            observed_inputs(controller.encoding, cells, cell_of(here))
        )
        observed.update(self.coordination.inputs(self.team, agent))
        return observed

    def admitted(self, agent: Agent, candidate: State) -> Controller | None:
        """The agent's controller once on `candidate`, or None if a safe action there would
        leave the winning set of the spec it runs now."""
        return self.team.controllers[agent.name].accepts(candidate, self.inputs(agent))

    def discovered(
        self, agent: Agent, here: int, found: tuple[Obstacle, ...], world: World
    ) -> None:
        self.team = self.team.replace(world=world)
        for o in found:
            self.note(Discovered(agent.name, o.cell, o.type, here))

    def replanned(self, replan: Replan) -> None:
        self.team = self.team.replace(objectives=replan.objectives, stack=replan.stack)
        self.events.extend(replan.events)

    def refresh(self) -> None:
        """Task replanning's last step, by the coordination mode: resynthesize what changed,
        or set the inputs of specs synthesized once. A hold ends here (`end_hold`)."""
        self.end_hold()
        self.apply(self.coordination.refresh(self.team))

    def apply(self, update: Update) -> None:
        """A coordination mode's decision: its syntheses noted, its controllers in place."""
        for s in update.syntheses:
            self.syntheses.append(s.record())
            self.note(s.event())
        self.team = self.team.replace(
            controllers={**self.team.controllers, **update.controllers},
            stale=self.team.stale - update.fresh,
        )
        self.events.extend(update.events)
        if update.operator_needed is not None:
            raise _Stop(update.operator_needed)
        if update.deadlock is not None:
            raise _Deadlocked(update.deadlock)
        if update.blocked is not None:
            # an obstacle known from afar that blocks an objective: as if met at the next step
            name, obstacle = update.blocked
            self.resolve_violation(self.scenario.agent(name), obstacle)

    def note(self, event: Event) -> None:
        """An event of this tick."""
        self.events.append(event)
