"""A BDD over current and next variables, read for many current states at once with numpy.

Extraction asks, for every state s of a batch, which next states t satisfy a strategy
relation R(s, t). Asking CUDD one state at a time (a cofactor, then its paths) costs tens
of microseconds of Python per state; here the BDD is copied once into arrays and the paths
of all states of a batch are followed level by level, as numpy operations on columns.

States and next states are integer codes over the spec's variables in declaration order,
the first variable most significant (see `choice.sorted_codes`), so an unprimed variable
and its primed copy sit at the same bit of a code.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from teamsynth.synth import cudd

#: an edge is 2 * node + complemented; node 0 is CUDD's constant ONE
TRUE, FALSE = 0, 1
#: levels read between two merges of paths that have the same future (see `_expand`)
BAND = 6
#: a band ends early once its paths outnumber those it started with this many times over
GROWTH = 2


@dataclass(frozen=True)
class Levels:
    """Where each BDD level's variable sits in a code, and whether it is primed.

    Levels of variables that are neither (none in a SymbolicSpec's manager) count as
    current-state levels no node of ours sits at.
    """

    width: int  # variables in a code
    count: int  # levels
    shift: np.ndarray  # per level: the variable's bit in a code
    primed: np.ndarray  # per level: True for a next-state variable
    #: gaps[a + 1, b]: the bits of the next-state variables at levels strictly between a
    #: and b (a = -1: above the first level; b = count: the constants' level), which a path
    #: from a node at level a to one at level b leaves free
    gaps: np.ndarray

    @classmethod
    def of(cls, mgr: cudd.BDD, pre: tuple[str, ...]) -> Levels:
        width = len(pre)
        count = len(mgr.vars)
        shift = np.zeros(count, dtype=np.int64)
        primed = np.zeros(count, dtype=bool)
        for i, name in enumerate(pre):
            bit = width - 1 - i
            for level, is_primed in (
                (mgr.level_of_var(name), False),
                (mgr.level_of_var(name + "'"), True),
            ):
                shift[level], primed[level] = bit, is_primed
        gaps = np.zeros((count + 1, count + 1), dtype=np.int64)
        for a in range(-1, count):
            for b in range(a + 2, count + 1):
                below = 1 << int(shift[b - 1]) if primed[b - 1] else 0
                gaps[a + 1, b] = gaps[a + 1, b - 1] | below
        return cls(width, count, shift, primed, gaps)


@dataclass(frozen=True)
class BddArrays:
    """A BDD's nodes as columns: level, else-edge and then-edge per node, and the root edge.

    `reads[n]` has the bits of the current-state variables that node n or a node below it
    tests: two paths at node n whose states agree on those bits have the same futures.
    """

    level: np.ndarray
    low: np.ndarray
    high: np.ndarray
    reads: np.ndarray
    root: int

    @classmethod
    def of(cls, u: cudd.Function, levels: Levels) -> BddArrays:
        index: dict[int, int] = {}
        level, low, high = [levels.count], [0], [0]  # node 0: the constant, below every level

        def edge(f: cudd.Function) -> int:
            """The edge to f, numbering f's node (not yet its children) if it is new."""
            regular = ~f if f.negated else f
            key = int(regular)
            if key not in index:
                if regular.var is None:
                    index[key] = 0
                else:
                    index[key] = len(level)
                    level.append(regular.level)
                    low.append(-1)
                    high.append(-1)
                    todo.append(regular)
            return 2 * index[key] + int(f.negated)

        todo: list[cudd.Function] = []
        root = edge(u)
        while todo:
            f = todo.pop()
            n = index[int(f)]
            low[n], high[n] = edge(f.low), edge(f.high)
        level_a, low_a, high_a = np.array(level), np.array(low), np.array(high)
        reads = np.zeros(len(level), dtype=np.int64)
        for at in reversed(range(levels.count)):
            at_level = np.flatnonzero(level_a == at)
            own = 0 if levels.primed[at] else 1 << int(levels.shift[at])
            reads[at_level] = own | reads[low_a[at_level] >> 1] | reads[high_a[at_level] >> 1]
        return cls(level_a, low_a, high_a, reads, root)


def successors(f: BddArrays, levels: Levels, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every (i, t) with f(states[i], t), as two columns ordered by i, then by t."""
    owner, value, free = _expand(f, levels, 0, np.full(len(states), f.root), states)
    free |= levels.gaps[0, f.level[f.root >> 1]]
    owner, target = _with_free_bits(owner, value, free)
    width = levels.width
    if len(states) << width < 2**62:
        key = np.sort((owner << width) | target)
        return key >> width, key & ((1 << width) - 1)
    order = np.lexsort((target, owner))
    return owner[order], target[order]


def holds(f: BddArrays, levels: Levels, states: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """f(states[i], targets[i]) for every i: each pair's one path, followed to a constant."""
    edge = np.full(len(states), f.root)
    for level in range(levels.count):
        node = edge >> 1
        here = np.flatnonzero(f.level[node] == level)
        if len(here) == 0:
            continue
        codes = targets if levels.primed[level] else states
        bit = (codes[here] >> levels.shift[level]) & 1
        n = node[here]
        edge[here] = np.where(bit == 1, f.high[n], f.low[n]) ^ (edge[here] & 1)
    return edge == TRUE


def _expand(
    f: BddArrays, levels: Levels, start: int, edges: np.ndarray, states: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each i, the next-state bits at levels >= start on the paths from edges[i] that
    agree with states[i]: (i, bits, free bits) rows, ordered by i.

    After a band of levels, paths that stand at the same node with the same unread bits of
    their state have the same continuations: those are computed once, for one
    representative, and joined back. This is what makes a batch cost less than its states
    one by one.
    """
    owner, edge, value, free, stop = _follow(
        f, levels, start, min(start + BAND, levels.count), edges, states
    )
    # rows by owner (they come as a few sorted runs, which a stable sort merges fast), so
    # that the joined rows come out by owner as well
    by_owner = np.argsort(owner, kind="stable")
    owner, edge, value, free = owner[by_owner], edge[by_owner], value[by_owner], free[by_owner]
    if stop == levels.count:
        return owner, value, free
    width = levels.width
    unread = states[owner] & f.reads[edge >> 1]
    # one representative per (edge, unread bits)
    if int(edge.max(initial=0)) << width < 2**62:
        order = np.argsort((edge << width) | unread)
    else:
        order = np.lexsort((unread, edge))
    edge_s, unread_s = edge[order], unread[order]
    first = np.ones(len(order), dtype=bool)
    first[1:] = (edge_s[1:] != edge_s[:-1]) | (unread_s[1:] != unread_s[:-1])
    group = np.empty(len(order), dtype=np.int64)
    group[order] = np.cumsum(first) - 1
    sub_owner, sub_value, sub_free = _expand(f, levels, stop, edge_s[first], unread_s[first])
    # join: every path gets every continuation of its group (the continuations come
    # ordered by group)
    count = np.bincount(sub_owner, minlength=int(first.sum()))
    begin = np.cumsum(count) - count
    repeat = count[group]
    total = int(repeat.sum())
    # the k-th copy of a path takes its group's k-th continuation: one repeat of (where
    # the group's continuations begin, less where the path's copies begin), plus k
    pick = np.repeat(begin[group] - (np.cumsum(repeat) - repeat), repeat) + np.arange(total)
    return (
        np.repeat(owner, repeat),
        np.repeat(value, repeat) | sub_value[pick],
        np.repeat(free, repeat) | sub_free[pick],
    )


#: paths as columns: (owner, edge reached, next-state bits set, next-state bits left free)
_Rows = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _follow(
    f: BddArrays, levels: Levels, start: int, stop: int, edges: np.ndarray, states: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The paths from edges[i] through levels start..stop-1: (i, edge reached, next-state
    bits set, next-state bits left free) rows, in no particular order, and the level they
    stopped before: `stop`, or sooner once the paths have grown GROWTH times in number
    (then merging them pays before they multiply further).

    A next-state variable that a path skips is free: recorded from the levels of the two
    nodes around the gap, and expanded only at the end (most paths die further down).
    """
    owner = np.flatnonzero(edges != FALSE)
    zeros = np.zeros(len(owner), dtype=np.int64)
    rows: _Rows = (owner, edges[owner], zeros, zeros)
    entering = max(len(owner), 1)
    for level in range(start, stop):
        here = f.level[rows[1] >> 1] == level
        if here.all():
            # usually every path stands at this level: whole columns, no index arrays
            rows = _step(f, levels, level, states, rows)
        elif here.any():
            others = [column[~here] for column in rows]
            moved = _step(f, levels, level, states, _rows(column[here] for column in rows))
            rows = _rows(np.concatenate(pair) for pair in zip(others, moved, strict=True))
        if len(rows[0]) > GROWTH * entering:
            return (*rows, level + 1)
    return (*rows, stop)


def _rows(columns: Iterable[np.ndarray]) -> _Rows:
    owner, edge, value, free = columns
    return owner, edge, value, free


def _step(f: BddArrays, levels: Levels, level: int, states: np.ndarray, rows: _Rows) -> _Rows:
    """Rows (owner, edge, value, free) whose node is at `level`, one level down; paths
    that reach FALSE are dropped."""
    owner, edge, value, free = rows
    n, neg = edge >> 1, edge & 1
    gaps = levels.gaps[level + 1]
    if not levels.primed[level]:
        # a current-state variable: the state's bit picks the branch
        bit = (states[owner] >> levels.shift[level]) & 1
        child = np.where(bit == 1, f.high[n], f.low[n]) ^ neg
        live = np.flatnonzero(child != FALSE)
        child = child[live]
        return owner[live], child, value[live], free[live] | gaps[f.level[child >> 1]]
    # a next-state variable: both values, each down its branch
    low, high = f.low[n] ^ neg, f.high[n] ^ neg
    low_live, high_live = np.flatnonzero(low != FALSE), np.flatnonzero(high != FALSE)
    child = np.concatenate((low[low_live], high[high_live]))
    set_bit = 1 << int(levels.shift[level])
    return (
        np.concatenate((owner[low_live], owner[high_live])),
        child,
        np.concatenate((value[low_live], value[high_live] | set_bit)),
        np.concatenate((free[low_live], free[high_live])) | gaps[f.level[child >> 1]],
    )


def _with_free_bits(
    owner: np.ndarray, value: np.ndarray, free: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Every row once per valuation of its free bits (in no particular order)."""
    fixed = free == 0
    if fixed.all():
        return owner, value
    done_owner, done_value = [owner[fixed]], [value[fixed]]
    owner, value, free = owner[~fixed], value[~fixed], free[~fixed]
    bits = int(np.bitwise_or.reduce(free))
    while bits:
        bit = bits & -bits
        bits ^= bit
        has = (free & bit) != 0
        owner = np.concatenate((owner, owner[has]))
        value = np.concatenate((value, value[has] | bit))
        free = np.concatenate((free, free[has]))
    return np.concatenate(done_owner + [owner]), np.concatenate(done_value + [value])
