"""An agent's spec without inputs as an explicit graph game, built straight from the world.

An agent that ignores the others (`others: ignore`, the paper's setting) has no inputs: its
spec is a one-player game, and its states are exactly the valuations of its outputs that the
compiled text can reach, a motion state (a cell, or a Pose) times the objective's memory (the
patrol's `scout`, the visit counter). This module builds that game from the motion model, the
avoided cells and the objective, with the compiler's rules (`compile.py`, whose text says the
same thing line by line; `tests/test_graph.py` holds the two to each other), so that a
resynthesis makes no text, parses nothing and builds no BDD.

Only states whose cell is free are states here: the text's SYS_INIT is a free cell and every
motion line leads to free cells, so the codes of walls (which the BDDs also hold) are never
reached and never on the way to a goal.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from teamsynth.compiler.compile import AgentEncoding, CompiledAgent
from teamsynth.compiler.gr1 import Var
from teamsynth.errors import check
from teamsynth.scenario.model import Objective, Patrol, Stay, Visit, Wait
from teamsynth.scenario.motion import MotionGraph, State, cell_of, motion_graph
from teamsynth.slugs.integers import integer_variable


@dataclass(frozen=True, eq=False)
class GraphGame:
    """States 0…n−1 (motion state i with memory value μ is i·len(memory) + μ's index), their
    valuations, successors as CSR arrays, and the goals per state.

    `codes[s]` is state s's valuation as an integer, the first of `variables` most
    significant: the order of SLUGS's choices (declaration order, FALSE first) is the order
    of the codes. The goals (the SYS_LIVENESS lines, or one TRUE) are state predicates: the
    compiled liveness lines never mention a primed variable.
    """

    variables: tuple[str, ...]
    codes: np.ndarray
    #: successors of s: succ[ptr[s]:ptr[s+1]]
    ptr: np.ndarray
    succ: np.ndarray
    goals: tuple[np.ndarray, ...]
    initial: int
    motion: MotionGraph
    encoding: AgentEncoding
    memory: tuple[int | bool | None, ...]

    @property
    def size(self) -> int:
        return len(self.codes)

    def index(self, motion: State, memory: int | bool | None) -> int:
        return self.motion.index(motion) * len(self.memory) + self.memory.index(memory)

    def state_of(self, values: Mapping[str, int | bool]) -> int:
        """The state holding decoded `values` (as an automaton node's decode gives them)."""
        enc = self.encoding
        memory: int | bool | None = None
        if enc.scout is not None:
            memory = bool(values[enc.scout.name])
        elif enc.visit is not None:
            memory = int(values[enc.visit.name])
        return self.index(enc.state(values), memory)

    def successor(self, s: int, motion: State) -> int | None:
        """The successor of s whose motion state is `motion`, if the game has that move."""
        width = len(self.memory)
        for t in self.succ[self.ptr[s] : self.ptr[s + 1]]:
            if self.motion.state(int(t) // width) == motion:
                return int(t)
        return None


def _bits(var: Var, values: np.ndarray) -> tuple[tuple[str, np.ndarray], ...]:
    """Each bit of `var` with its value for each of `values`, in declaration order."""
    if var.low is None:
        return ((var.name, values.astype(np.int64) & 1),)
    low, high = var.bounds
    names = integer_variable(var.name, "output", low, high).bits
    code = values.astype(np.int64) - low
    return tuple((name, (code >> i) & 1) for i, name in enumerate(names))


def _memory(enc: AgentEncoding, objective: Objective) -> tuple[int | bool | None, ...]:
    if enc.scout is not None:
        return (False, True)
    if enc.visit is not None:
        return tuple(range(len(objective.cells) + 1))
    return (None,)


def _held(objective: Objective, here: int) -> int | None:
    """The cell a Stay or a Wait holds the agent at (a Wait: where it starts); else None."""
    match objective:
        case Stay(cell=cell):
            return cell
        case Wait():
            return here
    return None


def _step(
    objective: Objective, here: int, mu: int, cell: np.ndarray, there: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """For moves from `cell` to `there` with memory index `mu` (start `here`): whether the
    objective allows each, and the memory index after it."""
    allowed = np.ones(len(cell), dtype=bool)
    same = np.full(len(cell), mu, dtype=np.int64)
    held = _held(objective, here)
    match objective:
        case Patrol(a=a, b=b):
            return allowed, np.where(there == a, 1, np.where(there == b, 0, mu))
        case Visit(targets=targets):
            if mu == len(targets):  # all visited: stay at the last
                return there == cell, same
            return allowed, np.where(there == targets[mu], mu + 1, mu)
        case Stay() | Wait() if held == here:
            return there == here, same
        case Stay() | Wait():
            return (cell != held) | (there == held), same
    return allowed, same  # reach: no constraint on the move


def _goals(objective: Objective, cell: np.ndarray, memory: np.ndarray, here: int) -> list:
    """Each J_j per state, in SYS_LIVENESS order (a single TRUE when there is none)."""
    held = _held(objective, here)
    match objective:
        case Patrol():
            return [memory == 1, memory == 0]
        case Visit(targets=targets):
            return [memory == len(targets)]
        case Stay() | Wait():
            return [np.ones(len(cell), dtype=bool) if held == here else cell == held]
    return [np.isin(cell, objective.cells)]  # reach


def graph_game(compiled: CompiledAgent) -> GraphGame:
    """The explicit game of an agent spec without inputs (see the module docstring)."""
    enc, objective = compiled.encoding, compiled.objective
    check(not enc.inputs, "a graph game has no inputs")
    g = motion_graph(compiled.grid, enc.motion)
    memory = _memory(enc, objective)
    width = len(memory)
    here = cell_of(compiled.start)

    # every state's valuation: motion state i, memory index μ at i * width + μ
    motion_of = np.repeat(np.arange(g.size), width)
    memory_of = np.tile(np.arange(width), g.size)
    cell = g.cell[motion_of]
    value = {
        enc.cell.name: cell,
        **({enc.heading.name: g.heading[motion_of]} if enc.heading else {}),
        **({enc.moving.name: g.moving[motion_of]} if enc.moving else {}),
    }
    counter = enc.scout or enc.visit
    if counter is not None:
        value[counter.name] = memory_of  # scout: index 1 is True
    variables: list[str] = []
    codes = np.zeros(len(cell), dtype=np.int64)
    for var in enc.outputs:
        for name, bit in _bits(var, value[var.name]):
            variables.append(name)
            codes = (codes << 1) | bit

    # moves: each motion edge, for each memory value, unless it enters an avoided cell
    src = np.repeat(np.arange(g.size), np.diff(g.ptr))
    dst = g.succ
    keep = ~np.isin(g.cell[dst], np.array(compiled.avoided, dtype=np.int64))
    src, dst = src[keep], dst[keep]
    from_state, to_state = [], []
    for mu in range(width):
        allowed, after = _step(objective, here, mu, g.cell[src], g.cell[dst])
        from_state.append(src[allowed] * width + mu)
        to_state.append(dst[allowed] * width + after[allowed])
    frm, to = np.concatenate(from_state), np.concatenate(to_state)
    order = np.argsort(frm, kind="stable")
    counts = np.bincount(frm, minlength=len(cell))
    start = compiled.scout if enc.scout is not None else memory[0]
    return GraphGame(
        variables=tuple(variables),
        codes=codes,
        ptr=np.concatenate(([0], np.cumsum(counts))),
        succ=to[order],
        goals=tuple(_goals(objective, cell, memory_of, here)),
        initial=g.index(compiled.start) * width + memory.index(start),
        motion=g,
        encoding=enc,
        memory=memory,
    )
