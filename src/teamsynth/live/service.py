"""The live service: the coordination layer driven by what robots report, not by a clock.

The runtime's executor (`runtime.executor`, its step API) keeps doing the deciding: each of
its ticks runs Fig. 2's blocks for the agents whose turn it is. What changes is who gets a
turn. An agent takes one when its robot is ready: it has arrived at its last waypoint and done
its last action (or it was told to hold, and then at the next tick anyone takes). Agents whose
robots are under way take no turn and count as moving, so a fast robot takes several turns
while a slow one crosses a cell: agents advance independently. Within a tick, turns go in the
scenario's order, as in `simulate`, so that with robots of equal speeds a live run makes the
same decisions as a simulated one.

What the service knows of the world is what robots report (`LiveWorld`): a sensed obstacle
enters as the executor's hidden obstacles do, and environment characterization discovers it
by the same rule as in `simulate` (about to enter it, or within the sensing range). The
scenario's `hidden` list, the ground truth, is never read here: that is the robots' (or the
robot simulator's) to find. Pushing a door open has a known outcome and is resolved when it is
commanded; an uncertain region's outcome is what the sensing robot reports when its action is
done, and it is resolved then.

A waypoint into a cell where a colliding teammate is, or is going, is held until that teammate
has moved on (reported elsewhere); the robot holds meanwhile.

A resynthesis never holds up the other agents (`live.pending`): a turn that needs one is put
back, the synthesis is solved in a worker thread, and the agents it is for (and the one whose
turn asked) hold while the others keep taking their turns. When it lands they take the turn
again, and it decides what it would have decided in the tick. With robots of equal speeds
nobody else is ready meanwhile when the synthesis is for the whole team (the case studies'),
so the run still makes `simulate`'s decisions; a teammate that turns meanwhile goes ahead,
as a faster robot does.
"""

from __future__ import annotations

import dataclasses
import heapq
import logging
import math
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field

from teamsynth.errors import check
from teamsynth.live.connect import End
from teamsynth.live.messages import Command, MessageError, Observation
from teamsynth.live.pending import SynthesisPending, WorkerResynthesis, restore, snapshot
from teamsynth.live.record import latency_record
from teamsynth.live.world import LiveWorld
from teamsynth.runtime.events import Event, OperatorNeeded, Resolved, TickLimit
from teamsynth.runtime.executor import Execution, Outcome, RunEnded, RunOptions
from teamsynth.runtime.trace import Tick, Trace, world_record
from teamsynth.runtime.waypoints import cell_centre
from teamsynth.runtime.world import Status, World
from teamsynth.scenario.model import Agent, Grid, Scenario
from teamsynth.scenario.motion import Pose, State, cell_of

log = logging.getLogger(__name__)

#: the trace's outcome when Ctrl-C stopped the run
INTERRUPTED = "interrupted"
#: a turn put off this many times in a row (its teammates' moves kept changing the synthesis
#: it needs) is taken next with its synthesis in the tick, so it cannot starve
STARVED = 2
#: how often the service looks for landed syntheses while one is pending, seconds
LANDING_POLL = 0.002
#: the interpreter's thread switch interval while the service runs, seconds: the service's
#: thread gets the GIL back sooner from the synthesis worker's Python loops (Python's 5 ms
#: default would be added to the latency of a command sent while a synthesis is pending)
SWITCH_INTERVAL = 0.0005


@dataclass(frozen=True)
class LiveOptions:
    #: a robot silent this long (seconds) ends the run: an operator is needed
    robot_timeout: float = 2.0
    #: an observation waits this long after its receipt for earlier-stamped ones
    reorder_window: float = 0.003
    #: the transport's name and LCM URL, for the trace header
    transport: str = "jsonl"
    url: str | None = None


@dataclass
class Robot:
    """What the service knows of one robot, and what it owes it."""

    name: str
    #: receipt time of its last message (the start of the service before its first)
    heard: float
    #: whether it has said anything yet
    connected: bool = False
    #: the cell it last reported, and that report's stamp
    cell: int | None = None
    stamp: float = -math.inf
    #: the stamp of the report that completed its last command
    completed: float = -math.inf
    #: commands sent and not yet reported done: a goto until `arrived`, an act until `done`
    waiting: list[Command] = field(default_factory=list)
    #: commands not sent yet: held until their waypoint is clear
    held: list[Command] = field(default_factory=list)
    #: the cell each pending act was commanded from (its resolution is made from there)
    acted_from: dict[int, int] = field(default_factory=dict)
    #: the kind of the last command sent (a hold is not repeated)
    last_kind: str = ""
    #: silent for half the robot timeout: told to hold, and given no turn until it speaks
    silenced: bool = False
    #: the turns it has taken, and whether its last turn told it to hold (nothing to report)
    turns: int = 0
    stayed: bool = False

    @property
    def ready(self) -> bool:
        return not self.waiting and not self.held and not self.silenced


@dataclass(frozen=True)
class LiveResult:
    outcome: str
    message: str
    trace: Trace
    exit_code: int
    #: seconds from the receipt of the observation that allowed a command to its sending
    latencies: tuple[float, ...]
    #: messages that did not follow the schema or named no agent of the scenario
    rejected: int
    syntheses_s: tuple[float, ...]
    #: the latencies of the commands sent while a synthesis was pending
    pending_latencies: tuple[float, ...] = ()


class LiveService:
    """One live run of `scenario` over `end` (see the module docstring)."""

    def __init__(
        self,
        scenario: Scenario,
        end: End,
        options: RunOptions | None = None,
        live: LiveOptions | None = None,
        clock: Callable[[], float] = time.monotonic,
        wall: Callable[[], float] = time.time,
        on_tick: Callable[[Tick, World], None] | None = None,
    ):
        self.scenario = scenario
        self.end, self.options = end, options or RunOptions()
        self.live = live or LiveOptions()
        self.clock, self.wall = clock, wall
        # the team knows the map and the obstacle types, not where the hidden obstacles are
        self.known = dataclasses.replace(scenario, hidden=())
        self.run = Execution(self.known, self.options, on_tick)
        self.run.team = self.run.team.replace(world=LiveWorld(self.known, {}))
        self.worker: WorkerResynthesis | None = None
        if self.options.coordination == "resynthesis":
            self.worker = WorkerResynthesis(self.known, self.run.backend, self.options.synth)
            self.run.coordination = self.worker
        #: agents held while syntheses they wait for are solved: those jobs, by agent
        self.awaiting: dict[str, frozenset[Future]] = {}
        #: resolutions reported done whose resynthesis is pending: (agent, cell acted from)
        self.resolutions: list[tuple[Agent, int]] = []
        #: how many times in a row each agent's decision was put off for a synthesis
        self.deferred: dict[str, int] = {}
        self.pending_latencies: list[float] = []
        started = clock()
        self.robots = {a.name: Robot(a.name, started) for a in scenario.agents}
        self.inbox: list[tuple[float, int, float, Observation]] = []  # (stamp, n, receipt, o)
        self.received = 0
        self.rejected = 0
        self.latencies: list[float] = []
        self.seq = 0
        #: receipt time of the observation that last let an agent take its turn
        self.cause: float | None = None
        self.walls: list[float] = []

    @property
    def grid(self) -> Grid:
        return self.scenario.grid

    @property
    def world(self) -> LiveWorld:
        world = self.run.team.world
        check(isinstance(world, LiveWorld), "a live run's world is a LiveWorld")
        assert isinstance(world, LiveWorld)  # for mypy; check() above is the invariant
        return world

    # ---- the service loop ------------------------------------------------------------
    def serve(self) -> LiveResult:
        """Serve until the run ends, or Ctrl-C; every robot is told to hold at the end."""
        run, outcome, message = self.run, None, ""
        switch = sys.getswitchinterval()
        sys.setswitchinterval(SWITCH_INTERVAL)
        try:
            self.blocking(True)  # the first controllers: no robot is under way yet
            run.begin()
            self.blocking(False)
            self.commit()
            self.walls.append(self.wall())
            self.await_robots()
            while outcome is None:
                self.land()
                idle = LANDING_POLL if self.awaiting else 0.05
                self.pump(0.0 if self.due() else idle)
                silent = self.silent()
                if silent is not None:
                    outcome, message = self.operator_needed(silent)
                    break
                if not self.due():
                    continue
                outcome, message = self.take_turns(len(run.ticks))
        except KeyboardInterrupt:
            outcome = INTERRUPTED
            message = "interrupted (Ctrl-C): every robot told to hold"
        except _Ended as e:
            outcome, message = e.outcome, e.message
        finally:
            sys.setswitchinterval(switch)
            if self.worker is not None:
                self.worker.close()
        self.stop_all(outcome)
        return self.result(outcome, message)

    def take_turns(self, t: int) -> tuple[str | None, str]:
        """Tick `t` for the ready agents; their commands out. A turn that needs a synthesis
        not solved yet puts the tick back: the agents the synthesis is for, and the one whose
        turn it was, hold (`defer`), and the tick is taken by the others (none: no tick)."""
        ready = self.eligible()
        while ready:
            saved = snapshot(self.run)
            self.blocking(any(self.deferred.get(a.name, 0) >= STARVED for a in ready))
            try:
                return self.tick(t, ready)
            except _Deferred as d:
                self.defer(saved, {d.agent.name})
                ready = [a for a in ready if a.name not in self.awaiting]
            finally:
                self.blocking(False)
        return None, ""

    def tick(self, t: int, ready: list[Agent]) -> tuple[str | None, str]:
        run, steps, max_ticks = self.run, self.options.steps, self.options.max_ticks
        limit = max_ticks if steps is None else min(steps, max_ticks)
        by_steps = steps is not None and steps <= max_ticks
        # agents holding for a synthesis are under way too: they have a move to come
        moving = frozenset(n for n, r in self.robots.items() if not r.ready or n in self.awaiting)
        before = dict(run.team.states)
        last = TickLimit(limit) if t == limit and not by_steps else None
        turned: list[Agent] = []

        def stop_after(agent: Agent) -> bool:
            """An agent bound for where it resolves an obstacle whose outcome only its robot
            will tell: the agents after it wait for that report, as in `simulate` they see
            the obstacle resolved in the same tick."""
            turned.append(agent)
            here, acted = cell_of(run.team.states[agent.name]), self.robots[agent.name].acted_from
            return any(o.cell not in acted for o in self.world.to_act_on(agent, here))

        try:
            ended = run.tick(t, ready, moving, last, stop_after)
        except RunEnded as stop:  # the blocks' own ends (deadlock, operator needed)
            ended = run.stopped(stop)
        except SynthesisPending:
            raise _Deferred(ready[len(turned)]) from None  # the agent whose turn it was
        self.commit()
        for agent in turned:
            self.deferred.pop(agent.name, None)
        self.walls.append(self.wall())
        events = run.ticks[-1].events
        for agent in turned:
            self.robots[agent.name].turns += 1
            self.command(agent, before[agent.name], run.team.states[agent.name], events)
        self.cause = None
        if ended is not None:
            return ended[0].value, ended[1]
        if t >= limit:
            if by_steps:
                return Outcome.STEP_LIMIT.value, f"stopped after {limit} ticks"
            message = f"tick limit: the run did not end within {limit} ticks (--max-ticks)"
            return Outcome.TICK_LIMIT.value, message
        return None, ""

    # ---- syntheses pending -----------------------------------------------------------
    def blocking(self, on: bool) -> None:
        """Whether syntheses are waited for in the tick (the start, a starved turn)."""
        if self.worker is not None:
            self.worker.blocking = on

    def defer(self, saved: dict, names: set[str]) -> None:
        """A decision put off: the run put back as `saved` had it, and `names` and the agents
        whose syntheses it waits for held until those land."""
        check(self.worker is not None, "only the worker's syntheses are pending")
        assert self.worker is not None  # for mypy; check() above is the invariant
        missed = self.worker.missed()
        restore(self.run, saved)
        jobs: frozenset[Future] = frozenset().union(*missed.values())
        for name in names | missed.keys():
            self.awaiting[name] = self.awaiting.get(name, frozenset()) | jobs
            self.deferred[name] = self.deferred.get(name, 0) + 1
            robot = self.robots[name]
            if robot.ready and robot.last_kind != "hold":
                self.send(robot, self.hold(name))

    def land(self) -> None:
        """The agents whose syntheses have all landed take their turns again (at the next
        tick, their resolutions first); their commands' latency counts from now."""
        landed = [n for n, jobs in self.awaiting.items() if all(j.done() for j in jobs)]
        if not landed:
            return
        for name in landed:
            del self.awaiting[name]
        self.cause = self.clock()
        resolutions, self.resolutions = self.resolutions, []
        for agent, where in resolutions:
            if agent.name in self.awaiting:
                self.resolutions.append((agent, where))
            else:
                self.resolve(agent, where)

    def commit(self) -> None:
        """A decision stands: the syntheses it used are let go."""
        if self.worker is not None:
            self.worker.commit(set().union(*self.awaiting.values()))

    def eligible(self) -> list[Agent]:
        """The agents that take a turn at the next tick: those whose robots are ready, except
        that one told to hold waits for the teammates that have taken fewer turns (its next
        turn comes after theirs, as in `simulate`; one that arrived goes on at once, however
        far ahead)."""
        least = min(r.turns for r in self.robots.values())
        ready = [
            a
            for a in self.scenario.agents
            if (r := self.robots[a.name]).ready
            and a.name not in self.awaiting
            and (not r.stayed or r.turns <= least)
        ]
        # simulate's order: earlier turns first (an agent that waited in the last tick goes
        # before one that turned in it), then the scenario's order
        return sorted(ready, key=lambda a: self.robots[a.name].turns)

    def due(self) -> bool:
        """Whether a tick is due: an agent is eligible and either an observation made it so
        since the last tick, or no robot is under way (nothing else will happen); and no
        observation waits in the inbox (robots arriving together take their turns in one
        tick, as in `simulate`)."""
        if self.inbox or not self.eligible():
            return False
        return self.cause is not None or all(r.ready for r in self.robots.values())

    def await_robots(self) -> None:
        """Wait for every robot's first report: the run starts when the team is there."""
        while not all(r.connected for r in self.robots.values()):
            self.pump(0.05)
            silent = self.silent()
            if silent is not None:
                raise _Ended(*self.operator_needed(silent))
        self.cause = None

    # ---- observations in -------------------------------------------------------------
    def pump(self, wait: float) -> None:
        """Receive what has come (waiting up to `wait` seconds, less while observations wait
        in the inbox), and apply what has waited its reorder window, in stamp order."""
        if self.inbox:
            wait = min(wait, max(self.inbox[0][2] + self.live.reorder_window - self.clock(), 0))
        for received, data in self.end.transport.receive(wait):
            self.received += 1
            try:
                o = self.end.decode(data)
                if o.agent not in self.robots:
                    agents = ", ".join(self.robots)
                    raise MessageError(f"unknown agent '{o.agent}'; agents are: {agents}")
            except MessageError as e:
                self.rejected += 1
                log.warning("message %d rejected: %s", self.received, e.message)
                continue
            heapq.heappush(self.inbox, (o.stamp, self.received, received, o))
            robot = self.robots[o.agent]
            robot.heard, robot.connected, robot.silenced = max(robot.heard, received), True, False
        now = self.clock()
        while self.inbox and (
            self.inbox[0][2] + self.live.reorder_window <= now or self.end.transport.closed
        ):
            _, _, received, o = heapq.heappop(self.inbox)
            self.observe(o, received)
        if self.end.transport.closed and not self.inbox:
            raise _Ended(*self.operator_needed(None, "the transport closed: no robot can report"))

    def observe(self, o: Observation, received: float) -> None:
        robot = self.robots[o.agent]
        try:
            cell = o.cell if o.cell is not None else self.cell_at(o.x or 0.0, o.y or 0.0)
        except MessageError as e:
            self.rejected += 1
            log.warning("observation from %s rejected: %s", o.agent, e.message)
            return
        if not 0 <= cell < self.grid.rows * self.grid.cols:
            self.rejected += 1
            log.warning("observation from %s rejected: cell %d is off the grid", o.agent, cell)
            return
        if o.kind in ("position", "arrived") and o.stamp >= robot.stamp:
            robot.cell, robot.stamp = cell, o.stamp  # an older position never overrides
        if o.kind == "arrived":
            self.complete(robot, o, received, lambda c: c.kind == "goto" and c.cell == cell)
        elif o.kind == "sensed":
            self.sensed(o, cell)
        elif o.kind == "done":
            self.done(robot, o, cell, received)
        self.release(received)

    def sensed(self, o: Observation, cell: int) -> None:
        try:
            self.scenario.obstacle_type(o.obstacle)
        except KeyError:
            self.rejected += 1
            types = ", ".join(t.name for t in self.scenario.obstacle_types)
            log.warning("sensed obstacle of unknown type '%s'; types are: %s", o.obstacle, types)
            return
        world = self.world.reported(cell, o.obstacle, o.status)
        self.run.team = self.run.team.replace(world=world)

    def done(self, robot: Robot, o: Observation, cell: int, received: float) -> None:
        acted = self.complete(robot, o, received, lambda c: c.kind == "act" and c.cell == cell)
        if acted is None:
            return
        where = robot.acted_from.pop(cell, None)
        self.run.team = self.run.team.replace(world=self.world.told(cell, o.outcome))
        obstacle = self.world.obstacles.get(cell)
        if where is None or obstacle is None or obstacle.status is not Status.KNOWN:
            return  # a door pushed open (resolved when commanded), or resolved since
        self.resolve(self.scenario.agent(robot.name), where)

    def resolve(self, agent: Agent, where: int) -> None:
        """Resolved from where it acted; the events go to the next tick. A resynthesis it
        needs that is pending puts it off, the agent holding, until that lands."""
        saved = snapshot(self.run)
        self.blocking(self.deferred.get(agent.name, 0) >= STARVED)
        try:
            self.run.resolve_from(agent, where)
        except RunEnded as stop:
            outcome, message = self.run.stopped(stop)
            raise _Ended(outcome.value, message) from None
        except SynthesisPending:
            self.defer(saved, {agent.name})
            self.resolutions.append((agent, where))
            return
        finally:
            self.blocking(False)
        self.commit()
        self.deferred.pop(agent.name, None)

    def complete(
        self, robot: Robot, o: Observation, received: float, matches: Callable[[Command], bool]
    ) -> Command | None:
        """The first command `robot` was waiting on that report `o` completes, removed. A
        report stamped no later than the one that completed its last command is a repeat
        from before (an `arrived` at a cell it has since left and is sent back to)."""
        if o.stamp <= robot.completed:
            return None
        for i, c in enumerate(robot.waiting):
            if matches(c):
                del robot.waiting[i]
                robot.completed = o.stamp
                if robot.ready:
                    self.cause = received
                return c
        return None

    def cell_at(self, x: float, y: float) -> int:
        g = self.grid
        col, row_up = math.floor(x / g.cell_size), math.floor(y / g.cell_size)
        row = g.rows - 1 - row_up
        if not (0 <= col < g.cols and 0 <= row < g.rows):
            raise MessageError(f"position ({x:g}, {y:g}) m is off the {g.rows}x{g.cols} grid")
        return g.cell(row, col)

    def silent(self) -> str | None:
        """The first robot (in the scenario's order) silent for the robot timeout. One
        silent for half of it is held: told to hold, and given no turn until it speaks."""
        now, timeout = self.clock(), self.live.robot_timeout
        for name, robot in self.robots.items():
            if now - robot.heard > timeout:
                return name
            if robot.connected and not robot.silenced and now - robot.heard > timeout / 2:
                log.warning("robot %s silent for %.3g s: held", name, now - robot.heard)
                robot.silenced = True
                self.send(robot, self.hold(name))
        return None

    # ---- commands out ----------------------------------------------------------------
    def command(self, agent: Agent, before: State, after: State, events: Sequence[Event]):
        """The commands of one turn: actions from where the agent stood, the waypoint (or
        hold), actions from where it goes."""
        robot, name = self.robots[agent.name], agent.name
        old, new = cell_of(before), cell_of(after)
        resolved = [e for e in events if isinstance(e, Resolved) and e.agent == name]
        plan: list[Command] = []
        for e in resolved:
            if e.from_cell == old:
                plan.append(self.act(name, e.cell))
        for o in self.world.to_act_on(agent, old):
            if o.cell not in robot.acted_from:
                robot.acted_from[o.cell] = old
                plan.append(self.act(name, o.cell))
        if new != old:
            plan.append(self.goto(name, after))
        for e in resolved:
            if e.from_cell == new != old:
                plan.append(self.act(name, e.cell))
        for o in self.world.to_act_on(agent, new):
            if o.cell not in robot.acted_from:
                robot.acted_from[o.cell] = new
                plan.append(self.act(name, o.cell))
        robot.stayed = not plan
        if not plan:
            if robot.last_kind != "hold":
                self.send(robot, self.hold(name))
            return
        robot.held.extend(plan)
        self.release(self.cause)

    def release(self, cause: float | None) -> None:
        """Send every robot's held commands up to the first waypoint that is not clear."""
        for robot in self.robots.values():
            while robot.held:
                c = robot.held[0]
                if c.kind == "goto" and not self.clear(robot.name, c.cell):
                    if robot.last_kind != "hold":
                        self.send(robot, self.hold(robot.name), cause)
                    break
                robot.held.pop(0)
                robot.waiting.append(c)
                self.send(robot, c, cause)

    def clear(self, name: str, cell: int | None) -> bool:
        """Whether no colliding teammate is in `cell` or bound for it."""
        agent = self.scenario.agent(name)
        for other in self.scenario.agents:
            if other.name == name or not self.scenario.collide(agent, other):
                continue
            robot = self.robots[other.name]
            bound = [c.cell for c in robot.waiting + robot.held if c.kind == "goto"]
            if cell == robot.cell or cell in bound:
                return False
        return True

    def send(self, robot: Robot, c: Command, cause: float | None = None) -> None:
        self.end.transport.send(self.end.encode(c))
        robot.last_kind = c.kind
        if cause is not None:
            self.latencies.append(self.clock() - cause)
            if self.awaiting:
                self.pending_latencies.append(self.latencies[-1])

    def next_seq(self) -> int:
        self.seq += 1
        return self.seq

    def goto(self, name: str, state: State) -> Command:
        cell = cell_of(state)
        x, y = cell_centre(self.grid, cell)
        heading = state.heading.value if isinstance(state, Pose) else ""
        return Command("goto", name, self.clock(), self.next_seq(), cell, x, y, heading)

    def act(self, name: str, cell: int) -> Command:
        action = self.world.action(self.world.obstacles[cell])
        return Command("act", name, self.clock(), self.next_seq(), cell, action=action)

    def hold(self, name: str) -> Command:
        return Command("hold", name, self.clock(), self.next_seq())

    def stop_all(self, outcome: str | None) -> None:
        """Every robot told to hold, then that the run is over."""
        for robot in self.robots.values():
            robot.held.clear()
            self.send(robot, self.hold(robot.name))
        end = Command("end", "*", self.clock(), self.next_seq(), outcome=outcome or "")
        self.end.transport.send(self.end.encode(end))
        self.end.transport.close()

    # ---- the end ---------------------------------------------------------------------
    def operator_needed(self, name: str | None, reason: str = "") -> tuple[str, str]:
        """The run ends: a robot fell silent (or the transport closed)."""
        run = self.run
        if name is None:
            name = next(iter(self.robots))
            why = reason
        else:
            why = f"robot {name} has not reported for {self.live.robot_timeout:g} s" + (
                "" if self.robots[name].connected else " (it never did)"
            )
        decision: OperatorNeeded = run.team.operator_needed(name, why)
        run.note(decision)
        run.record(len(run.ticks))
        self.walls.append(self.wall())
        return Outcome.OPERATOR_NEEDED.value, f"operator needed: {why}"

    def result(self, outcome: str | None, message: str) -> LiveResult:
        outcome = outcome or INTERRUPTED
        run = self.run
        if outcome == INTERRUPTED and len(self.walls) == len(run.ticks):
            run.record(len(run.ticks))  # the tick Ctrl-C stopped, as far as it went
            self.walls.append(self.wall())
        exit_code = 130 if outcome == INTERRUPTED else Outcome(outcome).exit_code
        trace = run.trace(Outcome.COMPLETED, message)
        reported = dataclasses.replace(
            self.scenario, hidden=tuple(o.hidden for _, o in sorted(self.world.obstacles.items()))
        )
        header = {
            **trace.header,
            "world": world_record(reported),
            "live": {"transport": self.live.transport, "url": self.live.url},
        }
        end = {
            **trace.end,
            "outcome": outcome,
            "messages": self.received,
            "rejected": self.rejected,
            **latency_record(self.latencies),
            **{f"pending_{k}": v for k, v in latency_record(self.pending_latencies).items()},
        }
        return LiveResult(
            outcome,
            message,
            Trace(header, trace.ticks, end),
            exit_code,
            tuple(self.latencies),
            self.rejected,
            tuple(s.seconds for s in run.syntheses),
            tuple(self.pending_latencies),
        )


class _Deferred(Exception):
    """A tick put back: `agent`'s turn needs a synthesis that is pending."""

    def __init__(self, agent: Agent):
        super().__init__(agent.name)
        self.agent = agent


class _Ended(Exception):
    """The run ended between ticks (a silent robot, a resolution that stopped the run)."""

    def __init__(self, outcome: str, message: str):
        super().__init__(message)
        self.outcome, self.message = outcome, message
