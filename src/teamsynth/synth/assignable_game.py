"""The game of an assignable spec (compiler/assignable.py) on explicit states, for an agent
whose only inputs are the coordination layer's: agent states x = (own-game state, wait and
free), each with its successors when the environment lets the agent go and when it holds it.
`synth/assignable_graph.py` solves it; the goal inputs are its statuses (see there)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from teamsynth.compiler.assignable import FREE_STEPS, AssignableAgent
from teamsynth.compiler.graph import GraphGame, graph_game
from teamsynth.graphs import gather
from teamsynth.scenario.model import Patrol, Reach, Stay, Wait
from teamsynth.scenario.motion import HEADINGS, cell_of


@dataclass(frozen=True, eq=False)
class WaitGame:
    """Agent states x = o * len(combos) + c: own-game state o, wait/free combination c."""

    agent: AssignableAgent
    own: GraphGame
    #: (wait, free) per combination; free is None for the omni model
    combos: tuple[tuple[bool, int | None], ...]
    #: successors (CSR) when the environment lets the agent go, and when it holds it
    go: tuple[np.ndarray, np.ndarray]
    hold: tuple[np.ndarray, np.ndarray]
    #: whether the environment may hold the agent in x (the wait rules)
    can_hold: np.ndarray
    waiting: np.ndarray
    #: a held x whose hold leads back to x: staying in the X-fixpoint
    hold_self: np.ndarray
    #: the goal cells (every free cell) and, per x, the index of its cell among them
    goals: np.ndarray
    goal_slice: np.ndarray

    @property
    def size(self) -> int:
        return len(self.waiting)

    @property
    def width(self) -> int:
        return len(self.combos)

    def own_state(self, x: int) -> int:
        return x // self.width

    def index(self, o: int, wait: bool, free: int | None) -> int:
        return o * self.width + self.combos.index((wait, free))


def _own_game(agent: AssignableAgent) -> GraphGame | None:
    """The agent's own game, with the assignable variant's objective rules (settle off: a
    stay or a wait returns to its cell infinitely often, as a reach of it does); None where
    the objective is a visit, whose settled-off rules `graph_game` does not have."""
    compiled = agent.compiled
    match compiled.objective:
        case Patrol() | Reach():
            return graph_game(compiled)
        case Stay(cell=cell):
            return graph_game(dataclasses.replace(compiled, objective=Reach((cell,))))
        case Wait():
            here = cell_of(compiled.start)
            return graph_game(dataclasses.replace(compiled, objective=Reach((here,))))
    return None


def _csr(src: np.ndarray, dst: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    order = np.lexsort((dst, src))
    counts = np.bincount(src, minlength=size)
    return np.concatenate(([0], np.cumsum(counts))), dst[order]


def wait_game(agent: AssignableAgent) -> WaitGame | None:
    """The game on agent states (see the module docstring); None where this module does not
    apply (inputs besides the coordination layer's, or a visit)."""
    compiled = agent.compiled
    enc = compiled.encoding
    if enc.inputs:
        return None
    own = _own_game(agent)
    if own is None:
        return None
    heading = agent.free is not None
    combos: tuple[tuple[bool, int | None], ...] = (
        (*((False, f) for f in range(FREE_STEPS + 1)), (True, 0))
        if heading
        else ((False, None), (True, None))
    )
    width = len(combos)
    after_go = np.array(
        [combos.index((False, None if f is None else min(f + 1, FREE_STEPS))) for _, f in combos]
    )
    after_hold = combos.index((True, 0 if heading else None))
    g = own.motion
    memory = len(own.memory)
    own_cell = g.cell[np.arange(own.size) // memory]
    if heading:
        facing = np.array(
            [
                compiled.grid.neighbour(int(c), HEADINGS[int(h)]) is not None
                for c, h in zip(g.cell, g.heading, strict=True)
            ]
        )[np.arange(own.size) // memory]
        rested = np.array([w or f == FREE_STEPS for w, f in combos])
        can_hold = (facing[:, None] & rested[None, :]).ravel()
    else:
        can_hold = np.ones(own.size * width, dtype=bool)
    src_o = np.repeat(np.arange(own.size), np.diff(own.ptr))
    dst_o = own.succ
    size = own.size * width
    go_src = np.concatenate([src_o * width + c for c in range(width)])
    go_dst = np.concatenate([dst_o * width + after_go[c] for c in range(width)])
    stay = own_cell[src_o] == own_cell[dst_o]
    hold_src = np.concatenate([src_o[stay] * width + c for c in range(width)])
    hold_dst = np.concatenate([dst_o[stay] * width + after_hold for _ in range(width)])
    keep = can_hold[hold_src]
    hold_src, hold_dst = hold_src[keep], hold_dst[keep]
    waiting = np.tile(np.array([w for w, _ in combos]), own.size)
    hold = _csr(hold_src, hold_dst, size)
    goals = np.array(compiled.grid.free_cells, dtype=np.int64)
    slice_of = np.full(compiled.grid.rows * compiled.grid.cols, -1, dtype=np.int64)
    slice_of[goals] = np.arange(len(goals))
    return WaitGame(
        agent=agent,
        own=own,
        combos=combos,
        go=_csr(go_src, go_dst, size),
        hold=hold,
        can_hold=can_hold,
        waiting=waiting,
        hold_self=_holds_to_itself(hold, waiting),
        goals=goals,
        goal_slice=np.repeat(slice_of[own_cell], width),
    )


def _holds_to_itself(hold: tuple[np.ndarray, np.ndarray], waiting: np.ndarray) -> np.ndarray:
    """The held states that a hold may leave where they are."""
    ptr, succ = hold
    src = np.repeat(np.arange(len(ptr) - 1), np.diff(ptr))
    looped = np.zeros(len(ptr) - 1, dtype=bool)
    looped[src[src == succ]] = True
    return looped & waiting


def _any_in(ptr: np.ndarray, succ: np.ndarray, z: np.ndarray) -> np.ndarray:
    hits = np.concatenate(([0], np.cumsum(z[succ])))
    return hits[ptr[1:]] > hits[ptr[:-1]]


def cpre(game: WaitGame, z: np.ndarray) -> np.ndarray:
    """CPre(Z) for a Z the same for every status: whatever the environment does (let go, or
    hold where it may), some move of the agent lands in Z."""
    return _any_in(*game.go, z) & (~game.can_hold | _any_in(*game.hold, z))


def without_memory(game: WaitGame, seeds: np.ndarray) -> tuple[WaitGame, np.ndarray, np.ndarray]:
    """The game with the objective's memory forgotten, and the class of every x, where that
    is exact for ranks towards `seeds`: the agent's moves do not depend on the memory (the
    patrol's scout only records which end it heads for) and neither do the seeds, so states
    that differ only in memory are bisimilar. Else the game itself (each x its own class).
    Also each class's representative x (memory index 0)."""
    memory = len(game.own.memory)
    width = game.width
    identity = np.arange(game.size)
    if memory == 1:
        return game, identity, identity
    x = identity
    o, c = x // width, x % width
    motion = o // memory
    states = motion * width + c
    # the class's representative: memory index 0
    rep = (motion * memory) * width + c
    if not np.array_equal(seeds, seeds[rep]):
        return game, identity, identity
    quotient_size = game.size // memory
    reps = np.arange(quotient_size)
    reps = (reps // width * memory) * width + reps % width

    def quotient_of(csr: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        ptr, succ = csr
        counts = ptr[reps + 1] - ptr[reps]
        # the moves of every memory value must be the representative's
        for mu in range(1, memory):
            other = reps + mu * width
            if not np.array_equal(ptr[other + 1] - ptr[other], counts):
                return ptr[:0], succ[:0]
            if not np.array_equal(
                states[gather(ptr, succ, other)], states[gather(ptr, succ, reps)]
            ):
                return ptr[:0], succ[:0]
        return np.concatenate(([0], np.cumsum(counts))), states[gather(ptr, succ, reps)]

    go, hold = quotient_of(game.go), quotient_of(game.hold)
    if len(go[0]) == 0 or len(hold[0]) == 0:
        return game, identity, identity
    quotient = dataclasses.replace(
        game,
        go=go,
        hold=hold,
        can_hold=game.can_hold[reps],
        waiting=game.waiting[reps],
        # a hold may come back to the class and not to x (the scout set on a patrol's end)
        hold_self=_holds_to_itself(hold, game.waiting[reps]),
        goal_slice=game.goal_slice[reps],
    )
    return quotient, states, reps


#: goals whose rows of a status-dependent Z are searched together (bounds the memory)
_CHUNK = 32


def _any_in_rows(ptr: np.ndarray, succ: np.ndarray, z: np.ndarray) -> np.ndarray:
    """_any_in for each row of z (one row per status) at once."""
    out = np.zeros((len(z), len(ptr) - 1), dtype=bool)
    for first in range(0, len(z), _CHUNK):
        hits = np.cumsum(z[first : first + _CHUNK, succ], axis=1, dtype=np.int32)
        hits = np.concatenate((np.zeros((len(hits), 1), dtype=np.int32), hits), axis=1)
        out[first : first + _CHUNK] = hits[:, ptr[1:]] > hits[:, ptr[:-1]]
    return out


def status_cpre(game: WaitGame, zu: np.ndarray, zp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CPre(Z) for a Z that depends on the status: `zu` (per x, no goal pending) and `zp`
    (per goal slice and x; a hub, the goal the agent stands on, is read as zu). With goal g
    pending the environment only holds or lets go; with none, it also names any goal."""
    rows = np.vstack((zp, zu[None, :]))
    hub = game.goal_slice
    rows[hub, np.arange(game.size)] = zu
    go = _any_in_rows(*game.go, rows)
    hold = _any_in_rows(*game.hold, rows) | ~game.can_hold[None, :]
    both = go & hold
    return both.all(axis=0), both[:-1]
