"""The ranks of an assignable game's states towards a guarantee: the fixpoint's layers,
found backwards a layer at a time (see `synth/assignable_graph.py` for what they mean)."""

from __future__ import annotations

import numpy as np

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.graphs import gather, reverse
from teamsynth.synth.assignable_game import WaitGame

#: a rank no state has: not in any layer
INF = np.iinfo(np.int32).max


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
        # a kind of move with at most one successor per state needs no record of answers
        self.single = tuple(bool(np.all(np.diff(ptr) <= 1)) for ptr, _ in (game.go, game.hold))
        self.done = tuple(np.zeros(0 if one else self.slices * n, bool) for one in self.single)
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
            if ids.size == 0:
                continue
            if self.single[kind]:
                # one successor per system node: answered once, when that one is ranked
                pass
            else:
                done = self.done[kind]
                fresh = ~done[ids]
                ids, s, x = ids[fresh], s[fresh], x[fresh]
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
                answered = self.count[p] == 0  # a P node is ranked only here, once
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
