"""Scenario × agent × objective × known obstacles (× start state) → one GR(1) spec.

The formulation is the paper's, with the smallest encoding that carries it:

- **Position** `cell_<agent>`: an integer OUTPUT holding the paper's cell index
  (row × cols + col) over `lo...hi`, the lowest to the highest free cell. Cell numbers keep the
  spec readable and comparable with the paper; on the case-study maps this costs no bit over an
  index into the free-cell list (door map: 63 codes vs 50 free cells, 6 bits either way). Walls are
  excluded by construction: SYS_INIT is a free cell and every SYS_TRANS motion line leads to
  free cells only.
- **Heading** (heading model only) `heading_<agent>: 0...3`, 0=N 1=E 2=S 3=W (clockwise), and
  the boolean `moving_<agent>`, false after a stop: from a stop Digit may only restart straight
  ahead, so the spec must remember it.
- **Objectives**: `patrol: [A, B]` (eq. 6) adds the boolean `scout_<agent>`: false while the
  agent heads for A; it becomes true when the agent enters A and false again when it enters B;
  liveness `[]<> scout` and `[]<> !scout`, so every play visits A and B alternately forever.
  `visit: [c0, …, ck-1]` adds the counter `visit_<agent>: 0...k` (targets reached so far, in
  order; liveness `[]<> visit = k`); once all are reached the agent stays at the last one.
  `stay` adds nothing: the agent remains at its start cell; `stay: CELL` elsewhere is liveness
  `[]<> cell = CELL` and, once there, staying.
- **Obstacles**: eq. 1, `[]!s` for every known obstacle s; eq. 3, a typed (resolvable)
  obstacle whose action the agent lacks is avoided the same way; one the agent can resolve is
  not avoided (it goes there to resolve it).
- **No inputs**: other agents are ignored (the paper's assumption that the quadcopter flies
  above Digit), so the environment has no variables and a single trivial move; the strategy
  is the agent's plan. `others: avoid` is not supported yet.

SYS_INIT is the start state exactly (for resynthesis: where the agent stands, and the `scout`
value carried over).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from teamsynth.errors import TeamsynthError, check
from teamsynth.scenario.model import Agent, Grid, HiddenObstacle, Motion, Objective, Scenario
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.spec import motion as mm
from teamsynth.spec.encoding import decode
from teamsynth.spec.gr1 import GR1Spec, Line, Var, comment
from teamsynth.spec.motion import HEADINGS, Pose


class SpecCompileError(TeamsynthError):
    """A scenario/agent combination the compiler cannot turn into a spec."""


class NotSupportedYet(TeamsynthError, NotImplementedError):
    """A scenario feature teamsynth will support but does not yet."""


State = int | Pose


@dataclass(frozen=True)
class AgentEncoding:
    """Which spec variables hold an agent's state, and how to read them back."""

    agent: str
    motion: Motion
    cell: Var
    heading: Var | None = None
    moving: Var | None = None
    scout: Var | None = None
    visit: Var | None = None

    @property
    def outputs(self) -> tuple[Var, ...]:
        extra = (self.heading, self.moving, self.scout, self.visit)
        return (self.cell, *(v for v in extra if v is not None))

    def state(self, values: Mapping[str, int | bool]) -> State:
        """The motion state (a cell, or a Pose) in decoded `values`."""
        cell = int(values[self.cell.name])
        if self.motion is Motion.OMNI:
            return cell
        check(self.heading is not None and self.moving is not None, "heading model variables")
        return Pose(cell, HEADINGS[int(values[self.heading.name])], bool(values[self.moving.name]))

    def values(self, state: State) -> dict[str, int | bool]:
        """The inverse of `state`: variable values of a motion state."""
        if isinstance(state, Pose):
            check(self.heading is not None and self.moving is not None, "heading model variables")
            return {
                self.cell.name: state.cell,
                self.heading.name: HEADINGS.index(state.heading),
                self.moving.name: state.moving,
            }
        return {self.cell.name: state}

    def decode(self, variables: Iterable[str], bits: Iterable[int | bool]) -> dict:
        """All values of an automaton state (see `encoding.decode`)."""
        return decode(tuple(variables), tuple(bits))


@dataclass(frozen=True)
class CompiledAgent:
    """One agent's spec: the GR(1) model, its structured-slugs text, and its encoding."""

    scenario: str
    agent: str
    grid: Grid
    gr1: GR1Spec
    encoding: AgentEncoding
    start: State
    #: cells the agent must never enter (eq. 1 and eq. 3)
    avoided: tuple[int, ...]

    @property
    def structured(self) -> str:
        return self.gr1.to_structured()

    def slugsin(self) -> str:
        return compile_structured(self.structured, self.source)

    def spec(self) -> Spec:
        return parse_slugsin(self.slugsin(), self.source)

    @property
    def source(self) -> str:
        return f"{self.scenario}/{self.agent}.structuredslugs"


def _is(var: Var, value: int | bool, primed: bool = False) -> str:
    name = var.name + ("'" if primed else "")
    if var.low is None:
        return name if value else f"!{name}"
    return f"{name} = {int(value)}"


def _eq(values: Mapping[Var, int | bool], primed: bool = False) -> str:
    return " & ".join(_is(v, x, primed) for v, x in values.items())


def _motion_lines(enc: AgentEncoding, scenario: Scenario) -> list[Line]:
    grid = scenario.grid
    lines = [comment(f"motion model '{enc.motion.value}': each state's successors")]
    if enc.motion is Motion.OMNI:
        for c in grid.free_cells:
            nexts = " | ".join(_is(enc.cell, n, True) for n in sorted(mm.omni(grid, c)))
            lines.append(Line(f"{_is(enc.cell, c)} -> ({nexts})"))
        return lines
    check(enc.heading is not None and enc.moving is not None, "heading model variables")
    lines.append(comment("per cell and heading: stop; forward; only while moving, turn left/right"))
    for c in grid.free_cells:
        for h in HEADINGS:
            walking = mm.heading(grid, Pose(c, h, True))
            standing = mm.heading(grid, Pose(c, h, False))
            order = (None, h, mm.left_of(h), mm.right_of(h))  # stop, forward, left, right
            options = []
            for p in sorted(walking, key=lambda p: order.index(p.heading if p.moving else None)):
                step = f"({_eq(_pose(enc, p), primed=True)})"
                options.append(step if p in standing else f"({enc.moving.name} & {step[1:]}")
            here = f"{_is(enc.cell, c)} & {_is(enc.heading, HEADINGS.index(h))}"
            lines.append(Line(f"{here} -> {' | '.join(options)}"))
    return lines


def _pose(enc: AgentEncoding, p: Pose) -> dict[Var, int | bool]:
    check(enc.heading is not None and enc.moving is not None, "heading model variables")
    return {enc.cell: p.cell, enc.heading: HEADINGS.index(p.heading), enc.moving: p.moving}


def _avoided(
    scenario: Scenario, agent: Agent, known: Iterable[int | HiddenObstacle]
) -> tuple[list[Line], tuple[int, ...]]:
    """eq. 1 and eq. 3: comment lines saying why, and the cells to avoid."""
    notes: list[Line] = []
    cells: list[int] = []
    for k in known:
        if isinstance(k, HiddenObstacle):
            try:
                kind = scenario.obstacle_type(k.type)
            except KeyError:
                valid = ", ".join(t.name for t in scenario.obstacle_types) or "none"
                raise SpecCompileError(
                    f"unknown obstacle type '{k.type}' at cell {k.cell}; types are: {valid}",
                    k.location,
                ) from None
            if kind.action in agent.capabilities:
                notes.append(comment(f"{k.type} at {k.cell}: {agent.name} can {kind.action} it"))
                continue
            notes.append(comment(f"eq. 3: {k.type} at {k.cell}, {agent.name} cannot {kind.action}"))
            cell = k.cell
        else:
            notes.append(comment(f"eq. 1: known obstacle at {k}"))
            cell = int(k)
        if cell not in cells:
            cells.append(cell)
    return notes, tuple(cells)


def _start(scenario: Scenario, agent: Agent, start: State | None) -> State:
    if agent.motion is Motion.OMNI:
        cell = agent.start if start is None else start
        if isinstance(cell, Pose):
            raise SpecCompileError(f"agent '{agent.name}' moves omni: its start is a cell")
        where = cell
    else:
        if start is None:
            if agent.heading is None:
                raise SpecCompileError(
                    f"agent '{agent.name}' has motion 'heading' but no start heading",
                    agent.location,
                )
            start = Pose(agent.start, agent.heading, False)
        elif not isinstance(start, Pose):
            h = agent.heading
            if h is None:
                raise SpecCompileError(f"agent '{agent.name}': a heading start needs a heading")
            start = Pose(int(start), h, False)
        where = start.cell
    if not scenario.grid.free(where):
        raise SpecCompileError(f"agent '{agent.name}' starts at {where}, not a free cell")
    return start if agent.motion is Motion.HEADING else where


def _objective_lines(
    enc: AgentEncoding, objective: Objective, start: State
) -> tuple[list[Line], list[Line], list[Line]]:
    """(SYS_INIT, SYS_TRANS, SYS_LIVENESS) lines of the objective."""
    cell = enc.cell
    if objective.kind == "stay":
        here = start.cell if isinstance(start, Pose) else start
        there = objective.cells[0] if objective.cells else here
        if there == here:
            return [], [comment(f"stay at {here}"), Line(_is(cell, here, True))], []
        trans = [
            comment(f"go to {there} and stay"),
            Line(f"{_is(cell, there)} -> {_is(cell, there, True)}"),
        ]
        return [], trans, [Line(_is(cell, there))]
    if objective.kind == "patrol":
        a, b = objective.cells
        s = enc.scout
        check(s is not None, "patrol has its scout variable")
        trans = [
            comment(f"eq. 6: patrol {a} and {b}; {s.name} is true from reaching {a} to {b}"),
            Line(f"{_is(cell, a, True)} -> {s.name}'"),
            Line(f"{_is(cell, b, True)} -> !{s.name}'"),
            Line(f"!({_is(cell, a, True)}) & !({_is(cell, b, True)}) -> ({s.name}' <-> {s.name})"),
        ]
        return [], trans, [Line(s.name), Line(f"!{s.name}")]
    if objective.kind == "visit":
        v = enc.visit
        check(v is not None, "visit has its counter")
        k = len(objective.cells)
        trans = [comment(f"visit {list(objective.cells)} in order; {v.name} = targets reached")]
        for i, c in enumerate(objective.cells):
            trans.append(Line(f"{_is(v, i)} & {_is(cell, c, True)} -> {_is(v, i + 1, True)}"))
            trans.append(Line(f"{_is(v, i)} & !({_is(cell, c, True)}) -> {_is(v, i, True)}"))
        trans.append(comment("all reached: stay at the last one"))
        trans.append(Line(f"{_is(v, k)} -> {_is(v, k, True)} & {cell.name}' = {cell.name}"))
        return [Line(_is(v, 0))], trans, [Line(_is(v, k))]
    raise SpecCompileError(
        f"unknown objective '{objective.kind}'; objectives are: patrol, visit, stay",
        objective.location,
    )


def _encoding(scenario: Scenario, agent: Agent, objective: Objective) -> AgentEncoding:
    free = scenario.grid.free_cells
    if not free:
        raise SpecCompileError(f"scenario '{scenario.name}' has no free cell")
    n = agent.name
    cell = Var(f"cell_{n}", min(free), max(free))
    heading = moving = scout = visit = None
    if agent.motion is Motion.HEADING:
        heading, moving = Var(f"heading_{n}", 0, 3), Var(f"moving_{n}")
    if objective.kind == "patrol":
        if len(objective.cells) != 2 or objective.cells[0] == objective.cells[1]:
            raise SpecCompileError(
                f"patrol needs two different cells, got {list(objective.cells)}",
                objective.location,
            )
        scout = Var(f"scout_{n}")
    elif objective.kind == "visit":
        if not objective.cells:
            raise SpecCompileError("visit needs at least one cell", objective.location)
        visit = Var(f"visit_{n}", 0, len(objective.cells))
    return AgentEncoding(n, agent.motion, cell, heading, moving, scout, visit)


def compile_agent(
    scenario: Scenario,
    agent_name: str,
    objective: Objective | None = None,
    known_obstacles: Iterable[int | HiddenObstacle] = (),
    start: State | None = None,
    scout: bool = False,
) -> CompiledAgent:
    """The GR(1) spec of one agent. `objective` defaults to the agent's own; `known_obstacles`
    are plain cells (eq. 1) or typed obstacles (eq. 3: avoided unless the agent can resolve
    them); `start` is a cell (omni) or a Pose (heading; a bare cell means the agent's start
    heading, standing); `scout` is the patrol flag's initial value (true: heading for B)."""
    try:
        agent = scenario.agent(agent_name)
    except KeyError:
        names = ", ".join(a.name for a in scenario.agents) or "none"
        raise SpecCompileError(f"unknown agent '{agent_name}'; agents are: {names}") from None
    if agent.others == "avoid":
        raise NotSupportedYet("others: avoid is not supported yet", agent.location)
    objective = agent.objective if objective is None else objective
    enc = _encoding(scenario, agent, objective)
    begin = _start(scenario, agent, start)
    notes, avoided = _avoided(scenario, agent, known_obstacles)
    here = begin.cell if isinstance(begin, Pose) else begin
    if here in avoided:
        raise SpecCompileError(f"agent '{agent.name}' starts at {here}, on an obstacle it avoids")
    init_v = {v.name: v for v in enc.outputs}
    init = [Line(_is(init_v[name], x)) for name, x in enc.values(begin).items()]
    if enc.scout is not None:
        init.append(Line(_is(enc.scout, scout)))
    o_init, o_trans, o_live = _objective_lines(enc, objective, begin)
    trans = _motion_lines(enc, scenario)
    trans += notes + [Line(f"!({_is(enc.cell, c, True)})") for c in avoided]
    header = _header(scenario, agent, enc, objective)
    gr1 = GR1Spec(
        outputs=enc.outputs,
        sys_init=tuple(init + o_init),
        sys_trans=tuple(trans + o_trans),
        sys_liveness=tuple(o_live),
        header=header,
    )
    return CompiledAgent(scenario.name, agent.name, scenario.grid, gr1, enc, begin, avoided)


def _header(scenario: Scenario, agent: Agent, enc: AgentEncoding, objective: Objective):
    g = scenario.grid
    lines = [
        f"teamsynth: agent '{agent.name}' of scenario '{scenario.name}', "
        f"motion {agent.motion.value}, objective {objective.kind} {list(objective.cells)}",
        f"{enc.cell.name}: cell index row*{g.cols}+col of a {g.rows}x{g.cols} grid "
        "(free cells only are ever reached)",
    ]
    if enc.heading is not None and enc.moving is not None:
        lines.append(f"{enc.heading.name}: 0=N 1=E 2=S 3=W; {enc.moving.name}: false after a stop")
    lines.append("no inputs: other agents are ignored")
    return tuple(lines)


def agent_spec(
    scenario: Scenario,
    agent_name: str,
    objective: Objective | None = None,
    known_obstacles: Iterable[int | HiddenObstacle] = (),
    start: State | None = None,
    scout: bool = False,
) -> str:
    """Structured-slugs text of one agent's spec (see `compile_agent`)."""
    return compile_agent(scenario, agent_name, objective, known_obstacles, start, scout).structured
