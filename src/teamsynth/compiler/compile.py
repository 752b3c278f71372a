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
- **Other agents**, `others: ignore` (the default): ignored (the paper's assumption that the
  quadcopter flies above Digit), so there are no inputs, the environment has a single trivial
  move, and the strategy is the agent's plan.
- **Other agents**, each modelled as `Agent.model_of` says: ignored, observed (below) or
  through belief (`belief`'s docstring: the input also takes one value per belief region, and
  the output `prev_<agent>` remembers where the agent last looked from). Collision lines (the
  other never moves onto this agent, this agent never where the other moves to, and no two
  others in one cell) are written only for agents that can collide (`Scenario.collide`: by
  capability, a flier above a walker cannot; the scenario's `collisions` decide over that).
- **Other agents**, observed (`others: avoid` or `observe`): moving obstacles, their motion an
  environment assumption. Each other agent o is an integer INPUT `cell_<o>` over the range of
  `cell_<agent>`; ENV_INIT is where o stands. ENV_TRANS: o stays or moves N/E/S/W into a free
  cell, the omni rule whatever o's model: exact for omni, a sound over-approximation of the
  heading model (a heading agent's next cell is always one of these); o never enters a known
  obstacle it avoids (eq. 1/3 with o's capabilities) nor this agent's current cell, and no two
  other agents enter one cell. SYS_TRANS: collision avoidance, `cell_<agent>' != cell_<o>'`
  (the environment moves first, then the agent: Mealy). ENV_LIVENESS: o enters each of its
  own targets infinitely often (a patrol's A and B; a visit's last target and a stay's cell,
  where it ends up; one of a `reach`'s cells), unless this agent stands on it or in the only
  way there: without that exception the agent could win by shutting o out instead of doing
  its job. A target o cannot reach gets no assumption. The assumptions hold of the real o
  while o avoids too (an `ignore` agent may break them). Resynthesis passes the others'
  current cells and objectives (`others`, `other_objectives`; by default their scenario starts
  and objectives).
  With two or more such agents that can collide with this one, ENV_LIVENESS also says that
  infinitely often none of them is next to it once they moved (`_apart_lines`); without it
  two of them could hold any cell for ever by taking turns. Consequences: the environment
  may hold o in a one-cell-wide passage for ever (when o is to stay there) or whenever this
  agent needs it, and next to a teammate's resting cell two others may still take turns;
  such specs are unrealizable, a verdict, not an error. A strategy may wait
  for as long as o keeps away from its targets, so two `avoid` agents may wait for each other.
  Both sides can always stay (the compiler refuses two agents on one cell, or an agent on an
  obstacle it avoids), so no play is decided by a player left without a move.

SYS_INIT is the start state exactly (for resynthesis: where the agent stands, and the `scout`
value carried over).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache

from teamsynth.compiler.belief import BeliefInput, belief_lines
from teamsynth.compiler.encoding import decode
from teamsynth.compiler.gr1 import GR1Spec, Line, Origin, Var, comment
from teamsynth.errors import InvariantViolation, TeamsynthError
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import (
    Agent,
    Grid,
    HiddenObstacle,
    Motion,
    Objective,
    Patrol,
    Reach,
    Scenario,
    Sight,
    Stay,
    Visit,
    Wait,
)
from teamsynth.scenario.motion import HEADINGS, Pose, State, cell_of
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured


class SpecCompileError(TeamsynthError):
    """A scenario/agent combination the compiler cannot turn into a spec."""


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
    #: each other agent modelled (observed or through belief): its name and the input holding
    #: its cell (or belief value), scenario order
    other_cells: tuple[tuple[str, Var], ...] = ()
    #: the belief inputs among `other_cells`, and what their values mean
    beliefs: tuple[BeliefInput, ...] = ()
    #: with beliefs: where the agent stood one step ago (see `belief`)
    prev: Var | None = None

    @property
    def outputs(self) -> tuple[Var, ...]:
        # Declaration order is the strategy's tie-break (SLUGS determinizes variable by
        # variable, FALSE first): heading first makes Digit prefer, between equally short
        # routes, the turn towards the lower heading code (N, then E, S, W), the routes
        # the paper's Digit took on its case-study maps.
        ordered = (self.heading, self.moving, self.cell, self.scout, self.visit, self.prev)
        return tuple(v for v in ordered if v is not None)

    @property
    def inputs(self) -> tuple[Var, ...]:
        return tuple(v for _, v in self.other_cells)

    def input_values(
        self, cells: Mapping[str, int], seen_from: int | None = None
    ) -> dict[str, int]:
        """Input values from the other agents' true cells (by agent name); a believed agent's
        is what this agent sees of it from `seen_from`, the cell it stood on a step ago (its
        `prev`), which belief inputs need."""
        out = {}
        for name, v in self.other_cells:
            b = self.belief_of(name)
            if b is None:
                out[v.name] = int(cells[name])
            elif seen_from is None:
                raise InvariantViolation(f"{v.name} is a belief input: give where it is seen from")
            else:
                out[v.name] = b.observe(int(cells[name]), seen_from)
        return out

    def belief_of(self, other: str) -> BeliefInput | None:
        """The belief input modelling `other`, or None (observed fully, or ignored)."""
        return next((b for b in self.beliefs if b.other == other), None)

    @property
    def pose(self) -> tuple[Var, Var]:
        """The heading model's heading and moving variables (the omni model has none)."""
        if self.heading is None or self.moving is None:
            raise InvariantViolation(f"internal invariant failed: {self.agent} has a heading")
        return self.heading, self.moving

    def state(self, values: Mapping[str, int | bool]) -> State:
        """The motion state (a cell, or a Pose) in decoded `values`."""
        cell = int(values[self.cell.name])
        if self.motion is Motion.OMNI:
            return cell
        heading, moving = self.pose
        return Pose(cell, HEADINGS[int(values[heading.name])], bool(values[moving.name]))

    def values(self, state: State) -> dict[str, int | bool]:
        """The inverse of `state`: variable values of a motion state."""
        if isinstance(state, Pose):
            heading, moving = self.pose
            return {
                self.cell.name: state.cell,
                heading.name: HEADINGS.index(state.heading),
                moving.name: state.moving,
            }
        return {self.cell.name: state}

    def decode(self, variables: Iterable[str], bits: Iterable[int | bool]) -> dict:
        """All values of an automaton state (see `encoding.decode`)."""
        return decode(tuple(variables), tuple(bits))


@dataclass(frozen=True)
class CompiledAgent:
    """One agent's spec: its encoding and what it was made from, and the GR(1) model with
    its structured-slugs text, made when first asked for (a resynthesis solved on the graph,
    `spec.graph`, never needs the text: on a 64×64 map it is megabytes)."""

    scenario: str
    agent: str
    grid: Grid
    make_gr1: Callable[[], GR1Spec] = field(repr=False, compare=False)
    encoding: AgentEncoding
    start: State
    #: cells the agent must never enter (eq. 1 and eq. 3)
    avoided: tuple[int, ...]
    objective: Objective
    #: the patrol flag's initial value
    scout: bool = False

    @cached_property
    def gr1(self) -> GR1Spec:
        return self.make_gr1()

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


def _tagged(lines: Iterable[Line], origin: Origin) -> list[Line]:
    """`lines` with `origin` on each formula (comments stay as they are)."""
    return [line if line.comment else replace(line, origin=origin) for line in lines]


def _is(var: Var, value: int | bool, primed: bool = False) -> str:
    name = var.name + ("'" if primed else "")
    if var.low is None:
        return name if value else f"!{name}"
    return f"{name} = {int(value)}"


def _eq(values: Mapping[Var, int | bool], primed: bool = False) -> str:
    return " & ".join(_is(v, x, primed) for v, x in values.items())


def _motion_lines(enc: AgentEncoding, scenario: Scenario) -> list[Line]:
    grid, me = scenario.grid, enc.agent
    lines = [comment(f"motion model '{enc.motion.value}': each state's successors")]
    if enc.motion is Motion.OMNI:
        for c in grid.free_cells:
            nexts = " | ".join(_is(enc.cell, n, True) for n in sorted(mm.omni(grid, c)))
            lines.append(Line(f"{_is(enc.cell, c)} -> ({nexts})", origin=Origin("motion", me, c)))
        return lines
    heading, moving = enc.pose
    lines.append(comment("per cell and heading: stop; forward; only while moving, turn left/right"))
    for c in grid.free_cells:
        for h in HEADINGS:
            walking = mm.heading(grid, Pose(c, h, True))
            standing = mm.heading(grid, Pose(c, h, False))
            order = (None, h, mm.left_of(h), mm.right_of(h))  # stop, forward, left, right
            options = []
            for p in sorted(walking, key=lambda p: order.index(p.heading if p.moving else None)):
                step = f"({_eq(_pose(enc, p), primed=True)})"
                options.append(step if p in standing else f"({moving.name} & {step[1:]}")
            here = f"{_is(enc.cell, c)} & {_is(heading, HEADINGS.index(h))}"
            origin = Origin("motion", me, c, h.value)
            lines.append(Line(f"{here} -> {' | '.join(options)}", origin=origin))
    return lines


def _pose(enc: AgentEncoding, p: Pose) -> dict[Var, int | bool]:
    heading, moving = enc.pose
    return {enc.cell: p.cell, heading: HEADINGS.index(p.heading), moving: p.moving}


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
    state: State
    if agent.motion is Motion.OMNI:
        cell = agent.start if start is None else start
        if isinstance(cell, Pose):
            raise SpecCompileError(f"agent '{agent.name}' moves omni: its start is a cell")
        where = state = cell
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
        where, state = start.cell, start
    if not scenario.grid.free(where):
        raise SpecCompileError(f"agent '{agent.name}' starts at {where}, not a free cell")
    return state


def _objective_lines(
    enc: AgentEncoding, objective: Objective, start: State, settle: bool = True
) -> tuple[list[Line], list[Line], list[Line]]:
    """(SYS_INIT, SYS_TRANS, SYS_LIVENESS) lines of the objective; with `settle` false the
    cell a stay or a visit ends at is a liveness target instead of a trap (compile_agent)."""
    cell = enc.cell
    match objective:
        case Stay() | Wait():
            here = start.cell if isinstance(start, Pose) else start
            there = objective.cell if isinstance(objective, Stay) else here
            if not settle:
                return (
                    [],
                    [comment(f"return to {there} infinitely often")],
                    [Line(_is(cell, there))],
                )
            if there == here:
                return [], [comment(f"stay at {here}"), Line(_is(cell, here, True))], []
            trans = [
                comment(f"go to {there} and stay"),
                Line(f"{_is(cell, there)} -> {_is(cell, there, True)}"),
            ]
            return [], trans, [Line(_is(cell, there))]
        case Patrol(a=a, b=b):
            s = enc.scout
            if s is None:
                raise InvariantViolation("a patrol's encoding has its scout variable")
            trans = [
                comment(f"eq. 6: patrol {a} and {b}; {s.name} is true from reaching {a} to {b}"),
                Line(f"{_is(cell, a, True)} -> {s.name}'"),
                Line(f"{_is(cell, b, True)} -> !{s.name}'"),
                Line(
                    f"!({_is(cell, a, True)}) & !({_is(cell, b, True)}) -> ({s.name}' <-> {s.name})"
                ),
            ]
            return [], trans, [Line(s.name), Line(f"!{s.name}")]
        case Reach(targets=targets):
            # eq. 8/10: a helper heads for one of an obstacle's resolution states
            reached = " | ".join(_is(cell, c) for c in targets)
            return [], [comment(f"reach one of {list(targets)}")], [Line(reached)]
        case Visit(targets=targets):
            v = enc.visit
            if v is None:
                raise InvariantViolation("a visit's encoding has its counter")
            k = len(targets)
            trans = [comment(f"visit {list(targets)} in order; {v.name} = targets reached")]
            for i, c in enumerate(targets):
                trans.append(Line(f"{_is(v, i)} & {_is(cell, c, True)} -> {_is(v, i + 1, True)}"))
                trans.append(Line(f"{_is(v, i)} & !({_is(cell, c, True)}) -> {_is(v, i, True)}"))
            if not settle:
                trans.append(comment("all reached: come back to the last one infinitely often"))
                trans.append(Line(f"{_is(v, k)} -> {_is(v, k, True)}"))
                return [Line(_is(v, 0))], trans, [Line(f"{_is(v, k)} & {_is(cell, targets[-1])}")]
            trans.append(comment("all reached: stay at the last one"))
            trans.append(Line(f"{_is(v, k)} -> {_is(v, k, True)} & {cell.name}' = {cell.name}"))
            return [Line(_is(v, 0))], trans, [Line(_is(v, k))]
    raise SpecCompileError(f"unknown objective {objective!r}", objective.location)


def _encoding(scenario: Scenario, agent: Agent, objective: Objective) -> AgentEncoding:
    free = scenario.grid.free_cells
    if not free:
        raise SpecCompileError(f"scenario '{scenario.name}' has no free cell")
    n = agent.name
    cell = Var(f"cell_{n}", min(free), max(free))
    heading = moving = scout = visit = None
    if agent.motion is Motion.HEADING:
        heading, moving = Var(f"heading_{n}", 0, 3), Var(f"moving_{n}")
    if isinstance(objective, Patrol):
        if objective.a == objective.b:
            raise SpecCompileError(
                f"patrol needs two different cells, got {list(objective.cells)}",
                objective.location,
            )
        scout = Var(f"scout_{n}")
    elif isinstance(objective, Visit):
        if not objective.targets:
            raise SpecCompileError("visit needs at least one cell", objective.location)
        visit = Var(f"visit_{n}", 0, len(objective.targets))
    others: list[tuple[str, Var]] = []
    beliefs: list[BeliefInput] = []
    for o in scenario.agents:
        model = agent.model_of(o.name)
        if o.name == n or model.sight is Sight.IGNORE:
            continue
        var = Var(f"cell_{o.name}", cell.low, cell.high)
        if model.sight is Sight.BELIEF:
            regions = model.partition(scenario.grid)
            var = Var(var.name, cell.low, cell.bounds[1] + len(regions))
            first = cell.bounds[1] + 1
            beliefs.append(BeliefInput(o.name, var, scenario.grid, model.radius, regions, first))
        others.append((o.name, var))
    prev = Var(f"prev_{n}", cell.low, cell.high) if beliefs else None
    return AgentEncoding(
        n, agent.motion, cell, heading, moving, scout, visit, tuple(others), tuple(beliefs), prev
    )


def compile_agent(
    scenario: Scenario,
    agent_name: str,
    objective: Objective | None = None,
    known_obstacles: Iterable[int | HiddenObstacle] = (),
    start: State | None = None,
    scout: bool = False,
    *,
    others: Mapping[str, State] | None = None,
    other_objectives: Mapping[str, Objective] | None = None,
    settle: bool = True,
) -> CompiledAgent:
    """The GR(1) spec of one agent. `objective` defaults to the agent's own; `known_obstacles`
    are plain cells (eq. 1) or typed obstacles (eq. 3: avoided unless the agent can resolve
    them); `start` is a cell (omni) or a Pose (heading; a bare cell means the agent's start
    heading, standing); `scout` is the patrol flag's initial value (true: heading for B);
    under `others: avoid`, `others` are other agents' current cells by name (a Pose stands for
    its cell) and `other_objectives` their current objectives; agents left out stand at their
    scenario starts and pursue their scenario objectives. With `settle` false, a stay or a
    visit's last target is returned to infinitely often instead of never left again (the
    assignable variant, whose goal input may send the agent anywhere)."""
    try:
        agent = scenario.agent(agent_name)
    except KeyError:
        names = ", ".join(a.name for a in scenario.agents) or "none"
        raise SpecCompileError(f"unknown agent '{agent_name}'; agents are: {names}") from None
    objective = agent.objective if objective is None else objective
    known = tuple(known_obstacles)
    crowd = _other_agents(scenario, agent, others or {}, other_objectives or {})
    enc = _encoding(scenario, agent, objective)
    begin = _start(scenario, agent, start)
    notes, avoided = _avoided(scenario, agent, known)
    here = cell_of(begin)
    if here in avoided:
        raise SpecCompileError(f"agent '{agent.name}' starts at {here}, on an obstacle it avoids")
    # everything but the motion lines now: errors surface here, and only the motion lines
    # (one per cell and heading) are worth putting off
    env = _avoid_lines(scenario, enc, here, crowd, known) if enc.other_cells else _Env()
    init_v = {v.name: v for v in enc.outputs}
    heading = begin.heading.value if isinstance(begin, Pose) else None
    init = _tagged(
        [Line(_is(init_v[name], x)) for name, x in enc.values(begin).items()],
        Origin("start", agent.name, here, heading),
    )
    aim = Origin("objective", agent.name, targets=objective.cells, detail=objective.kind)
    if enc.scout is not None:
        init.append(Line(_is(enc.scout, scout), origin=aim))
    memory = Origin("memory", agent.name, here)
    if enc.prev is not None:
        init.append(Line(_is(enc.prev, here), origin=memory))
    o_init, o_trans, o_live = (
        _tagged(lines, aim) for lines in _objective_lines(enc, objective, begin, settle)
    )
    kinds = {k.cell: k.type for k in known if isinstance(k, HiddenObstacle)}
    rest = notes + [
        Line(
            f"!({_is(enc.cell, c, True)})",
            origin=Origin("obstacle", agent.name, c, detail=kinds.get(c, "obstacle")),
        )
        for c in avoided
    ]
    rest += list(env.sys_trans) + o_trans
    if enc.prev is not None:
        rest += [
            comment("where the agent stood one step ago"),
            Line(f"{enc.prev.name}' = {enc.cell.name}", origin=memory),
        ]

    def make_gr1() -> GR1Spec:
        return GR1Spec(
            inputs=enc.inputs,
            outputs=enc.outputs,
            env_init=env.init,
            sys_init=tuple(init + o_init),
            env_trans=env.trans,
            sys_trans=tuple(_motion_lines(enc, scenario) + rest),
            env_liveness=env.liveness,
            sys_liveness=tuple(o_live),
            header=_header(scenario, agent, enc, objective),
        )

    return CompiledAgent(
        scenario.name, agent.name, scenario.grid, make_gr1, enc, begin, avoided, objective, scout
    )


@dataclass(frozen=True)
class _Other:
    agent: Agent
    cell: int
    objective: Objective


def _other_agents(
    scenario: Scenario,
    agent: Agent,
    cells: Mapping[str, State],
    objectives: Mapping[str, Objective],
) -> tuple[_Other, ...]:
    """The other agents, in scenario order, with their current cells and objectives."""
    names = [a.name for a in scenario.agents if a.name != agent.name]
    for key, given in (("others", cells), ("other_objectives", objectives)):
        for name in given:
            if name not in names:
                valid = ", ".join(names) or "none"
                what = "is the agent itself" if name == agent.name else "is no agent"
                raise SpecCompileError(f"{key}: '{name}' {what}; other agents are: {valid}")
    out = []
    for o in scenario.agents:
        if o.name == agent.name:
            continue
        at = cells.get(o.name, o.start)
        cell = cell_of(at)
        if not scenario.grid.free(cell):
            raise SpecCompileError(f"others: agent '{o.name}' at {cell}, not a free cell")
        out.append(_Other(o, cell, objectives.get(o.name, o.objective)))
    return tuple(out)


@dataclass(frozen=True)
class _Env:
    """The sections `others: avoid` adds: the other agents as environment, and collisions."""

    init: tuple[Line, ...] = ()
    trans: tuple[Line, ...] = ()
    liveness: tuple[Line, ...] = ()
    sys_trans: tuple[Line, ...] = ()


def _avoid_lines(
    scenario: Scenario,
    enc: AgentEncoding,
    here: int,
    crowd: tuple[_Other, ...],
    known: tuple[int | HiddenObstacle, ...],
) -> _Env:
    """Other agents as moving obstacles, observed or through belief (the module docstring and
    `belief`'s); collisions only between agents that can collide (`Scenario.collide`)."""
    grid, me = scenario.grid, enc.agent
    agent = scenario.agent(me)
    modelled = {name: var for name, var in enc.other_cells}
    taken: list[tuple[int, Agent]] = [(here, agent)]
    init, trans, live = [], [], []
    sys_trans: list[Line] = []
    for other in crowd:
        o, cell = other.agent, other.cell
        if o.name not in modelled:
            continue
        var, belief = modelled[o.name], enc.belief_of(o.name)
        collide = scenario.collide(agent, o)
        meets = [a.name for at, a in taken if at == cell and scenario.collide(a, o)]
        if meets:
            raise SpecCompileError(
                f"agents '{meets[0]}' and '{o.name}' are both at {cell}; "
                f"under others: avoid no two agents share a cell"
            )
        taken.append((cell, o))
        _, avoided = _avoided(scenario, o, known)
        if cell in avoided:
            raise SpecCompileError(f"agent '{o.name}' is at {cell}, on an obstacle it avoids")
        seen = cell if belief is None else belief.observe(cell, here)
        init.append(Line(_is(var, seen), origin=Origin("teammate start", me, cell, other=o.name)))
        if belief is None:
            how = "exact" if o.motion is Motion.OMNI else "over-approximating its heading model"
            trans.append(comment(f"{o.name} stays or moves N/E/S/W (the omni rule, {how})"))
            for c in grid.free_cells:
                nexts = " | ".join(_is(var, n, True) for n in sorted(mm.omni(grid, c)))
                moves = Origin("teammate motion", me, c, other=o.name)
                trans.append(Line(f"{_is(var, c)} -> ({nexts})", origin=moves))
        else:
            if enc.prev is None:
                raise InvariantViolation("a belief input comes with the previous own cell")
            positions = frozenset(grid.free_cells) - set(avoided)
            believed = Origin("teammate motion", me, other=o.name, detail="belief")
            trans += _tagged(belief_lines(grid, enc.cell, enc.prev, belief, positions), believed)
        if avoided:
            trans.append(comment(f"{o.name} never enters the known obstacles it avoids"))
            trans += [
                Line(
                    f"!({_is(var, c, True)})",
                    origin=Origin("teammate obstacle", me, c, other=o.name),
                )
                for c in avoided
            ]
        if collide:
            trans.append(comment(f"{o.name} never moves onto {me}"))
            onto = Origin("teammate collision", me, other=o.name)
            trans.append(Line(f"{var.name}' != {enc.cell.name}", origin=onto))
        live += _liveness_lines(grid, enc, o, other.objective, cell, var, avoided, belief)
        if collide:
            if not sys_trans:
                sys_trans.append(comment("collision avoidance: never where another agent moves to"))
            apart = Origin("collision", me, other=o.name)
            sys_trans.append(Line(f"{enc.cell.name}' != {var.name}'", origin=apart))
    pairs = [
        (a, b)
        for i, a in enumerate(crowd)
        for b in crowd[i + 1 :]
        if a.agent.name in modelled
        and b.agent.name in modelled
        and scenario.collide(a.agent, b.agent)
    ]
    if pairs:
        trans.append(comment("no two other agents move onto one cell"))
    for a, b in pairs:
        va, vb = modelled[a.agent.name], modelled[b.agent.name]
        unequal = f"{va.name}' != {vb.name}'"
        if enc.belief_of(a.agent.name) or enc.belief_of(b.agent.name):
            # two belief values may be equal: both out of sight is no meeting
            unequal = f"{unequal} | {va.name}' > {enc.cell.bounds[1]}"
        both = Origin("teammate collision", me, other=a.agent.name, detail=b.agent.name)
        trans.append(Line(unequal, origin=both))
    keepers = [
        (modelled[o.agent.name], o)
        for o in crowd
        if o.agent.name in modelled and scenario.collide(agent, o.agent)
    ]
    live += _apart_lines(grid, enc, keepers)
    return _Env(tuple(init), tuple(trans), tuple(live), tuple(sys_trans))


def _apart_lines(grid: Grid, enc: AgentEncoding, keepers: list[tuple[Var, _Other]]) -> list[Line]:
    """With two or more teammates this agent keeps clear of: infinitely often, after they
    have moved, none of them is on a cell next to this agent's. Without it two teammates
    could take turns in the agent's way for ever (one in a doorway until the other steps in
    as it leaves), each still meeting its own assumptions, and every such spec would be
    unrealizable. The runtime's right of way makes it true (README, deadlock resolution):
    teammates that stand next to each other and wait are parted by one giving way or going
    first. Cells next to a teammate's resting cell (a stay's, a visit's last, a wait's) are
    exempt: a teammate may rightly stay there for good. A belief value is no cell, so a
    teammate out of sight counts as apart (a weaker assumption, so still sound)."""
    if len(keepers) < 2:
        return []
    resting = {r for _, o in keepers if (r := _resting_cell(o.objective, o.cell)) is not None}
    parts = []
    for m in grid.free_cells:
        near = grid.neighbours(m)
        if near and not resting & {m, *near}:
            apart = " & ".join(f"{var.name}' != {n}" for var, _ in keepers for n in near)
            parts.append(f"({_is(enc.cell, m)} -> ({apart}))")
    if not parts:
        return []
    names = ", ".join(o.agent.name for _, o in keepers)
    return [
        comment(f"infinitely often none of {names} is next to {enc.agent} once they moved"),
        Line(" & ".join(parts), origin=Origin("apart", enc.agent, detail=names)),
    ]


def _resting_cell(objective: Objective, cell: int) -> int | None:
    """Where an agent with `objective`, now at `cell`, may end up staying for good."""
    match objective:
        case Visit(targets=targets) if targets:
            return targets[-1]
        case Stay(cell=there):
            return there
        case Wait():
            return cell
    return None


def _live_targets(objective: Objective, cell: int) -> list[tuple[int, ...]]:
    """The cell sets an agent with `objective`, now at `cell`, enters infinitely often."""
    match objective:
        case Patrol(a=a, b=b):
            return [(a,), (b,)]
        case Visit(targets=targets) if targets:
            return [targets[-1:]]  # where a visit ends: it stays there
        case Stay(cell=there):
            return [(there,)]
        case Wait():
            return [(cell,)]
        case Reach(targets=targets) if targets:
            return [tuple(targets)]
    return []


def _liveness_lines(
    grid: Grid,
    enc: AgentEncoding,
    other: Agent,
    objective: Objective,
    cell: int,
    var: Var,
    avoided: tuple[int, ...],
    belief: BeliefInput | None = None,
) -> list[Line]:
    """`other` keeps entering its targets, unless this agent stands on one or in the only way
    there (a cell whose removal cuts `other` off from them). Through belief, a target's
    region's belief value counts too: the other agent may be on it out of sight."""
    lines: list[Line] = []
    me = enc.cell
    for targets in _live_targets(objective, cell):
        goal = frozenset(targets) - set(avoided)
        reach, cuts = _cuts(grid, goal, frozenset(avoided))
        name = " or ".join(map(str, targets))
        if cell not in reach:
            lines.append(comment(f"{other.name} cannot reach {name}: no assumption"))
            continue
        options = [_is(var, t) for t in sorted(goal)]
        if belief is not None:
            options += [_is(var, v) for v in sorted({belief.region_value(t) for t in goal})]
        for m, cut in cuts:
            if cut == reach - {m}:
                options.append(_is(me, m))  # wherever o is
            elif cut:
                # o is never outside `reach`, nor on m (this agent's cell): don't cares
                options.append(f"({_is(me, m)} & {_within(var, cut, reach - cut - {m})})")
        lines.append(
            comment(
                f"{other.name} enters {name} infinitely often, unless {enc.agent} is there "
                "or in the only way there"
            )
        )
        aim = Origin("teammate target", enc.agent, other=other.name, targets=tuple(targets))
        lines.append(Line(" | ".join(options), origin=aim))
    return lines


def _within(var: Var, cells: AbstractSet[int], outside: AbstractSet[int]) -> str:
    """`var` is one of `cells`, as few ranges as possible: a range covers no cell of
    `outside`, and may cover any cell in neither set (one `var` never takes)."""
    runs: list[list[int]] = []
    for c in range(min(cells), max(cells) + 1):
        if c in outside:
            runs.append([])
        elif c in cells:
            if not runs or not runs[-1]:
                runs.append([c, c])
            runs[-1][1] = c
    terms = []
    for lo, hi in (r for r in runs if r):
        if lo == hi:
            terms.append(_is(var, lo))
        else:
            terms.append(f"{lo} <= {var.name} & {var.name} <= {hi}")
    return terms[0] if len(terms) == 1 else "(" + " | ".join(terms) + ")"


# Kept: a resynthesis asks again for the same teammate targets on the same map, and a
# search from every cell of the way there is most of compiling a belief spec
@lru_cache(maxsize=256)
def _cuts(
    grid: Grid, goal: frozenset[int], avoided: frozenset[int]
) -> tuple[frozenset[int], tuple[tuple[int, frozenset[int]], ...]]:
    """The cells from which `goal` can be reached avoiding `avoided`, and for each of them,
    `m`, the cells of that way cut off from `goal` when `m` is blocked."""
    reach = frozenset(_reach(grid, set(goal), set(avoided)))
    cuts = tuple(
        (m, frozenset(reach - _reach(grid, set(goal - {m}), {*avoided, m}) - {m}))
        for m in sorted(reach)
    )
    return reach, cuts


def _reach(grid: Grid, sources: set[int], blocked: set[int]) -> set[int]:
    """Free cells connected to `sources` by N/E/S/W steps through cells not `blocked`."""
    seen = set(sources)
    todo = list(seen)
    while todo:
        for n in grid.neighbours(todo.pop()):
            if n not in seen and n not in blocked:
                seen.add(n)
                todo.append(n)
    return seen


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
    every = [scenario.agent(name) for name, _ in enc.other_cells]
    if (
        enc.other_cells
        and not enc.beliefs
        and agent.others == "avoid"
        and all(scenario.collide(agent, o) for o in every)
    ):
        names = ", ".join(v.name for v in enc.inputs)
        lines.append(f"inputs {names}: the other agents' cells (others: avoid), never shared")
    elif enc.other_cells:
        for o, (_, var) in zip(every, enc.other_cells, strict=True):
            b = enc.belief_of(o.name)
            seen = (
                "cell, always seen"
                if b is None
                else f"cell within sight (radius {b.radius:g}), else {b.first} + "
                f"the index of its belief region ({', '.join(r.name for r in b.regions)})"
            )
            meet = "never shared" if scenario.collide(agent, o) else "they cannot collide"
            lines.append(f"input {var.name}: {o.name}'s {seen}; {meet}")
        if enc.prev is not None:
            lines.append(f"{enc.prev.name}: {agent.name}'s cell one step ago (for belief)")
    elif agent.others == "avoid":
        lines.append("no inputs: there is no other agent to avoid (others: avoid)")
    else:
        lines.append("no inputs: other agents are ignored (others: ignore)")
    return tuple(lines)
