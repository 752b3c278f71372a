"""Deadlock resolution: agents that avoid each other and wait for each other move on.

Two agents that avoid each other and meet (in a corridor, at a doorway) each win their own
game by waiting: the spec assumes the teammate will back off or pass, and neither does. The
rules, for an agent that stood still in the last tick and would again:

- *give way*: when a teammate that also stood still, and whose spec keeps clear of this
  agent (one that ignores it flies above), has this agent on a shortest way to the cell it
  heads for, this agent goes to the nearest cell its motion model reaches off that way (the
  pocket), and holds it until the teammate has passed; one that cannot stay in the pocket (a
  moving Digit in one that faces a wall) goes on, but keeps off the teammate's way until it
  has passed (the executor's `keeping_off`). Right of way goes to the earlier agent
  in the scenario, unless the later one has no pocket (a corridor whose only bay is behind
  the earlier agent): then the earlier one gives way;
- *go first*: the earliest of the agents that stood still, not holding a pocket, steps
  nearer its target while it can (agents that each wait for the other to pass first);
  nearer by its motion model's moves, so a Digit facing away sets off to turn round;
- *not nose to nose*: a heading agent does not step, by its plan or going first, to face a
  heading teammate in the next cell; it stops where it is instead. Two stopped Digits
  facing each other restart only straight ahead, into each other, and each spec allows it
  because it takes the teammate's motion for omni (it could back off); stopped one cell
  short, they leave room for one to give way by turning off the other's way; nor does it
  give way by a step that leaves it nose to nose where its winning set accepts no next step
  towards the pocket (it would stop there for good, `stranded`).

Every step taken is one the agent's controller accepts (its winning set, its liveness goal
kept), and each detour from its strategy is finite, so its objective stays guaranteed; an
agent whose controller cannot follow such a move (an automaton with no node there) keeps its
own plan. Where nothing can be done (a corridor with no bay) the run still ends in a
deadlock. The decisions are plain values; the executor applies them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from teamsynth.graphs import distances, reverse
from teamsynth.runtime.controller import Controller
from teamsynth.runtime.events import GaveWay, PressedOn
from teamsynth.runtime.progress_choice import distances as cell_distances
from teamsynth.runtime.progress_choice import next_states
from teamsynth.scenario import motion as mm
from teamsynth.scenario.model import Grid, Motion
from teamsynth.scenario.motion import Pose, State, cell_of, right_of


@dataclass(frozen=True)
class Crossing:
    """What deadlock resolution looks at, per agent: where each stands, what it heads for,
    the cells it keeps out of, and whether it stood still in the last tick."""

    grid: Grid
    #: agent names in priority order (the scenario's)
    order: Sequence[str]
    states: Mapping[str, State]
    motions: Mapping[str, Motion]
    targets: Mapping[str, frozenset[int]]
    avoided: Mapping[str, tuple[int, ...]]
    #: the agents each agent's spec keeps clear of (its inputs): only those can be in its way
    avoids: Mapping[str, frozenset[str]]
    still: frozenset[str]
    #: the agents holding a pocket, by the teammate they give way to
    holding: Mapping[str, str]

    @property
    def cells(self) -> dict[str, int]:
        return {n: cell_of(s) for n, s in self.states.items()}

    def way(self, name: str) -> frozenset[int]:
        """The cells on some shortest way of `name` to its targets (others not counted)."""
        targets, avoided = self.targets[name], self.avoided[name]
        to_target = cell_distances(self.grid, targets, avoided)
        here = self.cells[name]
        if here not in to_target:
            return frozenset()
        from_here = cell_distances(self.grid, {here}, avoided)
        total = to_target[here]
        return frozenset(c for c, d in from_here.items() if d + to_target.get(c, total) == total)

    def in_way(self, name: str, of: str) -> bool:
        """Whether `name` stands on `of`'s way, short of its targets, and `of` keeps clear of it."""
        here = self.cells[name]
        return name in self.avoids[of] and here in self.way(of) and here not in self.targets[of]

    def pocket(self, name: str, of: str) -> tuple[int, State] | None:
        """The nearest cell `name` can reach by its motion model (not through another agent)
        that is off `of`'s way and not one of its targets, and the first step there; None if
        there is none (a Digit cannot back out of a corridor it faces along)."""
        others = {c for n, c in self.cells.items() if n != name}
        off = self.way(of) | self.targets[of]
        for state, first in _routes(
            self.grid, self.motions[name], self.states[name], {*self.avoided[name], *others}
        ):
            if cell_of(state) not in off:
                return cell_of(state), first
        return None

    def presses_on(self, name: str) -> bool:
        """Whether `name` goes first: it is the earliest of the agents that stood still and
        have somewhere to head for (the others wait for it, as their strategies do)."""
        waiting = [
            n for n in self.order if n in self.still and n not in self.holding and self.targets[n]
        ]
        waiting = [n for n in waiting if not self.arrived(n)]
        return bool(waiting) and waiting[0] == name

    def keeps_waiting(self, name: str, cell: int) -> bool:
        """Whether `name`, holding a pocket, must not step to `cell` yet: the teammate it gives
        way to has not reached its target, and `cell` is on its way or where it stands."""
        other = self.holding.get(name)
        if other is None or self.arrived(other):
            return False
        return cell in self.kept_clear(other)

    def arrived(self, name: str) -> bool:
        """Whether `name` stands on one of its targets (one giving way to it may move on)."""
        return self.cells[name] in self.targets[name]

    def kept_clear(self, name: str) -> frozenset[int]:
        """Where an agent giving way to `name` must not step: its way, and where it stands."""
        return self.way(name) | {self.cells[name]}

    def head_on(self, name: str, planned: State) -> bool:
        """Whether `planned` would leave heading agent `name` facing a heading teammate it
        keeps clear of, nose to nose in the next cell: two stopped Digits facing each other
        restart only straight ahead, into each other, so neither could ever move again."""
        if not isinstance(planned, Pose):
            return False
        ahead = self.grid.neighbour(planned.cell, planned.heading)
        facing = right_of(right_of(planned.heading))
        return any(
            isinstance(s, Pose) and s.cell == ahead and s.heading == facing
            for o, s in self.states.items()
            if o != name and o in self.avoids[name]
        )

    def gives_way_to(self, name: str) -> tuple[str, tuple[int, State]] | None:
        """The teammate `name` gives way to, the pocket it heads for and its first step
        there, or None."""
        if name not in self.still:
            return None
        rank = self.order.index
        for other in self.order:
            if other == name or other not in self.still or not self.in_way(name, other):
                continue
            # the other has right of way if earlier, or if it cannot give way itself
            other_yields = self.in_way(other, name) and self.pocket(other, name) is not None
            if rank(other) > rank(name) and other_yields:
                continue
            pocket = self.pocket(name, other)
            if pocket is not None:
                return other, pocket
        return None


@dataclass(frozen=True)
class Yield:
    """The move an agent takes to give way, the controller moved there, and its event."""

    state: State
    controller: Controller
    event: GaveWay


@dataclass(frozen=True)
class PressOn:
    """The move an agent first in line takes towards its target, the controller moved
    there, and its event."""

    state: State
    controller: Controller
    event: PressedOn


def deadlock_resolution(
    crossing: Crossing,
    name: str,
    state: State,
    controller: Controller,
    inputs: Mapping[str, int | bool],
) -> Yield | PressOn | None:
    """What `name`, which stood still and would again, does instead: a step towards its
    pocket to give way; or, in no one's way and first in line, a step nearer its own target;
    or None (it waits)."""
    chosen = crossing.gives_way_to(name)
    if chosen is not None:
        other, (pocket, first) = chosen
        moved = controller.accepts(first, inputs)
        if (
            moved is not None
            and moved.state == first
            and not stranded(crossing, name, first, pocket, moved, inputs)
        ):
            return Yield(first, moved, GaveWay(name, other, pocket, cell_of(first)))
    if crossing.presses_on(name):
        step = press_on(crossing, name, state, controller, inputs)
        if step is not None:
            return PressOn(*step, PressedOn(name, cell_of(step[0])))
    return None


def stranded(
    crossing: Crossing,
    name: str,
    first: State,
    pocket: int,
    moved: Controller,
    inputs: Mapping[str, int | bool],
) -> bool:
    """Whether a first step towards a pocket would leave heading agent `name` nose to nose
    with a teammate with no next step there its winning set accepts (the teammates where
    they stand): it would stop there, and two stopped Digits facing each other never move
    again."""
    if not crossing.head_on(name, first):
        return False
    there = replace(crossing, states={**crossing.states, name: first})
    return towards(there, name, pocket, moved, inputs) is None


def press_on(
    crossing: Crossing,
    name: str,
    state: State,
    controller: Controller,
    inputs: Mapping[str, int | bool],
) -> tuple[State, Controller] | None:
    """The next step of an agent going first: nearer its target, a move its winning set
    accepts; None at its target or where no such step is free (it follows its strategy
    again: a finite detour from it, so the strategy's guarantee stands)."""
    if crossing.cells[name] in crossing.targets[name]:
        return None
    return _nearer(crossing, name, state, controller, inputs, crossing.targets[name])


def towards(
    crossing: Crossing,
    name: str,
    pocket: int,
    controller: Controller,
    inputs: Mapping[str, int | bool],
) -> tuple[State, Controller] | None:
    """The next step of an agent on its way to the pocket it gives way into, if its
    controller accepts it; None once there, or where no accepted step leads there."""
    state = crossing.states[name]
    if cell_of(state) == pocket:
        return None
    others = {c for n, c in crossing.cells.items() if n != name}
    blocked = {*crossing.avoided[name], *others}
    for reached, first in _routes(crossing.grid, crossing.motions[name], state, blocked):
        if cell_of(reached) == pocket:
            moved = controller.accepts(first, inputs)
            return None if moved is None or moved.state != first else (first, moved)
    return None


def _routes(
    grid: Grid, motion: Motion, start: State, blocked: set[int]
) -> Iterator[tuple[State, State]]:
    """The states reachable from `start` by the motion model through cells not `blocked`,
    nearest first, each with the first step of a shortest way there."""
    first: dict[State, State] = {}
    layer = [start]
    seen = {start}
    while layer:
        nxt = []
        for s in layer:
            for m in next_states(motion, grid, s):
                if m in seen or cell_of(m) in blocked:
                    continue
                seen.add(m)
                first[m] = m if s == start else first[s]
                nxt.append(m)
                if cell_of(m) != cell_of(start):
                    yield m, first[m]
        layer = nxt


def standing(state: State) -> State:
    """`state` stood still in: a heading agent's pose stopped."""
    return Pose(state.cell, state.heading, False) if isinstance(state, Pose) else state


def hold(
    state: State, planned: State, controller: Controller, inputs: Mapping[str, int | bool]
) -> tuple[State, Controller] | None:
    """Staying at `state` (a Digit stops there) instead of the `planned` move, for an agent
    holding a pocket (see `Crossing.keeps_waiting`) or about to face a teammate nose to nose
    (`Crossing.head_on`); None where it plans to stay anyway, or its winning set does not
    accept staying (then it follows its strategy)."""
    stay = standing(state)
    if planned == stay:
        return None
    stayed = controller.accepts(stay, inputs)
    return None if stayed is None or stayed.state != stay else (stay, stayed)


def _nearer(
    crossing: Crossing,
    name: str,
    state: State,
    controller: Controller,
    inputs: Mapping[str, int | bool],
    goal: frozenset[int],
) -> tuple[State, Controller] | None:
    """The move nearest `goal`, and strictly nearer than here, that the controller accepts
    (its winning set), onto no teammate's cell; None if there is none. Distances are steps
    of the agent's motion model (a Digit facing away from its target is nearer once it has
    started moving, though its cell is farther), and go through the teammates: pressing on
    never takes a detour round one, which would only meet it again."""
    taken = {c for n, c in crossing.cells.items() if n != name}
    motion = controller.encoding.motion
    steps = _steps_to(crossing.grid, motion, goal, crossing.avoided[name])
    here = steps(state)
    best: tuple[int, State, Controller] | None = None
    for move in next_states(motion, crossing.grid, state):
        to_go = steps(move)
        if cell_of(move) in taken or to_go >= here or crossing.head_on(name, move):
            continue
        moved = controller.accepts(move, inputs)
        if moved is None or moved.state != move:
            continue
        if best is None or to_go < best[0]:
            best = (to_go, move, moved)
    return None if best is None else best[1:]


def _steps_to(
    grid: Grid, motion: Motion, goal: frozenset[int], avoided: Iterable[int]
) -> Callable[[State], int]:
    """The fewest moves of `motion` from a state to a cell of `goal` (0 from inside it),
    never entering a cell `avoided`; more moves than the map has states where there is no
    way. One backward search on the motion graph serves every state asked about."""
    g = mm.motion_graph(grid, motion)
    allowed = ~np.isin(g.cell, list(avoided))
    back_ptr, back = reverse(g.ptr, g.succ)
    # from each allowed state: moves to an allowed goal state through allowed states
    level = distances(back_ptr, back, np.isin(g.cell, list(goal)) & allowed, allowed=allowed)
    far = g.size + 1

    def steps(state: State) -> int:
        if cell_of(state) in goal:
            return 0
        i = g.index(state)
        ahead = level[g.succ[g.ptr[i] : g.ptr[i + 1]]]
        ahead = ahead[ahead >= 0]
        return int(ahead.min()) + 1 if ahead.size else far

    return steps
