"""An assignable spec (compiler/assignable.py) solved explicitly, where that is exact.

The spec of an agent whose only inputs are the coordination layer's (`others: ignore`: wait,
assigned, goal and, for the heading model, free) is a game whose environment does little:
each step it holds the agent (wait) or not, and names a goal when none is pending. This module
solves that game on explicit states with the fixpoint's own formula, and gives the same
winning set and the same strategy layers as the BDDs (tests/test_assignable_graph.py holds the
two to each other), in a fraction of the time: the goal guarantee's fixpoint relates every pose
to every goal cell, which the BDDs find hard and arrays do not.

The states. An agent state x is a state of the agent's own game (`compiler.graph`: a motion
state and the objective's memory) with the wait and free inputs (heading: wait false and free
0…4, or wait true and free 0; omni: wait alone). The environment's goal inputs add a status:
U (no goal pending: unassigned, or assigned a goal the agent stands on) or P_g (goal g
pending, the agent elsewhere). Two U states with the same x are bisimilar (the goal's value
then constrains nothing), so a state is (status, x).

The ranks. For each guarantee J_j, at the final Z = W, the fixpoint's layers are the X-fixpoints
X_k = νX. CPre((J_j ∧ Z') ∨ Y_k' ∨ (wait ∧ X')), Y_k = ⋃_{i<k} X_i (the single assumption is
`!wait`). Let r(s) be the least k with s ∈ X_k. Then r(s) = 0 where J_j ∧ CPre(Z) holds, and
otherwise r(s) = max over the environment's moves of the least r of the system's answers, plus
one where wait is false (a held state may stay in X_k; a hold that leads back to the state
itself is that stay). The ranks are found backwards, a layer at a time, as an attractor with
counters; the strategy's move from s is the least output among the legal successors of least
rank (layer 0: when J_j holds, any successor in Z), the rule of `strategy.py`.

Where it is exact. When Z is the same for every status (a state's winning does not depend on
which goal is pending, because every goal can be reached from every winning state), the own
guarantees' ranks do not depend on the status either and are solved on x alone; the goal
guarantee's ranks are solved on (status, x) for every goal at once. `solve_assignable` checks
that condition at every step of the outer loop and answers None where it fails (a goal that
some winning state cannot reach, e.g. an avoided cell), or where the spec has other inputs,
or the objective is a visit: the caller then runs the fixpoints.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.compiler.assignable import FREE_STEPS, AssignableAgent
from teamsynth.compiler.graph import GraphGame, graph_game
from teamsynth.errors import SynthesisTimeout, check
from teamsynth.graphs import gather, reverse
from teamsynth.scenario.model import Patrol, Reach, Stay, Wait
from teamsynth.scenario.motion import HEADINGS, State, cell_of
from teamsynth.slugs.integers import integer_variable
from teamsynth.synth.result import Sizes, SynthOptions, SynthResult, Timings, Verdict

#: a rank no state has: not in any layer
INF = np.iinfo(np.int32).max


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


#: a layer of nodes: their statuses (goal slices, U last) and agent states
Nodes = tuple[np.ndarray, np.ndarray]


class _Ranks:
    """The attractor behind the ranks: the environment's nodes (status, x) wait for each of
    their choices to be answered, the system's nodes (status, x, let go or hold) for their
    first successor; processed in increasing rank, so the first answer is the least. Nodes
    travel as (status, x) pairs of int32 arrays, node ids status * n + x only index."""

    #: bytes per node: rank, stamp (int32), two done flags, a counter (int16)
    NODE_BYTES = 12

    def __init__(self, game: WaitGame, seeds: np.ndarray, product: bool, deadline: Budget):
        self.game, self.deadline = game, deadline
        n = game.size
        self.n = n
        self.slices = len(game.goals) + 1 if product else 1
        headroom = budget.headroom_bytes()
        if headroom is not None and self.slices * n * self.NODE_BYTES > headroom:
            # refused before allocating, as CUDD refuses at its ceiling
            raise budget.memory_exceeded(deadline)
        self.u = self.slices - 1
        self.product = product
        self.reversed = tuple(
            (ptr.astype(np.int32), pred.astype(np.int32))
            for ptr, pred in (reverse(*game.go), reverse(*game.hold))
        )
        self.goal_slice = game.goal_slice.astype(np.int32)
        choices = 1 + game.can_hold.astype(np.int32)
        self.rank = np.full(self.slices * n, INF, dtype=np.int32)
        self.done = (np.zeros(self.slices * n, bool), np.zeros(self.slices * n, bool))
        self.stamp = np.empty(self.slices * n, dtype=np.int32)
        # P_g(x) answers its own choices; U(x) one per choice and status, and with a hold
        # that comes back to x (status U, or the goal it stands on) it stays in X
        self.count = np.tile((choices - game.hold_self).astype(np.int16), self.slices)
        own_loops = 2 if product else 1
        self.u_count = self.slices * choices - own_loops * game.hold_self.astype(np.int32)
        self.start = np.flatnonzero(seeds).astype(np.int32)

    def _ranked(self, s: np.ndarray, x: np.ndarray, k: int) -> tuple[Nodes, Nodes]:
        """Ranks for the nodes (s, x) whose every choice is answered now, at layer k: k
        where the agent is held (it may stay), else k + 1; U nodes with their aliases."""
        held = self.game.waiting[x]
        r = np.where(held, k, k + 1).astype(np.int32)
        self.rank[s * self.n + x] = r
        if self.product and s.size and s[0] == self.u:  # U nodes: the hubs are U too
            alias = self.goal_slice[x]
            self.rank[alias * self.n + x] = r
            s, x, held = np.concatenate((s, alias)), np.concatenate((x, x)), np.tile(held, 2)
        return (s[held], x[held]), (s[~held], x[~held])

    def _propagate(self, nodes: Nodes, k: int) -> tuple[list[Nodes], list[Nodes]]:
        game, n, u = self.game, self.n, self.u
        now: list[Nodes] = []
        later: list[Nodes] = []
        slc, t = nodes
        for kind in (0, 1):
            ptr, pred = self.reversed[kind]
            counts = ptr[t + 1] - ptr[t]
            x = gather(ptr, pred, t)
            s = np.repeat(slc, counts)
            ids = s * n + x
            done = self.done[kind]
            fresh = ~done[ids]
            ids, s, x = ids[fresh], s[fresh], x[fresh]
            if ids.size == 0:
                continue
            # each system node once (np.unique sorts or hashes: 4/5 of the time here)
            order = np.arange(len(ids), dtype=np.int32)
            self.stamp[ids] = order
            first = self.stamp[ids] == order
            ids, s, x = ids[first], s[first], x[first]
            done[ids] = True
            looped = game.hold_self[x] if kind == 1 else np.zeros(len(x), dtype=bool)
            if self.product:
                mine = (s != u) & (self.goal_slice[x] != s) & ~looped
                p, ps, px = ids[mine], s[mine], x[mine]
                self.count[p] -= 1
                answered = (self.count[p] == 0) & (self.rank[p] == INF)
                a, b = self._ranked(ps[answered], px[answered], k)
                now.append(a)
                later.append(b)
                looped = looped & ((s == u) | (self.goal_slice[x] == s))
            ux = x[~looped]
            ux = ux[self.rank[u * n + ux] == INF]
            if ux.size:
                hits = np.bincount(ux, minlength=n).astype(np.int32)
                self.u_count -= hits
                ux = np.flatnonzero((hits > 0) & (self.u_count == 0)).astype(np.int32)
                a, b = self._ranked(np.full(len(ux), u, dtype=np.int32), ux, k)
                now.append(a)
                later.append(b)
        return now, later

    def solve(self) -> np.ndarray:
        n, u = self.n, self.u
        start = self.start
        s = np.full(len(start), u, dtype=np.int32)
        self.rank[u * n + start] = 0
        layer = (s, start)
        if self.product:
            alias = self.goal_slice[start]
            self.rank[alias * n + start] = 0
            layer = (np.concatenate((s, alias)), np.concatenate((start, start)))
        k = 0
        while layer[0].size:
            self.deadline.check()
            later: list[Nodes] = []
            while layer[0].size:
                now, nxt = self._propagate(layer, k)
                later += nxt
                layer = _joined(now)
            layer = _joined(later)
            k += 1
        return self.rank


def _joined(parts: list[Nodes]) -> Nodes:
    if not parts:
        empty = np.zeros(0, dtype=np.int32)
        return empty, empty
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def ranks(game: WaitGame, seeds: np.ndarray, product: bool, deadline: Budget) -> np.ndarray:
    """Each state's rank (INF: none) towards `seeds` (U states of rank 0): over x alone, or
    with `product` over every status, slice g (g < len(goals): P_g) then U, n states each."""
    return _Ranks(game, seeds, product, deadline).solve()


@dataclass(frozen=True, eq=False)
class AssignableStrategy:
    """The solved game: the winning agent states (the same under every status) and, per
    guarantee in SYS_LIVENESS order, the ranks (the own guarantees' over x, the goal's over
    every status)."""

    game: WaitGame
    winning: np.ndarray
    ranks: tuple[np.ndarray, ...]
    outer_iterations: int
    #: per x, its state in the goal guarantee's ranks (x itself, or x without its memory)
    goal_states: np.ndarray

    @property
    def initial(self) -> int:
        """The initial agent state: the own game's, not held, free steps full."""
        free = FREE_STEPS if self.game.agent.free is not None else None
        return self.game.index(self.game.own.initial, False, free)

    def values(self, step: Step) -> dict[str, int | bool]:
        """Every spec variable's value in `step`'s state."""
        game, agent = self.game, self.game.agent
        enc = agent.compiled.encoding
        o = game.own_state(step.x)
        width = len(game.own.memory)
        values: dict[str, int | bool] = dict(enc.values(game.own.motion.state(o // width)))
        memory = game.own.memory[o % width]
        if enc.scout is not None:
            values[enc.scout.name] = bool(memory)
        wait, free = game.combos[step.x % game.width]
        values[agent.wait.name] = wait
        values[agent.assigned.name] = step.assigned
        values[agent.goal.name] = step.goal
        if agent.free is not None and free is not None:
            values[agent.free.name] = free
        return values

    def successors(self, step: Step, inputs: Mapping[str, int | bool]) -> np.ndarray | None:
        """The agent states the spec lets the agent move to from `step` under the next
        `inputs`; None if the inputs break the environment assumptions."""
        game, agent = self.game, self.game.agent
        wait = bool(inputs[agent.wait.name])
        assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
        if step.pending(game) and (not assigned or goal != step.goal):
            return None  # kept until reached
        if (not assigned and goal != step.goal) or goal not in self._goal_cells:
            return None
        if wait and not game.can_hold[step.x]:
            return None
        ptr, succ = game.hold if wait else game.go
        targets = succ[ptr[step.x] : ptr[step.x + 1]]
        if agent.free is not None and len(targets):
            expected = game.combos[int(targets[0]) % game.width][1]
            if int(inputs[agent.free.name]) != expected:
                return None
        return targets

    @cached_property
    def _goal_cells(self) -> frozenset[int]:
        return frozenset(int(c) for c in self.game.goals)

    def rank_of(self, j: int, x: int, assigned: bool, goal: int) -> int:
        """Guarantee j's rank of the state (x, assigned, goal)."""
        r = self.ranks[j]
        if j < len(self.game.own.goals):
            return int(r[x])
        n = len(r) // (len(self.game.goals) + 1)
        q = int(self.goal_states[x])
        cell = int(self.game.own.motion.cell[self.game.own_state(x) // len(self.game.own.memory)])
        if not assigned or cell == goal:
            return int(r[len(self.game.goals) * n + q])
        return int(r[int(self._slice[goal]) * n + q])

    @cached_property
    def _slice(self) -> dict[int, int]:
        return {int(c): i for i, c in enumerate(self.game.goals)}

    def holds(self, j: int, step: Step) -> bool:
        """Whether guarantee j holds in `step`'s state."""
        if j < len(self.game.own.goals):
            return bool(self.game.own.goals[j][self.game.own_state(step.x)])
        return not step.pending(self.game)

    def move(self, step: Step, inputs: Mapping[str, int | bool]) -> Step | None:
        """The strategy's move (`strategy.py`'s rule on these ranks), the rank advanced past
        every guarantee the state meets; None where it has none."""
        targets = self.successors(step, inputs)
        if targets is None or len(targets) == 0:
            return None
        agent = self.game.agent
        assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
        r = np.array([self.rank_of(step.rank, int(t), assigned, goal) for t in targets])
        codes = self.game.own.codes[targets // self.game.width]
        held = bool(self.game.waiting[step.x])
        allowed = np.zeros(len(targets), dtype=bool)
        if self.holds(step.rank, step):  # layer 0: any successor in W (or in X_0 when held)
            allowed = self.winning[targets] | (held & (r == 0))
        if not allowed.any():
            least = r.min()
            if least == INF:
                return None
            allowed = r == least
        chosen = int(targets[allowed][np.argmin(codes[allowed])])
        rank = step.rank
        for _ in range(len(self.ranks)):
            if not self.holds(rank, step):
                break
            rank = (rank + 1) % len(self.ranks)
        return Step(chosen, assigned, goal, rank)

    def landing(self, step: Step, inputs: Mapping[str, int | bool], motion: State) -> Step | None:
        """`step` moved to the motion state `motion` by a move the strategy did not choose, if
        the spec allows that move and it lands in W (the rank kept); else None."""
        targets = self.successors(step, inputs)
        if targets is None:
            return None
        own = self.game.own
        width = len(own.memory)
        for t in targets:
            if own.motion.state(int(t) // self.game.width // width) == motion and self.winning[t]:
                agent = self.game.agent
                assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
                return Step(int(t), assigned, goal, step.rank)
        return None


@dataclass(frozen=True)
class Step:
    """Where a run stands in the solved game: agent state, the goal inputs, the rank."""

    x: int
    assigned: bool
    goal: int
    rank: int = 0

    def pending(self, game: WaitGame) -> bool:
        """Whether a goal is pending (assigned, and the agent not on it)."""
        cell = int(game.own.motion.cell[game.own_state(self.x) // len(game.own.memory)])
        return self.assigned and cell != self.goal


def winning(game: WaitGame, deadline: Budget) -> AssignableStrategy | None:
    """νZ. ⋀_j μY. νX. CPre((J_j ∧ Z') ∨ Y' ∨ (wait ∧ X')) on explicit states, Z kept the
    same for every status; None once it cannot be (see the module docstring)."""
    width, n = game.width, game.size
    own_goals = [np.repeat(goal, width) for goal in game.own.goals]
    guarantees = len(own_goals) + 1
    solved: list[tuple[np.ndarray, np.ndarray] | None] = [None] * guarantees
    z = np.ones(n, dtype=bool)
    z_old = None
    rounds = 0
    goal_states = np.arange(n)
    while z_old is None or not np.array_equal(z, z_old):
        z_old = z
        for j in range(guarantees):
            last = solved[j]
            if last is not None and np.array_equal(last[0], z):
                continue  # solved at this Z already
            if j < len(own_goals):
                r = ranks(game, own_goals[j] & cpre(game, z), False, deadline)
                solved[j] = (z, r)
                z = z & (r < INF)
                continue
            seeds = cpre(game, z)
            on, states, reps = _without_memory(game, seeds)
            r = ranks(on, seeds[reps], True, deadline)
            m = on.size
            u = r[-m:] < INF
            pending = r[:-m].reshape(-1, m) < INF
            mine = np.unique(states[z])
            if not np.all(pending[:, mine] == u[mine]):
                return None  # winning would depend on the goal pending
            goal_states = states
            solved[j] = (z, r)
            z = z & u[states]
        rounds += 1
    ranks_at_w = []
    for entry in solved:
        check(entry is not None and np.array_equal(entry[0], z), "every guarantee solved at W")
        ranks_at_w.append(entry[1] if entry is not None else z)
    return AssignableStrategy(game, z, tuple(ranks_at_w), rounds, goal_states)


def _without_memory(game: WaitGame, seeds: np.ndarray) -> tuple[WaitGame, np.ndarray, np.ndarray]:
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


def variable_count(agent: AssignableAgent) -> int:
    """The spec's number of bits (what a synthesis event reports), without writing its text."""
    enc = agent.compiled.encoding
    total = 0
    for var in (
        *enc.outputs,
        agent.wait,
        agent.assigned,
        agent.goal,
        *([agent.free] if agent.free else []),
    ):
        if var.low is None:
            total += 1
        else:
            low, high = var.bounds
            total += len(integer_variable(var.name, "input", low, high).bits)
    return total


def solve_assignable(agent: AssignableAgent, options: SynthOptions) -> SynthResult | None:
    """The builtin engine's verdict and strategy for an assignable spec by explicit search,
    or None where that is not exact (the caller then runs the fixpoints on the spec)."""
    start = time.monotonic()
    limits = budget.current().within(options.timeout, options.progress)
    sizes = Sizes(variables=variable_count(agent))
    try:
        with limits.active():
            with limits.running("solving (assignable graph search)"):
                game = wait_game(agent)
                if game is None:
                    return None
                solved = winning(game, limits)
    except SynthesisTimeout as e:
        return SynthResult(
            Verdict.TIMEOUT, "builtin", options.semantics, sizes,
            Timings(time.monotonic() - start), message=e.message,
        )  # fmt: skip
    if solved is None:
        return None
    log = f"{solved.outer_iterations} outer iterations (assignable graph)"
    elapsed = Timings(time.monotonic() - start)
    if not solved.winning[solved.initial]:
        return SynthResult(
            Verdict.UNREALIZABLE, "builtin", options.semantics, sizes, elapsed, log=log
        )
    return SynthResult(
        Verdict.REALIZABLE, "builtin", options.semantics, sizes, elapsed, symbolic=solved, log=log
    )
