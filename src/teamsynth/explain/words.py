"""The core of a scenario agent's spec, said in the map's terms.

Nothing here is keyed on a scenario: the sentence is computed from the core's Origins (which
obstacles, which teammate's collision rule, which objective) and from searches on the
agent's motion graph (scenario.motion, graphs): which target cannot be reached from where
once the core's obstacles are closed, whether walls alone already cut it off, and which
cells every route passes.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from teamsynth.compiler.compile import CompiledAgent
from teamsynth.compiler.gr1 import Origin
from teamsynth.graphs import distances
from teamsynth.scenario.model import Motion, Patrol, Reach, Scenario, Stay, Visit, Wait
from teamsynth.scenario.motion import Pose, State, cell_of, motion_graph


def sentence(scenario: Scenario, compiled: CompiledAgent, origins: Iterable[Origin]) -> str:
    """One sentence (or two) saying why the agent's objective is unrealizable."""
    found = [o for o in origins if o.agent == compiled.agent]
    me = compiled.agent
    obstacles = {o.cell: o.detail for o in found if o.kind == "obstacle" and o.cell is not None}
    others = list(dict.fromkeys(o.other for o in found if o.kind == "collision" and o.other))
    routes = Routes(scenario, compiled)
    pairs = [(x, y) for x, y in _legs(compiled) if x != y]
    cut_off = pairs
    if isinstance(compiled.objective, Reach) and any(
        y in routes.reached(x, set(obstacles)) for x, y in pairs
    ):
        cut_off = []  # one of a reach's targets will do: none of them is what is cut off
    for x, y in cut_off:
        if y in routes.reached(x, set(obstacles)):
            continue
        target = f"{compiled.objective.kind} target {y}"
        if obstacles and y in routes.reached(x, set()):
            closed = [c for c in sorted(obstacles) if y in routes.reached(x, set(obstacles) - {c})]
            cells = closed or sorted(obstacles)
            what = "; ".join(_obstacle(scenario, me, c, obstacles[c]) for c in cells)
            return f"{me} cannot reach {target}: every route from {_at(x)} passes {what}"
        region = routes.reached(x, set())
        return (
            f"{me} cannot reach {target}: walls shut {_at(x)} in with the cells it can reach "
            f"({_cells(sorted(region))}), and {y} is not among them"
        )
    if others and pairs:
        o = others[0]
        x, y = pairs[0]
        cut = routes.on_every_route(x, y)
        theirs = _their_targets(scenario, compiled, found, o)
        start = next((t.cell for t in found if t.kind == "teammate start" and t.other == o), None)
        if start is None:
            start = scenario.agent(o).start
        needed = set()
        for t in theirs:
            needed |= {*routes.on_every_route(start, t, omni=True), t}
        shared = sorted(set(cut) & needed)
        goal = _objective(compiled)
        head = f"{me} cannot {goal} while keeping clear of {o}"
        if not cut:
            return f"{head}: {o} may stand in {me}'s way between {x} and {y}"
        ours = "" if shared == cut else f" (of them {_cells(shared)})"
        tail = (
            f", which {o} too must pass or stand on{ours} to reach its targets "
            f"{' and '.join(map(str, sorted(theirs)))}"
            if shared
            else f", where {o} may stand"
        )
        return f"{head}: every route from {x} to {y} passes {_cells(cut)}{tail}"
    kinds = sorted({o.kind for o in found})
    return f"{me} cannot {_objective(compiled)}: its {', '.join(kinds)} rules conflict"


class Routes:
    """Searches on the agent's motion graph of the scenario's map."""

    def __init__(self, scenario: Scenario, compiled: CompiledAgent):
        self.grid = scenario.grid
        self.compiled = compiled
        self.graph = motion_graph(self.grid, compiled.encoding.motion)
        self.omni = motion_graph(self.grid, Motion.OMNI)

    def reached(self, source: int | State, blocked: set[int], omni: bool = False) -> set[int]:
        """Cells the agent can get to from `source` (a cell: in any pose there; the start:
        in its pose) without entering `blocked` cells."""
        g = self.omni if omni else self.graph
        start = self.compiled.start
        if not omni and source == cell_of(start) and isinstance(start, Pose):
            sources = np.zeros(g.size, dtype=bool)
            sources[g.index(start)] = True
        else:
            sources = g.cell == cell_of(source) if isinstance(source, Pose) else g.cell == source
        allowed = ~np.isin(g.cell, list(blocked)) if blocked else None
        level = distances(g.ptr, g.succ, sources, allowed=allowed)
        return {int(c) for c in np.unique(g.cell[level >= 0])}

    def on_every_route(self, x: int, y: int, omni: bool = False) -> list[int]:
        """The cells other than x and y that every route from x to y passes (none when
        there is no route at all)."""
        if y not in self.reached(x, set(), omni):
            return []
        near = self.reached(x, set(), omni)
        return sorted(c for c in near - {x, y} if y not in self.reached(x, {c}, omni))


def _legs(compiled: CompiledAgent) -> list[tuple[int, int]]:
    """The legs the objective asks for, in order: from the start to the first target,
    then from target to target (a patrol's back to its first)."""
    here = cell_of(compiled.start)
    match compiled.objective:
        case Patrol(a=a, b=b):
            first = b if compiled.scout else a
            second = a if compiled.scout else b
            return [(here, first), (first, second), (second, first)]
        case Visit(targets=targets):
            stops = [here, *targets]
            return list(zip(stops, stops[1:], strict=False))
        case Reach(targets=targets):
            return [(here, t) for t in targets]
        case Stay(cell=there):
            return [(here, there)] if there != here else []
    return []


def _their_targets(
    scenario: Scenario, compiled: CompiledAgent, found: Sequence[Origin], other: str
) -> set[int]:
    """The teammate's targets, as the core's assumptions about it say, else its objective."""
    said = {t for o in found if o.kind == "teammate target" and o.other == other for t in o.targets}
    if said:
        return said
    objective = scenario.agent(other).objective
    if isinstance(objective, Wait):
        return {scenario.agent(other).start}
    return set(objective.cells)


def _objective(compiled: CompiledAgent) -> str:
    match compiled.objective:
        case Patrol(a=a, b=b):
            return f"patrol {a} and {b}"
        case Visit(targets=targets):
            return f"visit {_cells(list(targets), ordered=True)}"
        case Reach(targets=targets):
            return f"reach {' or '.join(map(str, targets))}"
        case Stay(cell=there):
            return f"stay at {there}"
    return compiled.objective.kind


def _obstacle(scenario: Scenario, agent: str, cell: int, kind: str) -> str:
    """An obstacle of the core: typed (eq. 3), or a plain cell (eq. 1), which no agent may
    enter: a wall (at run time, an uncertain region sensed not traversable)."""
    try:
        action = scenario.obstacle_type(kind).action
    except KeyError:
        return f"{cell}, a known wall"
    return f"{cell}, a {kind} {agent} cannot {action}"


def _at(cell: int | State) -> str:
    return str(cell_of(cell)) if isinstance(cell, Pose) else str(cell)


def _cells(cells: list[int], ordered: bool = False) -> str:
    """Cells as runs: 11-15, 20, 22."""
    if ordered or not cells:
        return ", ".join(map(str, cells))
    runs: list[list[int]] = []
    for c in cells:
        if runs and c == runs[-1][1] + 1:
            runs[-1][1] = c
        else:
            runs.append([c, c])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in runs)
