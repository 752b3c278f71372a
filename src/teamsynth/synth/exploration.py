"""Breadth-first exploration of a strategy's nodes, a batch of nodes at a time (numpy).

The rules are strategy.py's (SLUGS's); this module only changes how much is done at once.
Nodes are numbered in discovery order and expanded first-in first-out, so the nodes waiting
to be expanded are always a contiguous range of ids: a batch is such a range, its successor
lists are computed together (see `successors`), and the new nodes among them are numbered
in order of first appearance in the concatenated lists, exactly as one-at-a-time
expansion would number them.

A node is kept as one integer key, state code * goals + rank; transitions are kept as
int32 ids in a spooled temporary file, so that an automaton of 200 million transitions
does not have to sit in memory.
"""

from __future__ import annotations

import tempfile
import threading
import weakref
from collections.abc import Callable, Iterator, Sequence

import numpy as np

from teamsynth.errors import check
from teamsynth.slugs.automaton import AutomatonNode, NodeSequence
from teamsynth.synth.choice import decode
from teamsynth.synth.successors import TRUE, BddArrays, Levels, holds, successors

#: states expanded together; bounds the memory of one batch (about 40 rows per transition)
BATCH = 1 << 14
#: transitions kept in memory before the store moves to a temporary file
_SPOOL_BYTES = 64 << 20


def fits(width: int, goals: int) -> bool:
    """Whether node keys (and a batch's (owner, state) pairs) fit in int64."""
    return (width + max(goals - 1, 1).bit_length() + 16) < 62


def explore(
    levels: Levels,
    width: int,
    moves: Sequence[BddArrays],
    goals: Sequence[BddArrays],
    initial: np.ndarray,
    timeout_check: Callable[[], None] | None = None,
) -> StrategyNodes:
    """The nodes reachable from `initial` (state codes, ordered) at rank 0."""
    r = len(goals)
    index = _Index()
    index.add(initial * r)
    store = _TransStore()
    done = 0
    while done < len(index):
        if timeout_check is not None:
            timeout_check()
        keys = index.keys[done : min(len(index), done + BATCH)]
        states, ranks = keys // r, keys % r
        owner, target = _successor_lists(levels, moves, states, ranks)
        next_rank = _advanced_ranks(levels, goals, states[owner], ranks[owner], target)
        store.append(index.ids_of(target * r + next_rank), np.bincount(owner, minlength=len(keys)))
        done += len(keys)
    return StrategyNodes(width, r, index.keys[: len(index)].copy(), store)


def _successor_lists(
    levels: Levels, moves: Sequence[BddArrays], states: np.ndarray, ranks: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(node, next state) rows, ordered by node then next state: each rank's own moves."""
    if len(moves) == 1:
        return successors(moves[0], levels, states)
    parts = []
    for rank, f in enumerate(moves):
        mine = np.flatnonzero(ranks == rank)
        if len(mine):
            owner, target = successors(f, levels, states[mine])
            parts.append((mine[owner], target))
    owner = np.concatenate([p[0] for p in parts])
    target = np.concatenate([p[1] for p in parts])
    order = np.lexsort((target, owner))
    return owner[order], target[order]


def _advanced_ranks(
    levels: Levels,
    goals: Sequence[BddArrays],
    states: np.ndarray,
    ranks: np.ndarray,
    targets: np.ndarray,
) -> np.ndarray:
    """Each move's rank after it: advanced past every guarantee the move satisfies, in
    turn from the current one, stopping when it comes back round to where it started."""
    r = len(goals)
    rank = ranks.copy()
    if r == 1:
        return rank
    pending = np.ones(len(rank), dtype=bool)
    for _ in range(r):
        for g, goal in enumerate(goals):
            at = np.flatnonzero(pending & (rank == g))
            if len(at) == 0:
                continue
            met = (
                np.ones(len(at), dtype=bool)
                if goal.root == TRUE
                else holds(goal, levels, states[at], targets[at])
            )
            advanced = at[met]
            rank[advanced] = (g + 1) % r
            pending[at[~met]] = False
            pending[advanced] = rank[advanced] != ranks[advanced]
    return rank


class _Index:
    """Node keys in id order, and the same keys sorted with their ids, for look-ups.

    The sorted keys are two runs: a large one, and a small one that takes each batch's new
    keys and is merged into the large one only when it has grown to a quarter of its size
    (merging every batch copied the whole index each time: quadratic in the nodes).
    """

    def __init__(self) -> None:
        self.keys = np.zeros(1024, dtype=np.int64)
        self._count = 0
        empty = np.zeros(0, dtype=np.int64)
        self._runs = [(empty, empty), (empty, empty)]  # (sorted keys, their ids): large, small

    def __len__(self) -> int:
        return self._count

    def add(self, new: np.ndarray) -> None:
        """Number `new` (distinct keys, none known yet) in their order."""
        end = self._count + len(new)
        if end > len(self.keys):
            self.keys = np.resize(self.keys, max(end, 2 * len(self.keys)))
        self.keys[self._count : end] = new
        order = np.argsort(new)
        small = _merged(self._runs[1], (new[order], np.arange(self._count, end)[order]))
        large = self._runs[0]
        if 4 * len(small[0]) > len(large[0]):
            empty = small[0][:0]
            self._runs = [_merged(large, small), (empty, empty)]
        else:
            self._runs = [large, small]
        self._count = end

    def ids_of(self, keys: np.ndarray) -> np.ndarray:
        """The id of every key, numbering the unknown ones in order of first appearance."""
        unique, first, inverse = _first_appearances(keys)
        ids = np.full(len(unique), -1, dtype=np.int64)
        for sorted_keys, sorted_ids in self._runs:
            at = np.searchsorted(sorted_keys, unique)
            found = at < len(sorted_keys)
            found[found] = sorted_keys[at[found]] == unique[found]
            ids[found] = sorted_ids[at[found]]
        new = np.flatnonzero(ids < 0)
        new = new[np.argsort(first[new])]
        ids[new] = np.arange(self._count, self._count + len(new))
        self.add(unique[new])
        return ids[inverse]


def _merged(
    a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Two runs of (sorted distinct keys, ids) as one."""
    at = np.searchsorted(a[0], b[0])
    return np.insert(a[0], at, b[0]), np.insert(a[1], at, b[1])


def _first_appearances(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """np.unique(keys, return_index=True, return_inverse=True), by one sort of (key,
    position) packed in an int64 where they fit (np.unique's stable argsort is ~10x slower)."""
    spare = 63 - int(keys.max(initial=0)).bit_length()
    if len(keys) == 0 or len(keys).bit_length() > spare:
        return np.unique(keys, return_index=True, return_inverse=True)
    shift = len(keys).bit_length()
    packed = np.sort((keys << shift) | np.arange(len(keys)))
    sorted_keys, position = packed >> shift, packed & ((1 << shift) - 1)
    starts = np.ones(len(keys), dtype=bool)
    starts[1:] = sorted_keys[1:] != sorted_keys[:-1]
    inverse = np.empty(len(keys), dtype=np.int64)
    inverse[position] = np.cumsum(starts) - 1
    return sorted_keys[starts], position[starts], inverse


class _TransStore:
    """Every node's successor ids, appended batch by batch: int32 in a spooled file."""

    def __init__(self) -> None:
        self.file = tempfile.SpooledTemporaryFile(max_size=_SPOOL_BYTES)
        # closed (and the file deleted) when the store goes, not by a warning in __del__
        weakref.finalize(self, self.file.close)
        self.lock = threading.Lock()
        self.offsets = [np.zeros(1, dtype=np.int64)]
        self.total = 0

    def append(self, ids: np.ndarray, counts: np.ndarray) -> None:
        check(len(ids) == 0 or int(ids.max()) < 2**31, "node ids fit in int32")
        self.file.write(ids.astype(np.int32).tobytes())
        self.offsets.append(self.total + np.cumsum(counts))
        self.total += len(ids)

    def read(self, begin: int, end: int) -> np.ndarray:
        with self.lock:  # a seek then a read: one reader at a time
            self.file.seek(4 * begin)
            return np.frombuffer(self.file.read(4 * (end - begin)), dtype=np.int32)


class StrategyNodes(NodeSequence):
    """An explored strategy's nodes, made into `AutomatonNode`s when asked for.

    Iterating reads the transitions in large blocks; indexing reads one node's.
    """

    def __init__(self, width: int, goals: int, keys: np.ndarray, store: _TransStore):
        self.width = width
        self.goals = goals
        self.keys = keys
        self.offsets = np.concatenate(store.offsets)
        self._store = store

    @property
    def transitions(self) -> int:
        return int(self.offsets[-1])

    def __len__(self) -> int:
        return len(self.keys)

    def _at(self, i: int) -> AutomatonNode:
        trans = self._store.read(int(self.offsets[i]), int(self.offsets[i + 1]))
        return self._node(int(self.keys[i]), trans.tolist())

    def __iter__(self) -> Iterator[AutomatonNode]:
        for _, states, block_ranks, block_offsets, trans in self.blocks():
            ids, ranks, offsets = trans.tolist(), block_ranks.tolist(), block_offsets.tolist()
            begin = offsets[0]
            for k, (state, rank) in enumerate(zip(states.tolist(), ranks, strict=True)):
                succ = ids[offsets[k] - begin : offsets[k + 1] - begin]
                yield AutomatonNode(rank, decode(state, self.width), tuple(succ))

    def blocks(
        self, size: int = 1 << 11
    ) -> Iterator[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        """(first id, state codes, ranks, transition offsets (one more), transitions) per
        block of `size` nodes."""
        for begin in range(0, len(self), size):
            end = min(len(self), begin + size)
            keys = self.keys[begin:end]
            offsets = self.offsets[begin : end + 1]
            trans = self._store.read(int(offsets[0]), int(offsets[-1]))
            yield begin, keys // self.goals, keys % self.goals, offsets, trans

    def _node(self, key: int, trans: list[int]) -> AutomatonNode:
        state, rank = divmod(key, self.goals)
        return AutomatonNode(rank, decode(state, self.width), tuple(trans))

    def __reduce__(self):
        # pickled (to another process) as the plain tuple it stands for
        return (tuple, (tuple(self),))
