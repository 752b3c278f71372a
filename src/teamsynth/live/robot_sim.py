"""A robot simulator to run the live service against: the robots and the actual world.

It plays every agent of a scenario as a robot at the far end of a transport. A robot does its
commands in the order they come (`hold` empties its queue and stops it): it flies or walks in
a straight line to a waypoint at its speed (cells per second, per robot), performs an action on
an obstacle (pushing a door opens it in this world; sensing an uncertain region tells its
truth, the scenario's `hidden` entry), and reports: its position in metres at the report rate,
with Gaussian noise; every hidden obstacle still unresolved within one cell (N/E/S/W or its
own) when it starts and whenever it arrives; `arrived` at a waypoint; `done` after an action.
While it stands idle it repeats its last `arrived` and `done` at the report rate, so a message
lost on the way costs a report period, not the run.

Faults to test the service with: messages dropped with a probability, held back by a random
delay (so they arrive out of order), and a robot that falls silent after some seconds.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import random
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

from teamsynth.live.connect import End
from teamsynth.live.messages import Command, MessageError, Observation
from teamsynth.runtime.waypoints import cell_centre
from teamsynth.scenario.model import Agent, HiddenObstacle, Scenario


@dataclass(frozen=True)
class SimOptions:
    #: cells per second, for every robot not in `speeds`
    speed: float = 4.0
    speeds: Mapping[str, float] = field(default_factory=dict)
    #: position reports per second and robot
    rate: float = 20.0
    #: standard deviation of a reported position, metres
    noise: float = 0.0
    #: the chance that an outgoing message is lost
    drop: float = 0.0
    #: the longest an outgoing message is held back (uniform in [0, delay]), seconds
    delay: float = 0.0
    #: seconds an action takes
    action_time: float = 0.0
    #: robots that stop reporting, and after how many seconds
    silent: Mapping[str, float] = field(default_factory=dict)
    seed: int = 0
    #: the simulation's step, seconds
    step: float = 0.002


@dataclass
class SimRobot:
    agent: Agent
    speed: float
    x: float
    y: float
    cell: int
    queue: collections.deque[Command] = field(default_factory=collections.deque)
    #: the command under way, and when an action under way is done
    current: Command | None = None
    busy_until: float = 0.0
    #: how far the robot has been simulated: it starts a command given while idle at the
    #: command's receipt, so robots given commands together arrive together
    clock: float = 0.0
    last_arrived: Observation | None = None
    last_done: Observation | None = None


class RobotSimulator:
    def __init__(self, scenario: Scenario, end: End, options: SimOptions | None = None):
        self.scenario, self.end = scenario, end
        self.options = options or SimOptions()
        self.random = random.Random(self.options.seed)
        #: the actual world: the hidden obstacles not resolved yet, by cell
        self.unresolved: dict[int, HiddenObstacle] = {h.cell: h for h in scenario.hidden}
        self.robots: dict[str, SimRobot] = {}
        for a in scenario.agents:
            x, y = cell_centre(scenario.grid, a.start)
            speed = self.options.speeds.get(a.name, self.options.speed)
            self.robots[a.name] = SimRobot(a, speed, x, y, a.start)
        #: messages held back: (due time, order, observation)
        self.outbox: list[tuple[float, int, Observation]] = []
        self.sent = 0
        self.rejected = 0
        self.outcome: str | None = None
        #: when the robots started (a silent robot falls silent counting from here)
        self.started = time.monotonic()

    # ---- the loop --------------------------------------------------------------------
    def serve(self, timeout: float | None = None) -> str:
        """Play the robots until the service ends the run (its outcome returned), the
        transport closes, or `timeout` seconds pass."""
        began = self.started = time.monotonic()
        next_report = began
        for robot in self.robots.values():
            self.report_position(robot, began)
            self.sense(robot, began)
        while self.outcome is None and not self.end.transport.closed:
            now = time.monotonic()
            if timeout is not None and now - began > timeout:
                return "timeout"
            batch = self.end.transport.receive(self.options.step)
            if batch:  # the rest of a burst: the commands of one tick, written together
                batch += self.end.transport.receive(0.001)
            for _, data in batch:  # and started together, so equal robots arrive together
                self.command(data, batch[0][0])
            now = time.monotonic()
            for robot in self.robots.values():
                self.advance(robot, now)
            if now >= next_report:
                next_report = now + 1.0 / self.options.rate
                for robot in self.robots.values():
                    self.report(robot, now)
            self.flush(now)
        self.flush(math.inf)
        return self.outcome or "closed"

    def command(self, data: bytes, received: float) -> None:
        try:
            c = self.end.decode(data)
        except MessageError:
            self.rejected += 1
            return
        if c.kind == "end":
            self.outcome = c.outcome or "ended"
            return
        robot = self.robots.get(c.agent)
        if robot is None:
            self.rejected += 1
        elif c.kind == "hold":
            robot.queue.clear()
            robot.current = None
        else:
            if robot.current is None and not robot.queue:
                robot.clock = received
            robot.queue.append(c)

    def advance(self, robot: SimRobot, now: float) -> None:
        """Move `robot` on through its commands from its clock to `now`."""
        if robot.current is None and not robot.queue:
            robot.clock = now
        while robot.clock < now:
            if robot.current is None:
                if not robot.queue:
                    robot.clock = now
                    return
                robot.current = robot.queue.popleft()
                robot.busy_until = robot.clock + self.options.action_time
            c = robot.current
            if c.kind == "act":
                if now < robot.busy_until:
                    return
                robot.clock = max(robot.clock, robot.busy_until)
                self.act(robot, c, robot.clock)
                robot.current = None
                continue
            if c.x is None or c.y is None or c.cell is None:  # the service always sends them
                robot.current = None
                self.rejected += 1
                continue
            dx, dy = c.x - robot.x, c.y - robot.y
            distance = math.hypot(dx, dy)
            metres_per_s = robot.speed * self.scenario.grid.cell_size
            reach = metres_per_s * (now - robot.clock)
            if reach < distance:
                robot.x, robot.y = robot.x + dx * reach / distance, robot.y + dy * reach / distance
                robot.clock = now
                return
            robot.clock += distance / metres_per_s
            robot.x, robot.y, robot.cell = c.x, c.y, c.cell
            robot.current = None
            self.sense(robot, robot.clock)
            robot.last_arrived = Observation("arrived", robot.agent.name, robot.clock, c.cell)
            self.emit(robot.last_arrived)

    def act(self, robot: SimRobot, c: Command, now: float) -> None:
        """Perform an action: a door opens, a region tells its truth."""
        hidden = None if c.cell is None else self.unresolved.pop(c.cell, None)
        if hidden is None or hidden.traversable is None:
            outcome = "opened"
        else:
            outcome = "traversable" if hidden.traversable else "not traversable"
        robot.last_done = Observation(
            "done", robot.agent.name, now, c.cell, action=c.action, outcome=outcome
        )
        self.emit(robot.last_done)

    # ---- reports ---------------------------------------------------------------------
    def sense(self, robot: SimRobot, now: float) -> None:
        grid = self.scenario.grid
        r0, c0 = grid.row_col(robot.cell)
        for cell, h in sorted(self.unresolved.items()):
            r, c = grid.row_col(cell)
            if abs(r - r0) + abs(c - c0) <= 1:
                status = self.status(robot.agent, h)
                self.emit(
                    Observation(
                        "sensed", robot.agent.name, now, cell, obstacle=h.type, status=status
                    )
                )

    def status(self, agent: Agent, hidden: HiddenObstacle) -> str:
        """What a robot's sensors tell of an obstacle: a door is closed; an uncertain region's
        truth only a robot with the action that resolves it (sense) can tell."""
        if hidden.traversable is None:
            return "closed"
        if self.scenario.obstacle_type(hidden.type).action not in agent.capabilities:
            return "unknown"
        return "traversable" if hidden.traversable else "not traversable"

    def report(self, robot: SimRobot, now: float) -> None:
        self.report_position(robot, now)
        if robot.current is None and not robot.queue:
            for o in (robot.last_arrived, robot.last_done):
                if o is not None:
                    self.emit(dataclasses.replace(o, stamp=now))

    def report_position(self, robot: SimRobot, now: float) -> None:
        noise = self.options.noise
        x = robot.x + (self.random.gauss(0, noise) if noise else 0.0)
        y = robot.y + (self.random.gauss(0, noise) if noise else 0.0)
        self.emit(Observation("position", robot.agent.name, now, x=x, y=y))

    def emit(self, o: Observation) -> None:
        silent_after = self.options.silent.get(o.agent)
        if silent_after is not None and o.stamp - self.started >= silent_after:
            return
        if self.options.drop and self.random.random() < self.options.drop:
            return
        delay = self.random.uniform(0, self.options.delay) if self.options.delay else 0.0
        self.sent += 1
        self.outbox.append((o.stamp + delay, self.sent, o))

    def flush(self, now: float) -> None:
        """Send the messages whose delay is over, the earliest due first."""
        due = sorted(m for m in self.outbox if m[0] <= now)
        self.outbox = [m for m in self.outbox if m[0] > now]
        for _, _, o in due:
            self.end.transport.send(self.end.encode(o))
